// The vertex stage runs eight vertices to a packet; its outcodes and snapped positions must be
// exactly what finish_clip_vertex (the scalar code primitive setup's clipping path relies on)
// gives for the clip position it stored, or a clipped triangle and its unclipped neighbour would
// put a shared corner on different grid points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pipeline/pipeline.h"
#include "stone/model/mesh.h"
#include "stone/model/scene.h"

namespace stone {
namespace {

FrameUniforms uniforms(const glm::mat4& clipFromWorld, int width, int height, int subpixelBits) {
    FrameUniforms u;
    u.clipFromWorld = clipFromWorld;
    u.worldFromObject = glm::mat4(1.0f);
    u.worldNormalFromObject = glm::mat3(1.0f);
    u.materials.push_back(
        {glm::vec3(1.0f), nullptr, 0.0f, 1.0f, Highlight(1.0f, false), 0.0f, 0.5f, nullptr});
    u.shading = ShadingModel::Phong;
    u.settings.width = width;
    u.settings.height = height;
    u.settings.subpixelBits = subpixelBits;
    u.nearPlane = 0.05f;
    u.farPlane = 100.0f;
    return u;
}

void expect_as_scalar(const Mesh& mesh, const FrameUniforms& u) {
    TransformedVertices out;
    out.resize(mesh.positions.size());
    const std::vector<std::uint32_t> material(mesh.positions.size(), 0);
    run_vertex_stage(mesh, u, material, 0, mesh.positions.size(), out);
    const ClipPlanes planes = clip_planes_for(u);
    int inside = 0, outside = 0;
    for (std::size_t i = 0; i < out.vertices.size(); ++i) {
        SCOPED_TRACE(i);
        const ClipVertex& v = out.vertices[i];
        const VertexCorner& c = out.corners[i];
        const VertexCorner scalar = finish_clip_vertex(u, planes, v.clip);
        EXPECT_EQ(c.finite, scalar.finite);
        EXPECT_EQ(c.outcode, scalar.outcode);
        EXPECT_EQ(c.viewportOut, scalar.viewportOut);
        EXPECT_EQ(c.screen.x, scalar.screen.x);
        EXPECT_EQ(c.screen.y, scalar.screen.y);
        EXPECT_EQ(c.screen.z, scalar.screen.z);
        EXPECT_EQ(c.screen.invW, scalar.screen.invW);
        (c.outcode == 0 ? inside : outside)++;
        // Attributes: world position, unit normal, uv.
        const glm::vec3 world = glm::vec3(u.worldFromObject * glm::vec4(mesh.positions[i], 1));
        if (is_finite(world)) {
            EXPECT_NEAR(v.attr[kAttrWorldPos], world.x, 1e-6f * (1 + std::abs(world.x)));
            EXPECT_NEAR(v.attr[kAttrWorldPos + 2], world.z, 1e-6f * (1 + std::abs(world.z)));
        }
        EXPECT_NEAR(
            std::hypot(v.attr[kAttrNormal], v.attr[kAttrNormal + 1], v.attr[kAttrNormal + 2]), 1.0f,
            1e-5f);
        EXPECT_EQ(v.attr[kAttrUv], mesh.uvs[i].x);
    }
    EXPECT_GT(inside, 0);
    EXPECT_GT(outside, 0);
}

Mesh points(const std::vector<glm::vec3>& positions) {
    Mesh m;
    m.positions = positions;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        m.normals.push_back({float(i % 3), 1.0f, -float(i % 5)});
        m.uvs.push_back({float(i) * 0.01f, 0.5f});
    }
    return m;
}

TEST(VertexStage, PacketsSnapAndClassifyAsTheScalarCode) {
    // A camera's view of points spread wide: in front of and behind the eye, inside the frame,
    // in the guard band and beyond it, past the far plane, on the near plane; plus non-finite
    // and huge coordinates. 1003 points: the last packet is partly empty.
    Camera camera;
    const glm::mat4 clipFromWorld =
        clip_from_view(camera, 640.0f / 360.0f) * view_from_world(camera);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> near(-3.0f, 3.0f), far(-400.0f, 400.0f);
    std::vector<glm::vec3> p;
    for (int i = 0; i < 1000; ++i) {
        auto& d = i % 4 == 0 ? far : near;
        p.push_back({d(rng), d(rng), d(rng)});
    }
    const float inf = std::numeric_limits<float>::infinity();
    p.push_back({std::nanf(""), 0.0f, 0.0f});
    p.push_back({inf, 1.0f, 0.0f});
    p.push_back({1e30f, -1e30f, 1e30f});
    expect_as_scalar(points(p), uniforms(clipFromWorld, 640, 360, 8));
    expect_as_scalar(points(p), uniforms(clipFromWorld, 333, 77, 4));
}

TEST(VertexStage, TiesOnTheSnappingGridRoundAsTheScalarCode) {
    // Identity transforms (clip = position, w = 1) put points exactly half-way between two grid
    // points of a 64x64 frame: x = (k + 1/2) / 8192 - 1 is (k + 1/2) / 256 pixels from the left.
    std::vector<glm::vec3> p;
    for (int k = 0; k < 200; ++k)
        p.push_back({(float(k) + 0.5f) / 8192.0f - 1.0f, 1.0f - (float(k) + 0.5f) / 8192.0f, 0.0f});
    p.push_back({5000.0f, 0.0f, 0.0f});  // beyond the guard band
    expect_as_scalar(points(p), uniforms(glm::mat4(1.0f), 64, 64, 8));
}

}  // namespace
}  // namespace stone
