// Pixel stage and output merge, one tile at a time: turns each visible pixel's interpolated
// attributes into a colour, per shading model, a group of kLanes pixels of a row on one material
// at a time (lane-wise arithmetic on Lanes). Materials turn parameters and textures into surface
// values; the shading models in shading.cpp turn surface values into light.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "pipeline.h"
#include "texture_packet.h"

namespace stone {

namespace {

// The pixel stage for one combination of what a triangle needs. kAnyModel with Textured and
// Debug set is the general path: every attribute interpolated, the model chosen per batch, the
// texture sampled when the material has one, every requested debug buffer written. The other
// instantiations leave out what their combination cannot use (attributes, the texture, the
// debug-buffer writes); they give the same image.
constexpr int kAnyModel = -1;
// The most lanes of a batch that shade_tile_as packs with others rather than shades alone.
constexpr int kPackedMost = kLanes / 2;

// The fragments a batch shades: each lane's triangle and perspective-correct corner weights.
// Lanes outside the mask repeat its first lane, so every lane reads a valid triangle and finite
// weights. Most batches lie on one triangle (inside a large one), two (along an edge between
// them) or three (on small triangles); those read each triangle's corners once instead of once
// per lane.
struct FragmentBatch {
    // Each lane's triangle: filled for a batch on four or more triangles, and where batch_of is
    // asked for it.
    const RasterTriangle* triangle[kLanes];
    Lanes b0, b1, b2;
    int distinct;                  // 1, 2, 3, or 4 for more
    const RasterTriangle* low;     // with 1 to 3: the triangle of the lowest index,
    const RasterTriangle* middle;  // with 3: the one between
    const RasterTriangle* high;    // with 2 or 3: the one of the highest
    LaneInts onMiddle, onHigh;     // lanes on `middle`, on `high`
};

inline std::int32_t lowest_lane(LaneInts v) {
    return fold_lanes(v, [](LaneInts a, LaneInts b) { return a < b ? a : b; });
}
inline std::int32_t highest_lane(LaneInts v) {
    return fold_lanes(v, [](LaneInts a, LaneInts b) { return a > b ? a : b; });
}

// With `eachLane` (flat shading's faces, trilinear's level of detail, the debug views, a trace),
// every batch's triangle[] is filled; without, only a batch's on four or more triangles (the
// interpolation reads the others' corners through low, middle and high).
FragmentBatch batch_of(const TileVisibility& tile, const TileVisibility::Group& group,
                       std::uint32_t mask, bool eachLane) {
    FragmentBatch batch;
    const int lead = __builtin_ctz(mask);
    const LaneInts in = lanes_of(mask);
    const LaneInts id = in ? group.triangle : LaneInts{} + group.triangle[lead];
    const Lanes q0 = in ? group.q0 : splat(group.q0[lead]);
    const Lanes q1 = in ? group.q1 : splat(group.q1[lead]);
    const Lanes q2 = in ? group.q2 : splat(group.q2[lead]);
    const Lanes w = 1.0f / (q0 + q1 + q2);  // the perspective division
    batch.b0 = q0 * w;
    batch.b1 = q1 * w;
    batch.b2 = q2 * w;
    if (!any_lane(id != id[lead])) {  // one triangle: no per-lane lookups
        batch.distinct = 1;
        batch.low = batch.high = tile.triangles[std::size_t(id[lead])];
        if (eachLane) std::fill(std::begin(batch.triangle), std::end(batch.triangle), batch.low);
        return batch;
    }
    const auto lanes = [&] {
        for (int i = 0; i < kLanes; ++i) batch.triangle[i] = tile.triangles[std::size_t(id[i])];
    };
    if (eachLane) lanes();
    const std::int32_t low = lowest_lane(id), high = highest_lane(id);
    batch.low = tile.triangles[std::size_t(low)];
    batch.high = tile.triangles[std::size_t(high)];
    batch.onHigh = id == high;
    const LaneInts between = (id != low) & (id != high);
    if (!any_lane(between)) {
        batch.distinct = 2;
        return batch;
    }
    const std::int32_t middle = highest_lane(between ? id : LaneInts{} + low);
    batch.middle = tile.triangles[std::size_t(middle)];
    batch.onMiddle = id == middle;
    batch.distinct = any_lane(between & (id != middle)) ? 4 : 3;
    if (batch.distinct == 4 && !eachLane) lanes();
    return batch;
}

// Trilinear's level of detail per lane: log2 of the texels one pixel step covers (the longer of
// the x and y steps). The screen-space derivative of the perspective-correct uv = sum q_k uv_k /
// sum q_k, q_k = l_k / w_k with l_k affine on screen, is sum (dl_k/dx / w_k)(uv_k - uv) / sum q_k.
Lanes texel_lod(const FragmentBatch& batch, Lanes u, Lanes v, const Texture& texture) {
    Lanes lod{};
    for (int i = 0; i < kLanes; ++i) {
        const RasterTriangle& t = *batch.triangle[i];
        const float b[3] = {batch.b0[i], batch.b1[i], batch.b2[i]};
        const float sumQ = 1.0f / (b[0] / t.invW[0] + b[1] / t.invW[1] + b[2] / t.invW[2]);
        const float pixel = float(kSubpixelOne) / float(t.area2);
        float dudx = 0, dvdx = 0, dudy = 0, dvdy = 0;
        for (int k = 0; k < 3; ++k) {
            const int a = (k + 1) % 3, c = (k + 2) % 3;  // l_k is the edge from corner a to c
            const float dldx = -float(t.y[c] - t.y[a]) * pixel * t.invW[k];
            const float dldy = float(t.x[c] - t.x[a]) * pixel * t.invW[k];
            const float du = t.attr[k][kAttrUv] - u[i], dv = t.attr[k][kAttrUv + 1] - v[i];
            dudx += dldx * du;
            dvdx += dldx * dv;
            dudy += dldy * du;
            dvdy += dldy * dv;
        }
        const float w = float(texture.width) / sumQ, h = float(texture.height) / sumQ;
        const float rho2 = std::fmax(dudx * dudx * w * w + dvdx * dvdx * h * h,
                                     dudy * dudy * w * w + dvdy * dvdy * h * h);
        lod[i] = rho2 > 1.0f ? 0.5f * std::log2(rho2) : 0.0f;
    }
    return lod;
}

// Each lane's corner attributes [first, first + kLanes), one vector per corner and attribute, for
// batches on four or more triangles (where every lane has its own corners): each lane's kLanes
// floats of a corner are read at once and the rows transposed, instead of one read per lane and
// attribute. first <= kAttrCount - kLanes.
struct CornerColumns {
    int first = 0;
    Lanes corner[3][kLanes];
};

inline Lanes load_lanes(const float* p) {
    Lanes v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}

void load_corner_columns(const FragmentBatch& batch, int first, CornerColumns& out) {
    static_assert(kAttrCount >= kLanes);
    out.first = first;
    for (int k = 0; k < 3; ++k) {
        Lanes rows[kLanes];  // lane i's corner k
#pragma GCC unroll 8
        for (int i = 0; i < kLanes; ++i) rows[i] = load_lanes(batch.triangle[i]->attr[k] + first);
        transpose_lanes(rows, out.corner[k]);
    }
}

// Attributes [first, first + count) of every lane's triangle, interpolated with the lane's
// corner weights; batches on four or more triangles read `columns` (loaded for these attributes).
void interpolate(const FragmentBatch& batch, const CornerColumns& columns, int first, int count,
                 Lanes* out) {
    // The batch's case chosen once, each attribute's loop inside it.
    const auto each = [&](auto value) {
        for (int k = first; k < first + count; ++k) out[k] = value(k);
    };
    const auto at = [&](const RasterTriangle* t, int k) {
        return batch.b0 * t->attr[0][k] + batch.b1 * t->attr[1][k] + batch.b2 * t->attr[2][k];
    };
    switch (batch.distinct) {
        case 1:
            each([&](int k) { return at(batch.low, k); });
            return;
        case 2:
            each([&](int k) { return batch.onHigh ? at(batch.high, k) : at(batch.low, k); });
            return;
        case 3:
            each([&](int k) {
                return batch.onHigh     ? at(batch.high, k)
                       : batch.onMiddle ? at(batch.middle, k)
                                        : at(batch.low, k);
            });
            return;
        default:
            each([&](int k) {
                const int c = k - columns.first;
                return batch.b0 * columns.corner[0][c] + batch.b1 * columns.corner[1][c] +
                       batch.b2 * columns.corner[2][c];
            });
    }
}

// The setup view's code of a fragment of `t` with perspective-correct weights b0..b2.
std::uint8_t setup_code(const RasterTriangle& t, float b0, float b1, float b2) {
    std::uint32_t code = t.backFacing ? kSetupBack : kSetupFront;
    if (t.clipped) code |= kSetupClipped;
    // A shade of the triangle's own, from its snapped corners (the same every frame it holds).
    const std::uint32_t hash =
        (std::uint32_t(t.x[0]) * 73856093u) ^ (std::uint32_t(t.y[0]) * 19349663u) ^
        (std::uint32_t(t.x[1]) * 83492791u) ^ (std::uint32_t(t.y[2]) * 2654435761u);
    code |= ((hash >> 13) & 15u) << kSetupShadeShift;
    if (t.nearEdges) {
        // Screen-space weights (the perspective-correct ones times w), then each near edge's
        // distance in pixels: weight * twice the area / the edge's length.
        const float b[3] = {b0 / t.invW[0], b1 / t.invW[1], b2 / t.invW[2]};
        const float sum = b[0] + b[1] + b[2];
        const float area2 = float(t.area2) / float(kSubpixelOne) / float(kSubpixelOne);
        for (int k = 0; k < 3; ++k) {
            if (!(t.nearEdges & (1u << k)) || !(sum > 0.0f)) continue;
            const int a = (k + 1) % 3, c = (k + 2) % 3;
            const float length =
                std::hypot(float(t.x[c] - t.x[a]), float(t.y[c] - t.y[a])) / float(kSubpixelOne);
            if (length > 0.0f && b[k] / sum * area2 / length < 1.5f) code |= kSetupNearEdge;
        }
    }
    return std::uint8_t(code);
}

// One of flat shading's per-face values (FaceLight) of each lane's triangle.
Vec3Packet face_lanes(const FragmentBatch& batch, glm::vec3 FaceLight::*value) {
    float x[kLanes], y[kLanes], z[kLanes];
    for (int i = 0; i < kLanes; ++i) {
        const glm::vec3 v = batch.triangle[i]->face->*value;
        x[i] = v.x;
        y[i] = v.y;
        z[i] = v.z;
    }
    Vec3Packet p;
    __builtin_memcpy(&p.x, x, sizeof x);
    __builtin_memcpy(&p.y, y, sizeof y);
    __builtin_memcpy(&p.z, z, sizeof z);
    return p;
}

// The surface a batch shades: its material, times its textures where it has them, and the
// normal and position the model reads.
template <int Model, bool Textured, bool Debug>
SurfacePacket surface_of(const FrameUniforms& u, const FragmentBatch& batch, ShadingModel model,
                         const Lanes (&a)[kAttrCount], FragmentTrace* trace) {
    const bool perPixel = model == ShadingModel::Phong || model == ShadingModel::Pbr;
    const bool pbr = model == ShadingModel::Pbr;
    const bool flat = model == ShadingModel::Flat;
    const bool general = Model == kAnyModel;
    const FrameMaterial& m = u.materials[batch.low->material];  // every lane's
    SurfacePacket s;
    set_material(s, m);
    if (Textured && m.texture) {
        const Lanes lod = u.settings.filter == TextureFilter::Trilinear
                              ? texel_lod(batch, a[kAttrUv], a[kAttrUv + 1], *m.texture)
                              : Lanes{};
        const Vec3Packet texel = sample_lanes(*m.texture, a[kAttrUv], a[kAttrUv + 1], lod,
                                              u.settings.filter, u.settings.wrap, pbr);
        s.baseColor = {s.baseColor.x * texel.x, s.baseColor.y * texel.y, s.baseColor.z * texel.z};
        if (trace) {
            trace->textured = true;
            trace->texel = texel;
        }
    }
    if (Textured && m.metallicRoughness) {  // data, not colour: byte / 255, never linearised
        const Texture& t = *m.metallicRoughness;
        const Lanes lod = u.settings.filter == TextureFilter::Trilinear
                              ? texel_lod(batch, a[kAttrUv], a[kAttrUv + 1], t)
                              : Lanes{};
        const Vec3Packet texel = sample_lanes(t, a[kAttrUv], a[kAttrUv + 1], lod, u.settings.filter,
                                              u.settings.wrap, false);
        s.roughness *= texel.y;
        s.metallic *= texel.z;
    }
    if (flat && Debug) {  // the face's normal
        s.normal = face_lanes(batch, &FaceLight::normal);
    } else if (general || perPixel || Debug) {
        s.normal = normalize_lanes({a[kAttrNormal], a[kAttrNormal + 1], a[kAttrNormal + 2]},
                                   broadcast({0.0f, 0.0f, 1.0f}));
    }
    if (general || perPixel)
        s.position = {a[kAttrWorldPos], a[kAttrWorldPos + 1], a[kAttrWorldPos + 2]};

    return s;
}

// Where a batch's lanes lie in the tile's buffers: lane i at first + i (a group's), or at
// pixel[i] (a packed batch's, see shade_tile_as).
struct BatchPixels {
    std::size_t first = 0;
    const std::uint32_t* pixel = nullptr;
    std::size_t at(int lane) const {
        return pixel ? std::size_t(pixel[lane]) : first + std::size_t(lane);
    }
};

// Output merge (the depth test already passed in the rasterizer): the colour, and the debug
// values asked for.
template <bool Debug>
void write_fragments(const FragmentBatch& batch, std::uint32_t mask, BatchPixels to,
                     const Vec3Packet& color, const Vec3Packet& lighting, const SurfacePacket& s,
                     const Lanes (&a)[kAttrCount], TileBuffers& out) {
    if (mask == (1u << kLanes) - 1 && !to.pixel) {
        store_interleaved(color, &out.color[to.first]);
    } else {
        for (int i = 0; i < kLanes; ++i)
            if (mask & (1u << i)) out.color[to.at(i)] = get_lane(color, i);
    }
    if (!Debug) return;
    const std::uint32_t buffers = out.buffers;
    for (int i = 0; i < kLanes; ++i) {
        if (!(mask & (1u << i))) continue;
        const std::size_t p = to.at(i);
        if (buffers & kBufferNormals) out.normal[p] = get_lane(s.normal, i);
        if (buffers & kBufferLighting) out.lighting[p] = get_lane(lighting, i);
        if (buffers & kBufferUv) out.uv[p] = {a[kAttrUv][i], a[kAttrUv + 1][i]};
        if (buffers & kBufferSetup)
            out.setup[p] = setup_code(*batch.triangle[i], batch.b0[i], batch.b1[i], batch.b2[i]);
    }
}

// With `trace` (the pixel inspector; shade_tile passes none), also records what it computed.
template <int Model, bool Textured, bool Debug>
void shade_batch(const FrameUniforms& u, const TileVisibility& tile,
                 const TileVisibility::Group& group, std::uint32_t mask, BatchPixels to,
                 TileBuffers& out, FragmentTrace* trace = nullptr) {
    const ShadingModel model = Model == kAnyModel ? u.shading : ShadingModel(Model);
    const bool eachLane = Model == kAnyModel || model == ShadingModel::Flat || Debug || trace ||
                          (Textured && u.settings.filter == TextureFilter::Trilinear);
    const FragmentBatch batch = batch_of(tile, group, mask, eachLane);
    const bool perPixel = model == ShadingModel::Phong || model == ShadingModel::Pbr;
    const bool pbr = model == ShadingModel::Pbr;
    const bool flat = model == ShadingModel::Flat;
    const bool general = Model == kAnyModel;

    // Interpolation of the attributes this combination reads: world position, normal and uv
    // lie in the first kLanes attributes, uv and the Gouraud light in the last kLanes.
    Lanes a[kAttrCount];
    const bool position = general || perPixel;
    const bool normal = general || perPixel || (Debug && !flat);
    const bool uv = general || Textured || Debug;
    const bool light = general || model == ShadingModel::Gouraud;
    static_assert(kAttrUv + 2 <= kLanes && kAttrCount - kLanes <= kAttrUv);
    CornerColumns front, back;
    if (batch.distinct == 4) {
        if (position || normal || (uv && !light)) load_corner_columns(batch, 0, front);
        if (light) load_corner_columns(batch, kAttrCount - kLanes, back);
    }
    if (position) interpolate(batch, front, kAttrWorldPos, 3, a);
    if (normal) interpolate(batch, front, kAttrNormal, 3, a);
    if (uv) interpolate(batch, light ? back : front, kAttrUv, 2, a);
    if (light) interpolate(batch, back, kAttrDiffuse, 6, a);

    const SurfacePacket s = surface_of<Model, Textured, Debug>(u, batch, model, a, trace);

    // Shading model.
    Vec3Packet color, lighting;
    ShadeTrace* shadeTrace = trace ? &trace->shading : nullptr;
    if (pbr) {
        shade_pbr_packet(u.lights, s, u.cameraPosition, color, lighting, shadeTrace);
    } else {
        Vec3Packet diffuse, specular;
        if (perPixel) {
            shade_blinn_phong_packet(u.lights, s, u.cameraPosition, diffuse, specular, shadeTrace);
        } else if (flat) {  // light computed per face
            diffuse = face_lanes(batch, &FaceLight::diffuse);
            specular = face_lanes(batch, &FaceLight::specular);
        } else {  // Gouraud: light computed per vertex, interpolated
            diffuse = {a[kAttrDiffuse], a[kAttrDiffuse + 1], a[kAttrDiffuse + 2]};
            specular = {a[kAttrSpecular], a[kAttrSpecular + 1], a[kAttrSpecular + 2]};
        }
        color = {diffuse.x * s.baseColor.x + specular.x, diffuse.y * s.baseColor.y + specular.y,
                 diffuse.z * s.baseColor.z + specular.z};
        if (Debug)
            lighting = {diffuse.x + specular.x, diffuse.y + specular.y, diffuse.z + specular.z};
        if (trace) {
            trace->diffuse = diffuse;
            trace->specular = specular;
        }
    }
    if (trace) {
        trace->triangle = batch.triangle[trace->lane];
        trace->b0 = batch.b0;
        trace->b1 = batch.b1;
        trace->b2 = batch.b2;
        trace->surface = s;
        trace->color = color;
        trace->uv = {a[kAttrUv][trace->lane], a[kAttrUv + 1][trace->lane]};
    }

    write_fragments<Debug>(batch, mask, to, color, lighting, s, a, out);
}

// Whether a batch of material m takes shade_batch's textured instantiation.
template <int Model>
bool textured_batch(const FrameMaterial& m) {
    return Model == kAnyModel || m.texture || m.metallicRoughness;
}

// shade_batch in the instantiation for the batch's material.
template <int Model, bool Debug>
void shade_batch_of(const FrameUniforms& u, const TileVisibility& tile,
                    const TileVisibility::Group& group, std::uint32_t mask, std::uint32_t material,
                    BatchPixels to, TileBuffers& out, FragmentTrace* trace = nullptr) {
    if (textured_batch<Model>(u.materials[material]))
        shade_batch<Model, true, Debug>(u, tile, group, mask, to, out, trace);
    else
        shade_batch<Model, false, Debug>(u, tile, group, mask, to, out, trace);
}

// shade_batch on the first `count` lanes of a packed batch of `material` (see shade_tile_as),
// lane i at pixel[i]. Kept out of line: the tile loop's own batches are shaded inline, and a
// second inlined copy there changed how the compiler built those (about 1% more instructions on
// a frame that packs nothing).
template <int Model, bool Debug>
__attribute__((noinline)) STONE_PACKET_CLONES void shade_packed(
    const FrameUniforms& u, const TileVisibility& tile, const TileVisibility::Group& packed,
    int count, const std::uint32_t* pixel, std::uint32_t material, TileBuffers& out) {
    shade_batch_of<Model, Debug>(u, tile, packed, (1u << count) - 1, material, {0, pixel}, out);
}

// The tile loop for one shading model and debug choice, over the groups in the tile's spans; the
// material's texture picks the textured or untextured batch per group. kAnyModel with Debug is
// the general path (every batch through the general stage).
//
// A batch costs about the same whatever share of its lanes is covered, and thin or small
// triangles and silhouettes leave most groups' batches a few lanes each. A batch of at most
// half the lanes is packed instead: its lanes join those of the tile's other such batches of its
// material, shaded together whenever kLanes of them are waiting (the rest at the tile's end).
// Each of the tile's last few materials has its packed batch, so that a mesh whose materials
// alternate from group to group (a textured model's seams) fills them too: with one packed batch,
// each change of material shaded it part full. Each lane's arithmetic does not depend on the
// others', so the image is the same.
template <int Model, bool Debug>
STONE_PACKET_CLONES std::uint64_t shade_tile_as(const FrameUniforms& u, TileVisibility& tile,
                                                TileBuffers& out) {
    // Gouraud's and flat shading's untextured batches cost too little for packing to gain.
    constexpr bool kLitPerPixel =
        Model == kAnyModel || Model == int(ShadingModel::Phong) || Model == int(ShadingModel::Pbr);
    struct Packed {
        TileVisibility::Group lanes;  // [0, count) in use
        std::uint32_t pixel[kLanes];
        int count = 0;
        std::uint32_t material = 0;
    };
    constexpr int kPackedMaterials = 4;
    Packed packs[kPackedMaterials];
    const auto flush = [&](Packed& p) {
        if (p.count)
            shade_packed<Model, Debug>(u, tile, p.lanes, p.count, p.pixel, p.material, out);
        p.count = 0;
    };
    // The packed batch of `material`: its own, else an empty one, else the fullest, shaded first.
    const auto pack_for = [&](std::uint32_t material) -> Packed& {
        Packed* fullest = &packs[0];
        Packed* empty = nullptr;
        for (Packed& p : packs) {
            if (p.count && p.material == material) return p;
            if (!p.count && !empty) empty = &p;
            if (p.count > fullest->count) fullest = &p;
        }
        Packed& p = empty ? *empty : *fullest;
        flush(p);
        p.material = material;
        return p;
    };
    std::uint64_t shaded = 0;
    glm::vec3 background[kLanes];
    std::fill(std::begin(background), std::end(background), u.background);
    for (int y = tile.y0; y < tile.y1; ++y) {
        const int begin = tile.spanBegin[std::size_t(y - tile.y0)];
        const int end = tile.spanEnd[std::size_t(y - tile.y0)];
        TileVisibility::Group* next = begin < end ? &tile.groups[tile.group(begin, y)] : nullptr;
        for (int gx = begin; gx < end; gx += kLanes) {
            TileVisibility::Group& g = *next++;
            const std::size_t first = tile.pixel(gx, y);  // rows are whole groups: kLanes fit
            __builtin_memcpy(&out.depth[first], &g.depth, sizeof g.depth);
            // A group not wholly drawn gets the background under every lane first; its batches
            // (if any) then write over the drawn ones.
            std::uint32_t covered = bits_of(g.triangle != 0);
            if (covered != (1u << kLanes) - 1)
                __builtin_memcpy(&out.color[first], background, sizeof background);
            if (!covered) continue;  // nothing drawn here
            // One batch per material in the group (one batch when there is one material, or one
            // triangle under every covered lane).
            const LaneInts in = lanes_of(covered);
            const std::int32_t lead = g.triangle[__builtin_ctz(covered)];
            const bool oneMaterial =
                u.materials.size() == 1 || !any_lane(in & (g.triangle != lead));
            // Else each covered lane's (the others' the first covered lane's), for a mask per
            // material.
            LaneInts laneMaterial{};
            if (!oneMaterial) {
                const LaneInts id = in ? g.triangle : LaneInts{} + lead;
                for (int i = 0; i < kLanes; ++i)
                    laneMaterial[i] = std::int32_t(tile.triangles[std::size_t(id[i])]->material);
            }
            while (covered) {
                const std::uint32_t material =
                    tile.triangles[std::size_t(g.triangle[__builtin_ctz(covered)])]->material;
                const std::uint32_t mask =
                    oneMaterial ? covered
                                : covered & bits_of(laneMaterial == std::int32_t(material));
                const int count = __builtin_popcount(mask);
                shaded += std::uint64_t(count);
                covered &= ~mask;
                if (count > kPackedMost ||
                    !(kLitPerPixel || textured_batch<Model>(u.materials[material]))) {
                    shade_batch_of<Model, Debug>(u, tile, g, mask, material, {first, nullptr}, out);
                    continue;
                }
                Packed& p = pack_for(material);
                for (std::uint32_t m = mask; m; m &= m - 1) {
                    const int i = __builtin_ctz(m);
                    p.lanes.triangle[p.count] = g.triangle[i];
                    p.lanes.q0[p.count] = g.q0[i];
                    p.lanes.q1[p.count] = g.q1[i];
                    p.lanes.q2[p.count] = g.q2[i];
                    p.pixel[p.count++] = std::uint32_t(first) + std::uint32_t(i);
                    if (p.count == kLanes) flush(p);
                }
            }
            g.depth = splat(1.0f);  // empty for the next tile
            g.triangle = LaneInts{};
        }
    }
    for (Packed& p : packs) flush(p);
    return shaded;
}

template <int Model>
std::uint64_t shade_tile_for(bool debug, const FrameUniforms& u, TileVisibility& tile,
                             TileBuffers& out) {
    return debug ? shade_tile_as<Model, true>(u, tile, out)
                 : shade_tile_as<Model, false>(u, tile, out);
}

// trace_fragment for one model: the batch shade_tile_as<Model, Debug> shades, on the traced lane
// alone (Debug: flat shading's normal is then the face's, as the normals view shows it).
template <int Model, bool Debug>
void trace_as(const FrameUniforms& u, const TileVisibility& tile, const TileVisibility::Group& g,
              TileBuffers& scratch, FragmentTrace& out) {
    shade_batch_of<Model, Debug>(u, tile, g, 1u << out.lane,
                                 tile.triangles[std::size_t(g.triangle[out.lane])]->material, {},
                                 scratch, &out);
}

// Where Gouraud and flat shading evaluate the light: the corners' and the face's shading, traced.
void trace_light_points(const FrameUniforms& u, FragmentTrace& out) {
    const RasterTriangle& t = *out.triangle;
    SurfacePacket s{};
    if (u.shading == ShadingModel::Flat) {
        set_lane(s.position, 0, t.face->centroid);
        set_lane(s.normal, 0, t.face->normal);
    } else {
        for (int k = 0; k < 3; ++k) {
            const float* a = t.attr[k];
            set_lane(s.position, k, {a[kAttrWorldPos], a[kAttrWorldPos + 1], a[kAttrWorldPos + 2]});
            set_lane(s.normal, k, {a[kAttrNormal], a[kAttrNormal + 1], a[kAttrNormal + 2]});
        }
    }
    set_material(s, u.materials[t.material]);
    Vec3Packet diffuse, specular;
    out.shading = ShadeTrace{};
    shade_blinn_phong_packet(u.lights, s, u.cameraPosition, diffuse, specular, &out.shading);
}

}  // namespace

STONE_PACKET_CLONES
void trace_fragment(const FrameUniforms& u, const TileVisibility& tile,
                    const TileVisibility::Group& group, int lane, FragmentTrace& out) {
    out.lane = lane;
    out.depth = group.depth[lane];
    TileBuffers scratch;
    scratch.color.resize(kLanes);
    if (!u.settings.specialisePixelStage) {
        trace_as<kAnyModel, true>(u, tile, group, scratch, out);
    } else {
        switch (u.shading) {
            case ShadingModel::Flat:
                trace_as<int(ShadingModel::Flat), true>(u, tile, group, scratch, out);
                break;
            case ShadingModel::Gouraud:
                trace_as<int(ShadingModel::Gouraud), true>(u, tile, group, scratch, out);
                break;
            case ShadingModel::Phong:
                trace_as<int(ShadingModel::Phong), true>(u, tile, group, scratch, out);
                break;
            case ShadingModel::Pbr:
                trace_as<int(ShadingModel::Pbr), true>(u, tile, group, scratch, out);
                break;
        }
    }
    if (u.shading == ShadingModel::Flat || u.shading == ShadingModel::Gouraud)
        trace_light_points(u, out);
}

void TileBuffers::prepare(const TileVisibility& tile, std::uint32_t wanted) {
    buffers = wanted;
    // Sized for a whole tile whatever this one's shape, so a worker's storage stops growing after
    // its first tile (and the tiles at the frame's edge do not make the next one clear its colour
    // and depth again: those are written before they are read).
    const std::size_t n = std::max(std::size_t(kTileSize) * kTileSize,
                                   tile.row_stride() * std::size_t(tile.y1 - tile.y0));
    if (color.size() < n) color.resize(n);
    if (depth.size() < n) depth.resize(n);
    const auto clear = [n](auto& v, bool on) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        if (on)
            v.assign(n, T{});
        else
            v.clear();
    };
    clear(normal, wanted & kBufferNormals);
    clear(overdraw, wanted & kBufferOverdraw);
    clear(lighting, wanted & kBufferLighting);
    clear(uv, wanted & kBufferUv);
    clear(setup, wanted & kBufferSetup);
}

std::uint64_t shade_tile(const FrameUniforms& u, TileVisibility& tile, TileBuffers& out) {
    // "Model only what a scene requires": the stage specialised for the frame's shading model,
    // whether the material has a texture and whether a debug buffer the pixel stage writes is
    // asked for (overdraw is counted by the rasterizer); the light types present and specular
    // on/off are hoisted inside the shading models. With RenderSettings::specialisePixelStage off,
    // the general stage.
    if (!u.settings.specialisePixelStage) return shade_tile_as<kAnyModel, true>(u, tile, out);
    const bool debug = out.buffers & (kBufferNormals | kBufferLighting | kBufferUv | kBufferSetup);
    switch (u.shading) {
        case ShadingModel::Flat:
            return shade_tile_for<int(ShadingModel::Flat)>(debug, u, tile, out);
        case ShadingModel::Gouraud:
            return shade_tile_for<int(ShadingModel::Gouraud)>(debug, u, tile, out);
        case ShadingModel::Phong:
            return shade_tile_for<int(ShadingModel::Phong)>(debug, u, tile, out);
        case ShadingModel::Pbr:
            return shade_tile_for<int(ShadingModel::Pbr)>(debug, u, tile, out);
    }
    return shade_tile_as<kAnyModel, true>(u, tile, out);
}

}  // namespace stone
