// Procedural meshes: the benchmark sphere.
#include "stone/model/mesh_shapes.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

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

}  // namespace
}  // namespace stone
