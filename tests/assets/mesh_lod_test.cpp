// The geometry rung: decimation that reaches the asked share through UV and normal seams, keeps
// the surface closed and every corner's attributes on its own side of a seam.
#include "stone/assets/mesh_lod.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <tuple>

#include "stone/assets/scene_io.h"
#include "stone/model/error.h"
#include "stone/model/mesh_shapes.h"

namespace stone {
namespace {

// The sphere's UVs cut into longitudinal islands `slicesEach` slices wide, each with its own
// copies of its border vertices and its UVs moved to u in [2 island, 2 island + 1] (an atlas): a
// mesh that is mostly seams, as a real model's texture atlas makes it.
Mesh sphere_in_islands(std::size_t triangles, int slicesEach, int& islands) {
    const Mesh sphere = make_uv_sphere(triangles);
    Mesh m;
    m.materials = sphere.materials;
    m.normalsFromFile = m.uvsFromFile = true;
    float step = 1.0f;  // one slice: the smallest non-zero u
    for (const glm::vec2& uv : sphere.uvs)
        if (uv.x > 0.0f) step = std::min(step, uv.x);
    islands = 0;
    std::map<std::pair<std::uint32_t, int>, std::uint32_t> copies;
    for (std::size_t t = 0; t < sphere.triangle_count(); ++t) {
        float u0 = 1.0f;
        for (int k = 0; k < 3; ++k) u0 = std::min(u0, sphere.uvs[sphere.indices[3 * t + k]].x);
        const int island = int(std::lround(u0 / step)) / slicesEach;
        islands = std::max(islands, island + 1);
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = sphere.indices[3 * t + k];
            auto [it, added] = copies.try_emplace({v, island}, std::uint32_t(m.positions.size()));
            if (added) {
                m.positions.push_back(sphere.positions[v]);
                m.normals.push_back(sphere.normals[v]);
                m.uvs.push_back(sphere.uvs[v] + glm::vec2(2.0f * float(island), 0.0f));
            }
            m.indices.push_back(it->second);
        }
    }
    m.groups.push_back({0, std::uint32_t(m.triangle_count()), 0});
    return m;
}

// Every edge of the surface, its vertices merged by position (to 1e-4), used by exactly two
// triangles, once in each direction: no crack, no hole, no flipped triangle.
void expect_closed(const Mesh& m) {
    using Key = std::tuple<long, long, long>;
    std::map<Key, int> ids;
    const auto id = [&](std::uint32_t v) {
        const glm::vec3 p = m.positions[v] * 1e4f;
        return ids
            .try_emplace({std::lround(p.x), std::lround(p.y), std::lround(p.z)}, int(ids.size()))
            .first->second;
    };
    std::map<std::pair<int, int>, int> directed;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k)
            ++directed[{id(m.indices[3 * t + k]), id(m.indices[3 * t + (k + 1) % 3])}];
    for (const auto& [edge, uses] : directed) {
        ASSERT_EQ(uses, 1) << "edge " << edge.first << "-" << edge.second;
        ASSERT_EQ(directed.count({edge.second, edge.first}), 1u)
            << "edge " << edge.first << "-" << edge.second << " has one side";
    }
}

TEST(MeshLod, DecimatesASmoothSphereToTheAskedShareAndKeepsItClosed) {
    const Mesh sphere = make_uv_sphere(20000);
    const Mesh lod = decimate_mesh(sphere, 0.25f);
    validate_mesh(lod);
    EXPECT_NEAR(double(lod.triangle_count()), 0.25 * sphere.triangle_count(),
                0.05 * sphere.triangle_count());
    for (const glm::vec3& p : lod.positions) EXPECT_NEAR(glm::length(p), 1.0f, 1e-5f);
    const Bounds a = compute_bounds(sphere), b = compute_bounds(lod);
    EXPECT_NEAR(a.max.y, b.max.y, 1e-5f);  // the poles, where every slice's UV meets, stay
    EXPECT_NEAR(a.min.y, b.min.y, 1e-5f);
    EXPECT_NEAR(a.min.x, b.min.x, 0.02f);
    expect_closed(lod);
}

// A surface that is mostly seams (a model's texture atlas) still reaches the asked share,
// keeps its shape and stays closed, and no triangle takes a corner from another island.
TEST(MeshLod, SimplifiesAlongSeamsKeepingEachIslandsUvs) {
    int islands = 0;
    const Mesh m = sphere_in_islands(8000, 2, islands);
    ASSERT_GT(islands, 20);
    const Mesh lod = decimate_mesh(m, 0.25f);
    validate_mesh(lod);
    EXPECT_NEAR(double(lod.triangle_count()), 0.25 * m.triangle_count(), 0.05 * m.triangle_count());
    expect_closed(lod);
    for (std::size_t t = 0; t < lod.triangle_count(); ++t) {
        const glm::vec3 a = lod.positions[lod.indices[3 * t]],
                        b = lod.positions[lod.indices[3 * t + 1]],
                        c = lod.positions[lod.indices[3 * t + 2]];
        // Not flattened: a quarter of a unit sphere's 8000 triangles stay close to it.
        ASSERT_GT(glm::length(a + b + c) / 3.0f, 0.97f) << "triangle " << t;
        const int island = int(std::floor(lod.uvs[lod.indices[3 * t]].x / 2.0f));
        for (int k = 1; k < 3; ++k)
            ASSERT_EQ(int(std::floor(lod.uvs[lod.indices[3 * t + k]].x / 2.0f)), island)
                << "triangle " << t;
    }
}

// The circle's stones are flat-shaded boxes: each corner meets three faces' normals, so none of
// their triangles can go. Its ground disc is one smooth surface, and is simplified.
TEST(MeshLod, HardCornersStayAndSmoothSurfacesSimplify) {
    const Scene scene = load_scene(builtin_scene_path()).scene;
    const Mesh lod = decimate_mesh(*scene.mesh, 0.25f);
    validate_mesh(lod);
    ASSERT_EQ(lod.materials.size(), scene.mesh->materials.size());
    const auto triangles_of = [](const Mesh& m, const std::string& material) {
        std::uint32_t n = 0;
        for (const MaterialGroup& g : m.groups)
            if (m.materials[g.material].name == material) n += g.triangleCount;
        return n;
    };
    EXPECT_EQ(triangles_of(lod, "stone"), triangles_of(*scene.mesh, "stone"));
    EXPECT_LT(triangles_of(lod, "ground"), triangles_of(*scene.mesh, "ground") / 2);
    EXPECT_THROW(decimate_mesh(*scene.mesh, 0.0f), Error);
    EXPECT_THROW(decimate_mesh(*scene.mesh, 1.5f), Error);
}

// A flat square grid of kGrid x kGrid quads, `spacing` apart, facing up.
constexpr int kGrid = 12;
std::uint32_t grid_vertex(int i, int j) {
    return std::uint32_t(j * (kGrid + 1) + i);
}
Mesh flat_grid(float spacing) {
    Mesh m;
    for (int j = 0; j <= kGrid; ++j)
        for (int i = 0; i <= kGrid; ++i) {
            m.positions.push_back(
                {float(i - kGrid / 2) * spacing, 0.0f, float(j - kGrid / 2) * spacing});
            m.normals.push_back({0.0f, 1.0f, 0.0f});
            m.uvs.push_back({float(i) / kGrid, float(j) / kGrid});
        }
    const auto at = grid_vertex;
    for (int j = 0; j < kGrid; ++j)
        for (int i = 0; i < kGrid; ++i)
            m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j),
                                               at(i + 1, j + 1), at(i + 1, j)});
    m.materials.push_back(Material{});
    m.groups.push_back({0, std::uint32_t(m.triangle_count()), 0});
    return m;
}

// A fin on a flat grid (a third triangle on one of its edges) is more than OpenMesh's halfedges
// hold: it is kept as it is, and so are the two vertices it shares, while the flat grid around
// it simplifies.
TEST(MeshLod, ATriangleOpenMeshRefusesKeepsItsNeighbours) {
    Mesh m = flat_grid(1.0f);
    const std::uint32_t base0 = grid_vertex(5, 6), base1 = grid_vertex(6, 6);
    const glm::vec3 apex = 0.5f * (m.positions[base0] + m.positions[base1]) + glm::vec3(0, 1, 0);
    m.positions.push_back(apex);
    m.normals.push_back({0.0f, 0.0f, 1.0f});
    m.uvs.push_back({0.5f, 0.5f});
    m.indices.insert(m.indices.end(), {base0, base1, std::uint32_t(m.positions.size() - 1)});
    m.groups = {{0, std::uint32_t(m.triangle_count()), 0}};
    validate_mesh(m);

    const Mesh lod = decimate_mesh(m, 0.25f);
    validate_mesh(lod);
    EXPECT_LT(lod.triangle_count(), m.triangle_count() / 2);
    const auto uses_of = [&](const glm::vec3& p) {
        int uses = 0;
        for (std::uint32_t v : lod.indices) uses += lod.positions[v] == p;
        return uses;
    };
    EXPECT_EQ(uses_of(apex), 1);
    // The fin's base stays in the grid: the fin and at least one grid triangle on each corner.
    EXPECT_GE(uses_of(m.positions[base0]), 2);
    EXPECT_GE(uses_of(m.positions[base1]), 2);
}

// A mesh spanning most of float's range (its bounding box's diagonal overflows a float) is
// decimated like any other, not welded into one point.
TEST(MeshLod, AMeshSpanningMostOfFloatsRangeSimplifies) {
    const Mesh m = flat_grid(3e37f);
    validate_mesh(m);
    const Mesh lod = decimate_mesh(m, 0.25f);
    validate_mesh(lod);
    EXPECT_LT(lod.triangle_count(), m.triangle_count() / 2);
}

}  // namespace
}  // namespace stone
