// Computed normals: smooth across shallow edges and UV seams, hard across creases.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "stone/assets/mesh_io.h"

namespace stone {
namespace {

Mesh strip(float foldDegrees, bool seam) {
    // Two quads meeting at x = 0, the second folded down by foldDegrees.
    const float a = glm::radians(foldDegrees);
    Mesh m;
    m.positions = {{-1, 0, 0},
                   {0, 0, 0},
                   {0, 0, -1},
                   {-1, 0, -1},
                   {0, 0, 0},
                   {std::cos(a), -std::sin(a), 0},
                   {std::cos(a), -std::sin(a), -1},
                   {0, 0, -1}};
    m.uvs.assign(8, {0, 0});
    if (seam) m.uvs[4] = m.uvs[7] = {0.5f, 0.5f};  // a UV seam along the shared edge
    m.normals.assign(8, glm::vec3(0.0f));
    m.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    m.materials.push_back(Material{});
    m.groups.push_back({0, 4, 0});
    return m;
}

TEST(ComputeNormals, ShallowEdgeIsSmoothEvenAcrossAUvSeam) {
    Mesh m = strip(20.0f, true);
    compute_normals(m, 60.0f);
    // The shared edge's corners on both sides get the same, averaged normal.
    const glm::vec3 left = m.normals[m.indices[1]];
    const glm::vec3 right = m.normals[m.indices[6]];
    EXPECT_NEAR(glm::dot(left, right), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::degrees(std::acos(left.y)), 10.0f, 0.1f);
}

// A cone of 5,000 slices meets at its apex with 5,000 distinct face normals: past the limit for
// the crease there, the apex's corners share the weighted sum of all (the axis), in time linear
// in the slices; the rim keeps the crease rule.
TEST(ComputeNormals, AVertexOfThousandsOfFacesStaysLinear) {
    constexpr int n = 5000;
    Mesh m;
    m.positions.push_back({0, 1, 0});
    for (int i = 0; i < n; ++i) {
        const float a = 6.2831853f * float(i) / n;
        m.positions.push_back({std::cos(a), 0, std::sin(a)});
    }
    for (int i = 0; i < n; ++i)
        m.indices.insert(m.indices.end(),
                         {0u, std::uint32_t(1 + (i + 1) % n), std::uint32_t(1 + i)});
    m.uvs.assign(m.positions.size(), {0, 0});
    m.normals.assign(m.positions.size(), glm::vec3(0.0f));
    m.materials.push_back(Material{});
    m.groups.push_back({0, std::uint32_t(n), 0});
    compute_normals(m, 60.0f);
    for (std::size_t c = 0; c < m.indices.size(); c += 3) {
        const glm::vec3 apex = m.normals[m.indices[c]];
        ASSERT_NEAR(apex.y, 1.0f, 1e-4f);
        const glm::vec3 rim = m.normals[m.indices[c + 1]];
        ASSERT_GT(rim.y, 0.5f);  // the slope's own normal leans up at 45 degrees
        ASSERT_LT(rim.y, 0.8f);
    }
}

TEST(ComputeNormals, CreaseStaysHard) {
    Mesh m = strip(80.0f, false);
    compute_normals(m, 60.0f);
    EXPECT_NEAR(m.normals[m.indices[1]].y, 1.0f, 1e-5f);
    EXPECT_NEAR(glm::degrees(std::acos(m.normals[m.indices[6]].y)), 80.0f, 0.1f);
}

}  // namespace
}  // namespace stone
