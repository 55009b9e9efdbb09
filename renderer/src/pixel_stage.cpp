#include "pixel_stage.h"

#include <algorithm>
#include <cmath>

#include "texture_packet.h"

namespace stone {

namespace {

// The pixel stage for one combination of what a triangle needs. kAnyModel with Textured and
// Debug set is the general path: every attribute interpolated, the model chosen per batch, the
// texture sampled when the material has one, every requested debug buffer written. The other
// instantiations leave out what their combination cannot use (attributes, the texture, the
// debug-buffer writes); they give the same image.
constexpr int kAnyModel = -1;

// The fragments a batch shades: each lane's triangle and perspective-correct corner weights.
// Lanes outside the mask repeat its first lane, so every lane reads a valid triangle and finite
// weights.
struct FragmentBatch {
    const RasterTriangle* triangle[kLanes];
    Lanes b0, b1, b2;
};

FragmentBatch batch_of(const TileVisibility::Group& group, std::uint32_t mask) {
    FragmentBatch batch;
    if (mask == (1u << kLanes) - 1) {
        std::copy(std::begin(group.triangle), std::end(group.triangle), batch.triangle);
        batch.b0 = group.b0;
        batch.b1 = group.b1;
        batch.b2 = group.b2;
        return batch;
    }
    const int lead = __builtin_ctz(mask);
    LaneInts in{};
    for (int i = 0; i < kLanes; ++i) {
        const bool on = mask & (1u << i);
        in[i] = on ? -1 : 0;
        batch.triangle[i] = group.triangle[on ? i : lead];
    }
    batch.b0 = in ? group.b0 : splat(group.b0[lead]);
    batch.b1 = in ? group.b1 : splat(group.b1[lead]);
    batch.b2 = in ? group.b2 : splat(group.b2[lead]);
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

// Attributes [first, first + count) of every lane's triangle, interpolated with the lane's
// corner weights. When all lanes share one triangle (most batches inside a large triangle) its
// corners are read once.
void interpolate(const FragmentBatch& batch, int first, int count, Lanes* out) {
    const RasterTriangle* t0 = batch.triangle[0];
    bool one = true;
    for (int i = 1; i < kLanes; ++i) one &= batch.triangle[i] == t0;
    for (int k = first; k < first + count; ++k) {
        Lanes c0{}, c1{}, c2{};
        if (one) {
            c0 = splat(t0->attr[0][k]);
            c1 = splat(t0->attr[1][k]);
            c2 = splat(t0->attr[2][k]);
        } else {
            for (int i = 0; i < kLanes; ++i) {
                const RasterTriangle& t = *batch.triangle[i];
                c0[i] = t.attr[0][k];
                c1[i] = t.attr[1][k];
                c2[i] = t.attr[2][k];
            }
        }
        out[k] = batch.b0 * c0 + batch.b1 * c1 + batch.b2 * c2;
    }
}

template <int Model, bool Textured, bool Debug>
STONE_PACKET_CLONES void shade_batch(const FrameUniforms& u, const TileVisibility::Group& group,
                                     std::uint32_t mask, std::uint32_t first, Framebuffer& fb) {
    const FragmentBatch batch = batch_of(group, mask);
    const ShadingModel model = Model == kAnyModel ? u.shading : ShadingModel(Model);
    const bool perPixel = model == ShadingModel::Phong || model == ShadingModel::Pbr;
    const bool pbr = model == ShadingModel::Pbr;
    const bool flat = model == ShadingModel::Flat;
    const bool general = Model == kAnyModel;

    // Interpolation of the attributes this combination reads.
    Lanes a[kAttrCount];
    if (general || perPixel) interpolate(batch, kAttrWorldPos, 3, a);
    if (general || perPixel || (Debug && !flat)) interpolate(batch, kAttrNormal, 3, a);
    if (general || Textured || Debug) interpolate(batch, kAttrUv, 2, a);
    if (general || model == ShadingModel::Gouraud) interpolate(batch, kAttrDiffuse, 6, a);

    // Material: base colour, times the texture where there is one.
    const FrameMaterial& m = u.materials[batch.triangle[0]->material];
    SurfacePacket s;
    set_material(s, m, u.settings);
    if (Textured && m.texture) {
        const Lanes lod = u.settings.filter == TextureFilter::Trilinear
                              ? texel_lod(batch, a[kAttrUv], a[kAttrUv + 1], *m.texture)
                              : Lanes{};
        const Vec3Packet texel = sample_lanes(*m.texture, a[kAttrUv], a[kAttrUv + 1], lod,
                                              u.settings.filter, u.settings.wrap, pbr);
        s.baseColor = {s.baseColor.x * texel.x, s.baseColor.y * texel.y, s.baseColor.z * texel.z};
    }
    if (flat && Debug) {  // the face's normal
        for (int i = 0; i < kLanes; ++i) set_lane(s.normal, i, batch.triangle[i]->face->normal);
    } else if (general || perPixel || Debug) {
        s.normal = normalize_lanes({a[kAttrNormal], a[kAttrNormal + 1], a[kAttrNormal + 2]},
                                   broadcast({0.0f, 0.0f, 1.0f}));
    }
    if (general || perPixel)
        s.position = {a[kAttrWorldPos], a[kAttrWorldPos + 1], a[kAttrWorldPos + 2]};

    // Shading model.
    Vec3Packet color, lighting;
    if (pbr) {
        shade_pbr_packet(u.lights, s, u.cameraPosition, color, lighting);
    } else {
        Vec3Packet diffuse, specular;
        if (perPixel) {
            shade_blinn_phong_packet(u.lights, s, u.cameraPosition, diffuse, specular);
        } else if (flat) {  // light computed per face
            for (int i = 0; i < kLanes; ++i) {
                set_lane(diffuse, i, batch.triangle[i]->face->diffuse);
                set_lane(specular, i, batch.triangle[i]->face->specular);
            }
        } else {  // Gouraud: light computed per vertex, interpolated
            diffuse = {a[kAttrDiffuse], a[kAttrDiffuse + 1], a[kAttrDiffuse + 2]};
            specular = {a[kAttrSpecular], a[kAttrSpecular + 1], a[kAttrSpecular + 2]};
        }
        color = {diffuse.x * s.baseColor.x + specular.x, diffuse.y * s.baseColor.y + specular.y,
                 diffuse.z * s.baseColor.z + specular.z};
        if (Debug)
            lighting = {diffuse.x + specular.x, diffuse.y + specular.y, diffuse.z + specular.z};
    }

    // Output merge (the depth test already passed when the fragment joined the batch).
    const std::uint32_t buffers = Debug ? fb.buffers : 0u;
    for (int i = 0; i < kLanes; ++i) {
        if (!(mask & (1u << i))) continue;
        const std::uint32_t p = first + std::uint32_t(i);
        fb.color[p] = get_lane(color, i);
        if (!Debug) continue;
        if (buffers & kBufferNormals) fb.normal[p] = get_lane(s.normal, i);
        if (buffers & kBufferLighting) fb.lighting[p] = get_lane(lighting, i);
        if (buffers & kBufferUv) fb.uv[p] = {a[kAttrUv][i], a[kAttrUv + 1][i]};
    }
}

template <int Model>
ShadeBatchFn for_model(bool textured, bool debug) {
    if (textured) return debug ? shade_batch<Model, true, true> : shade_batch<Model, true, false>;
    return debug ? shade_batch<Model, false, true> : shade_batch<Model, false, false>;
}

}  // namespace

ShadeBatchFn pixel_stage_for(const FrameUniforms& u, const FrameMaterial& m) {
    if (!u.settings.specialisePixelStage) return shade_batch<kAnyModel, true, true>;
    // Debug buffers that the pixel stage writes (overdraw is counted by the rasterizer).
    const bool debug = (u.settings.debugBuffers & (kBufferNormals | kBufferLighting | kBufferUv));
    const bool textured = m.texture != nullptr;
    switch (u.shading) {
        case ShadingModel::Flat:
            return for_model<int(ShadingModel::Flat)>(textured, debug);
        case ShadingModel::Gouraud:
            return for_model<int(ShadingModel::Gouraud)>(textured, debug);
        case ShadingModel::Phong:
            return for_model<int(ShadingModel::Phong)>(textured, debug);
        case ShadingModel::Pbr:
            return for_model<int(ShadingModel::Pbr)>(textured, debug);
    }
    return shade_batch<kAnyModel, true, true>;
}

}  // namespace stone
