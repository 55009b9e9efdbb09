// Procedural meshes: the benchmark sphere.
#include "stone/model/mesh_shapes.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "stone/assets/mesh_lod.h"
#include "stone/assets/scene_io.h"
#include "stone/model/error.h"

namespace stone {
namespace {

TEST(MeshShapes, UvSphereHasTheAskedTriangleCountAndFacesOutwards) {
    for (std::size_t n : {100u, 1000u, 100000u}) {
        const Mesh m = make_uv_sphere(n, 2.0f);
        EXPECT_NO_THROW(validate_mesh(m));
        EXPECT_NEAR(double(m.triangle_count()), double(n), 0.05 * double(n)) << n;
        for (std::size_t t = 0; t < m.triangle_count(); t += 7) {
            const glm::vec3 a = m.positions[m.indices[3 * t]],
                            b = m.positions[m.indices[3 * t + 1]],
                            c = m.positions[m.indices[3 * t + 2]];
            // Counter-clockwise seen from outside: the face normal points away from the centre.
            ASSERT_GT(glm::dot(glm::cross(b - a, c - a), a + b + c), 0.0f) << "triangle " << t;
        }
        for (const glm::vec3& p : m.positions) ASSERT_NEAR(glm::length(p), 2.0f, 1e-5f);
    }
}

// The geometry rung: a quarter of a smooth sphere's triangles, still a closed sphere of the same
// size (every vertex on it), its seam untouched.
TEST(MeshLod, DecimatesASmoothSphereToTheAskedShare) {
    const Mesh sphere = make_uv_sphere(20000);
    const Mesh lod = decimate_mesh(sphere, 0.25f);
    validate_mesh(lod);
    EXPECT_NEAR(double(lod.triangle_count()), 0.25 * sphere.triangle_count(),
                0.05 * sphere.triangle_count());
    for (const glm::vec3& p : lod.positions) EXPECT_NEAR(glm::length(p), 1.0f, 1e-5f);
    const Bounds a = compute_bounds(sphere), b = compute_bounds(lod);
    EXPECT_NEAR(a.max.y, b.max.y, 1e-5f);
    EXPECT_NEAR(a.min.x, b.min.x, 0.02f);
}

// The circle's stones are flat-shaded boxes, all seams: none of their triangles can go. Its
// ground disc is one smooth surface, and is simplified.
TEST(MeshLod, SeamsStayAndSmoothSurfacesSimplify) {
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
}  // namespace
}  // namespace stone
