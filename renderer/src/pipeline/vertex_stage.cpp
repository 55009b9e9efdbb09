// Vertex stage: object -> world -> clip, world normal, UV; Gouraud lighting evaluated here in
// world space and carried to the pixels as the vertex's light colour.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <glm/geometric.hpp>

#include "pipeline.h"
#include "stone/model/math.h"

namespace stone {

namespace {

// Gouraud light of a packet of vertices of material m: eight vertices cost about what one does.
void light_packet(const FrameUniforms& u, const FrameMaterial& m, const Vec3Packet& position,
                  const Vec3Packet& normal, Vec3Packet& diffuse, Vec3Packet& specular) {
    SurfacePacket s{};
    s.position = position;
    s.normal = normal;
    set_material(s, m);
    shade_blinn_phong_packet(u.lights, s, u.cameraPosition, diffuse, specular);
}

// Lane i of p into a[0], a[1], a[2].
void put_lane(float* a, const Vec3Packet& p, int i) {
    a[0] = p.x[i];
    a[1] = p.y[i];
    a[2] = p.z[i];
}

// Gouraud light for vertices [first, first + count) (count <= kLanes, one material), from their
// stored world positions and normals.
void light_vertices(const FrameUniforms& u, const FrameMaterial& m, ClipVertex* out, int count) {
    Vec3Packet position{}, normal{};  // unused lanes stay zero
    for (int i = 0; i < count; ++i) {
        const float* a = out[i].attr.data();
        set_lane(position, i, {a[kAttrWorldPos], a[kAttrWorldPos + 1], a[kAttrWorldPos + 2]});
        set_lane(normal, i, {a[kAttrNormal], a[kAttrNormal + 1], a[kAttrNormal + 2]});
    }
    Vec3Packet diffuse, specular;
    light_packet(u, m, position, normal, diffuse, specular);
    for (int i = 0; i < count; ++i) {
        put_lane(&out[i].attr[kAttrDiffuse], diffuse, i);
        put_lane(&out[i].attr[kAttrSpecular], specular, i);
    }
}

// Row r of m applied to (p, 1) on every lane, in glm's order of operations for a mat4 times a
// vec4: (c0 x + c1 y) + (c2 z + c3 w), w = 1 making c3 w exactly c3.
Lanes transform_row(const glm::mat4& m, int r, const Vec3Packet& p) {
    return (m[0][r] * p.x + m[1][r] * p.y) + (m[2][r] * p.z + m[3][r]);
}

// The first `count` of kLanes vec3s from `in`, the rest repeating the last one.
Vec3Packet load_vertices(const glm::vec3* in, int count) {
    if (count == kLanes) return load_interleaved(in);
    glm::vec3 padded[kLanes];
    for (int i = 0; i < kLanes; ++i) padded[i] = in[std::min(i, count - 1)];
    return load_interleaved(padded);
}

// The four columns a..d as four rows (row i: a[i], b[i], c[i], d[i]), each stored to
// out + i * stride bytes.
void store_rows4(Ints4 a, Ints4 b, Ints4 c, Ints4 d, char* out, std::size_t stride) {
    const Ints4 ab0 = STONE_SHUFFLE(Ints4, a, b, 0, 4, 1, 5),
                ab1 = STONE_SHUFFLE(Ints4, a, b, 2, 6, 3, 7);
    const Ints4 cd0 = STONE_SHUFFLE(Ints4, c, d, 0, 4, 1, 5),
                cd1 = STONE_SHUFFLE(Ints4, c, d, 2, 6, 3, 7);
    const Ints4 rows[4] = {
        STONE_SHUFFLE(Ints4, ab0, cd0, 0, 1, 4, 5), STONE_SHUFFLE(Ints4, ab0, cd0, 2, 3, 6, 7),
        STONE_SHUFFLE(Ints4, ab1, cd1, 0, 1, 4, 5), STONE_SHUFFLE(Ints4, ab1, cd1, 2, 3, 6, 7)};
    for (int i = 0; i < 4; ++i)
        std::memcpy(out + std::size_t(i) * stride, &rows[i], sizeof rows[i]);
}

// The eight columns as eight rows (row i: lane i of each column), each stored to out + i * stride
// bytes.
void store_rows8(const Lanes (&column)[kLanes], char* out, std::size_t stride) {
    Lanes rows[kLanes];
    transpose_lanes(column, rows);
    for (int i = 0; i < kLanes; ++i)
        std::memcpy(out + std::size_t(i) * stride, &rows[i], sizeof rows[i]);
}

// finish_clip_vertex for half `half` of the packet `clip` (lanes 4 half to 4 half + 3): its
// formulas (ClipPlanes::outcode, viewport_outcode, screen_point) on four lanes of doubles, into
// corners[0..3].
void finish_clip_lanes(const FrameUniforms& u, const ClipPlanes& planes, const Lanes clip[4],
                       int half, VertexCorner* corners) {
    const auto row = [&](int r) {
        return __builtin_convertvector(half_of(clip[r], half), Doubles4);
    };
    const Doubles4 x = row(0), y = row(1), z = row(2), w = row(3);
    // Comparisons of doubles give long lanes in GCC, long long lanes in Clang: cast to Longs4.
    const auto finite_lanes = [](Doubles4 v) {
        return Longs4((v >= -3.4028235e38) & (v <= 3.4028235e38));  // false for NaN too
    };
    const Longs4 finite = finite_lanes(x) & finite_lanes(y) & finite_lanes(z) & finite_lanes(w);
    const Longs4 outcode = finite ? Longs4(planes.outcode(x, y, z, w)) : Longs4{} + 0x3F;
    const Longs4 viewportOut = finite ? Longs4(viewport_outcode(x, y, w)) : Longs4{};
    const Longs4 inside = Longs4(outcode == 0);
    const ScreenPoint<Doubles4> p =
        screen_point(x, y, z, inside ? w : Doubles4{} + 1.0, u.settings.width, u.settings.height,
                     u.settings.subpixelBits);
    const std::int32_t step = kSubpixelOne >> u.settings.subpixelBits;
    const auto lanes_inside = [&](Doubles4 v) { return inside ? v : Doubles4{}; };
    const Ints4 sx = __builtin_convertvector(lanes_inside(p.x), Ints4) * step;
    const Ints4 sy = __builtin_convertvector(lanes_inside(p.y), Ints4) * step;
    const Floats4 sz = saturate(__builtin_convertvector(lanes_inside(p.z), Floats4));
    const Floats4 sw = __builtin_convertvector(lanes_inside(p.invW), Floats4);
    static_assert(offsetof(VertexCorner, screen) == 0 && sizeof(ScreenVertex) == sizeof(Ints4));
    store_rows4(sx, sy, Ints4(sz), Ints4(sw), reinterpret_cast<char*>(corners), sizeof *corners);
    for (int i = 0; i < 4; ++i) {
        corners[i].outcode = std::uint8_t(outcode[i]);
        corners[i].viewportOut = std::uint8_t(viewportOut[i]);
        corners[i].finite = finite[i] != 0;
    }
}

// Vertices [first, first + count) of the mesh (count <= kLanes) to world and clip space, with
// finish_clip_vertex's outcodes and snapped positions, one lane per vertex. This file is built
// without fused multiply-adds, so every lane rounds as glm's and finish_clip_vertex's scalar
// arithmetic does: primitive setup snaps the unmodified corners of a clipped triangle again with
// to_screen, and they must land where the neighbouring unclipped triangles put them.
// With `light` (Gouraud, every one of the vertices of that material) they are lit here, from the
// lanes at hand; else their light is left zero.
STONE_PACKET_CLONES
void transform_vertices(const Mesh& mesh, const FrameUniforms& u, const ClipPlanes& planes,
                        std::size_t first, int count, const FrameMaterial* light, ClipVertex* out,
                        VertexCorner* corners) {
    const Vec3Packet position = load_vertices(&mesh.positions[first], count);
    const Vec3Packet normal = load_vertices(&mesh.normals[first], count);
    const glm::mat4& w = u.worldFromObject;
    const Vec3Packet world{transform_row(w, 0, position), transform_row(w, 1, position),
                           transform_row(w, 2, position)};
    const glm::mat3& nm = u.worldNormalFromObject;
    const Vec3Packet worldNormal =
        normalize_lanes({nm[0][0] * normal.x + nm[1][0] * normal.y + nm[2][0] * normal.z,
                         nm[0][1] * normal.x + nm[1][1] * normal.y + nm[2][1] * normal.z,
                         nm[0][2] * normal.x + nm[1][2] * normal.y + nm[2][2] * normal.z},
                        broadcast({0.0f, 0.0f, 1.0f}));
    const glm::mat4& c = u.clipFromWorld;
    const Lanes clip[4] = {transform_row(c, 0, world), transform_row(c, 1, world),
                           transform_row(c, 2, world), transform_row(c, 3, world)};

    // A whole packet goes straight to `out` and `corners`, a partial one through copies.
    const bool whole = count == kLanes;
    VertexCorner cornerCopy[kLanes];
    VertexCorner* cornersTo = whole ? corners : cornerCopy;
    for (int half = 0; half < 2; ++half)
        finish_clip_lanes(u, planes, clip, half, cornersTo + 4 * half);

    Vec3Packet diffuse{}, specular{};
    if (light) light_packet(u, *light, world, worldNormal, diffuse, specular);

    // Each vertex's 18 floats (clip, then the attributes) from the columns, by eight: floats
    // 0-7, 8-15 and 10-17 (the last overlapping the second with the same values).
    static_assert(offsetof(ClipVertex, attr) == sizeof(glm::vec4) &&
                  sizeof(ClipVertex) == (4 + kAttrCount) * sizeof(float) && kAttrCount == 14);
    static_assert(kAttrWorldPos == 0 && kAttrNormal == 3 && kAttrUv == 6 && kAttrDiffuse == 8 &&
                  kAttrSpecular == 11);
    glm::vec2 uvCopy[kLanes];
    const glm::vec2* uvs = &mesh.uvs[first];
    if (!whole) {
        for (int i = 0; i < kLanes; ++i) uvCopy[i] = uvs[std::min(i, count - 1)];
        uvs = uvCopy;
    }
    Lanes uvLow, uvHigh;  // u0 v0 .. u3 v3, u4 v4 .. u7 v7
    std::memcpy(&uvLow, uvs, sizeof uvLow);
    std::memcpy(&uvHigh, reinterpret_cast<const float*>(uvs) + kLanes, sizeof uvHigh);
    const Lanes uvU = STONE_SHUFFLE(LaneInts, uvLow, uvHigh, 0, 2, 4, 6, 8, 10, 12, 14);
    const Lanes uvV = STONE_SHUFFLE(LaneInts, uvLow, uvHigh, 1, 3, 5, 7, 9, 11, 13, 15);
    ClipVertex vertexCopy[kLanes];
    char* to = reinterpret_cast<char*>(whole ? out : vertexCopy);
    const Lanes floats0[kLanes] = {clip[0], clip[1], clip[2], clip[3],
                                   world.x, world.y, world.z, worldNormal.x};
    const Lanes floats8[kLanes] = {worldNormal.y, worldNormal.z, uvU,       uvV,
                                   diffuse.x,     diffuse.y,     diffuse.z, specular.x};
    const Lanes floats10[kLanes] = {uvU,       uvV,        diffuse.x,  diffuse.y,
                                    diffuse.z, specular.x, specular.y, specular.z};
    store_rows8(floats0, to, sizeof(ClipVertex));
    store_rows8(floats8, to + 8 * sizeof(float), sizeof(ClipVertex));
    store_rows8(floats10, to + 10 * sizeof(float), sizeof(ClipVertex));
    if (!whole) {
        std::copy_n(vertexCopy, count, out);
        std::copy_n(cornerCopy, count, corners);
    }
}

}  // namespace

void run_vertex_stage(const Mesh& mesh, const FrameUniforms& u,
                      const std::vector<std::uint32_t>& vertexMaterial, std::size_t first,
                      std::size_t last, TransformedVertices& out) {
    const ClipPlanes planes = clip_planes_for(u);
    ClipVertex* vertices = out.vertices.data();
    const bool gouraud = u.shading == ShadingModel::Gouraud;
    for (std::size_t i = first; i < last; i += kLanes) {
        const std::size_t end = std::min(i + kLanes, last);
        // A packet of one material is lit with its transform; else by runs of one material.
        const std::uint32_t material = vertexMaterial[i];
        bool one = gouraud;
        for (std::size_t k = i + 1; k < end && one; ++k) one = vertexMaterial[k] == material;
        transform_vertices(mesh, u, planes, i, int(end - i), one ? &u.materials[material] : nullptr,
                           vertices + i, out.corners.data() + i);
        if (!gouraud || one) continue;
        for (std::size_t run = i; run < end;) {
            const std::uint32_t m = vertexMaterial[run];
            std::size_t next = run + 1;
            while (next < end && vertexMaterial[next] == m) ++next;
            light_vertices(u, u.materials[m], vertices + run, int(next - run));
            run = next;
        }
    }
}

}  // namespace stone
