// Drives the pipeline stages directly with clip coordinates = object coordinates (identity
// transforms), so a test can place vertices on exact pixel positions: pixel (px, py) of a WxH
// target is at x = 2 px / W - 1, y = 1 - 2 py / H.
#pragma once

#include <vector>

#include "pipeline/pipeline.h"
#include "stone/model/mesh.h"

namespace stone::test {

inline Mesh mesh_from_triangles(const std::vector<glm::vec4>& clipCorners) {
    Mesh m;
    for (const glm::vec4& c : clipCorners) {
        m.positions.push_back(glm::vec3(c));
        m.normals.push_back({0, 0, 1});
        m.uvs.push_back({0, 0});
        m.indices.push_back(std::uint32_t(m.indices.size()));
    }
    m.materials.push_back(Material{});
    m.groups.push_back({0, std::uint32_t(m.triangle_count()), 0});
    return m;
}

// NDC position of a pixel-space point (x right, y down).
inline glm::vec4 at_pixel(double x, double y, int w, int h, float clipW = 1.0f) {
    return glm::vec4(float(2.0 * x / w - 1.0) * clipW, float(1.0 - 2.0 * y / h) * clipW, 0.0f,
                     clipW);
}

struct StageResult {
    TransformedVertices vertices;  // the triangles point into these two
    SetupStorage storage;
    std::vector<RasterTriangle> triangles;
    SetupCounts counts;
    Framebuffer fb;  // overdraw = how many triangles covered each pixel
};

// Vertices are given directly in clip space: (x, y, z, w) per corner, three per triangle; or,
// with a clipFromWorld matrix, in world space (w ignored) with that camera and near plane.
inline StageResult run_stages(const std::vector<glm::vec4>& clipCorners, int w, int h,
                              bool cull = false, const glm::mat4* clipFromWorld = nullptr,
                              float nearPlane = 0.01f, int subpixelBits = 8) {
    Mesh mesh = mesh_from_triangles(clipCorners);
    FrameUniforms u;
    u.clipFromWorld = clipFromWorld ? *clipFromWorld : glm::mat4(1.0f);
    u.worldFromObject = glm::mat4(1.0f);
    u.worldNormalFromObject = glm::mat3(1.0f);
    u.cameraPosition = glm::vec3(0, 0, 5);
    u.materials.push_back(
        {glm::vec3(1.0f), nullptr, 0.0f, 1.0f, Highlight(1.0f, false), 0.0f, 0.5f, nullptr});
    u.shading = ShadingModel::Gouraud;
    u.background = glm::vec3(0.0f);
    u.settings.width = w;
    u.settings.height = h;
    u.settings.backfaceCulling = cull;
    u.settings.subpixelBits = subpixelBits;
    u.nearPlane = nearPlane;
    u.farPlane = 100.0f;

    StageResult r;
    TransformedVertices& vertices = r.vertices;
    vertices.resize(mesh.positions.size());
    std::vector<std::uint32_t> material(mesh.positions.size(), 0);
    run_vertex_stage(mesh, u, material, 0, mesh.positions.size(), vertices);
    // w is not a position component: the vertex stage computed clip = (x, y, z, 1); restore w.
    if (!clipFromWorld)
        for (std::size_t i = 0; i < vertices.vertices.size(); ++i) {
            vertices.vertices[i].clip = clipCorners[i];
            vertices.corners[i] = finish_clip_vertex(u, clip_planes_for(u), clipCorners[i]);
        }

    std::vector<std::uint32_t> triMaterial(mesh.triangle_count(), 0);
    run_primitive_setup(mesh, u, vertices, triMaterial, 0, mesh.triangle_count(), r.triangles,
                        r.storage, r.counts);
    std::vector<const RasterTriangle*> list;
    for (const RasterTriangle& t : r.triangles) list.push_back(&t);
    TileVisibility tile;
    tile.reset(0, 0, w, h);
    tile.cover_all();  // every pixel of the tile's storage written, for the copy below
    TileBuffers buffers;
    buffers.prepare(tile, kBufferOverdraw | kBufferUv);
    rasterize_into(list.data(), list.size(), tile, buffers);
    shade_tile(u, tile, buffers);
    r.fb.resize(w, h, kBufferOverdraw | kBufferUv);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + x, p = tile.pixel(x, y);
            r.fb.color[i] = buffers.color[p];
            r.fb.depth[i] = buffers.depth[p];
            r.fb.overdraw[i] = buffers.overdraw[p];
            r.fb.uv[i] = buffers.uv[p];
        }
    return r;
}

}  // namespace stone::test
