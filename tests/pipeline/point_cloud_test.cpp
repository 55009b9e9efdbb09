// Point clouds: files with vertices and no faces load as points (normals from the file or
// estimated) and draw as lit squares of the chosen size, in the renderer and the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <sstream>

#include "render_helpers.h"
#include "stone/assets/mesh_io.h"
#include "stone/measure/reference_render.h"
#include "stone/model/error.h"
#include "temp_dir.h"

namespace stone {
namespace {

// Points spread evenly over the unit sphere (a Fibonacci lattice).
std::vector<glm::vec3> sphere_points(int n) {
    std::vector<glm::vec3> out;
    for (int i = 0; i < n; ++i) {
        const float z = 1.0f - 2.0f * (float(i) + 0.5f) / float(n);
        const float r = std::sqrt(1.0f - z * z);
        const float phi = 2.39996323f * float(i);
        out.push_back({r * std::cos(phi), z, r * std::sin(phi)});
    }
    return out;
}

std::string ply_with_normals(const std::vector<glm::vec3>& points) {
    std::ostringstream s;
    s << "ply\nformat ascii 1.0\nelement vertex " << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty "
         "float ny\nproperty float nz\nend_header\n";
    for (const glm::vec3& p : points)
        s << p.x << " " << p.y << " " << p.z << " " << p.x << " " << p.y << " " << p.z << "\n";
    return s.str();
}

std::string off_without_normals(const std::vector<glm::vec3>& points) {
    std::ostringstream s;
    s << "OFF\n" << points.size() << " 0 0\n";
    for (const glm::vec3& p : points) s << p.x << " " << p.y << " " << p.z << "\n";
    return s.str();
}

TEST(PointCloud, FilesWithVerticesAndNoFacesLoadAsPoints) {
    test::TempDir dir;
    const std::vector<glm::vec3> sphere = sphere_points(2000);
    const LoadedMesh ply = load_mesh(dir.write("s.ply", ply_with_normals(sphere)));
    EXPECT_EQ(ply.mesh.points.size(), 2000u);
    EXPECT_EQ(ply.mesh.triangle_count(), 0u);
    EXPECT_TRUE(ply.mesh.normalsFromFile);
    EXPECT_NEAR(glm::dot(ply.mesh.normals[7], ply.mesh.positions[7]), 1.0f, 1e-3f);

    // Without normals (OFF, OBJ): estimated from the nearest points, pointing outwards.
    for (const LoadedMesh& m : {load_mesh(dir.write("s.off", off_without_normals(sphere))),
                                load_mesh(dir.write("s.obj", [&] {
                                    std::ostringstream s;
                                    for (const glm::vec3& p : sphere)
                                        s << "v " << p.x << " " << p.y << " " << p.z << "\n";
                                    return s.str();
                                }()))}) {
        ASSERT_EQ(m.mesh.points.size(), 2000u);
        EXPECT_FALSE(m.mesh.normalsFromFile);
        std::size_t radial = 0;
        for (std::uint32_t p : m.mesh.points)
            radial += glm::dot(m.mesh.normals[p], glm::normalize(m.mesh.positions[p])) > 0.95f;
        EXPECT_GT(radial, 1950u);
    }

    // MeshLab's point cloud in Debian's assimp-testmodels: v and vn lines, one each per point.
    const LoadedMesh meshlab = load_mesh("/usr/share/assimp/models/OBJ/point_cloud.obj");
    EXPECT_EQ(meshlab.mesh.points.size(), 3u);
    EXPECT_TRUE(meshlab.mesh.normalsFromFile);
    EXPECT_NEAR(meshlab.mesh.normals[0].z, 0.957989f, 1e-4f);

    // A file that declares faces is not a point cloud when they are all unusable.
    EXPECT_THROW(load_mesh(dir.write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 9\n")),
                 Error);
}

Scene one_point_scene() {
    Mesh mesh;
    mesh.positions = {{0.0f, 0.0f, 0.0f}};
    mesh.normals = {{0.0f, 0.0f, 1.0f}};
    mesh.uvs = {{0.0f, 0.0f}};
    mesh.points = {0};
    mesh.materials.push_back(Material{});
    Scene scene;
    scene.mesh = std::make_shared<const Mesh>(mesh);
    scene.camera.eye = {0.0f, 0.0f, 3.0f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.stars.enabled = false;
    scene.background = glm::vec3(0.0f);
    scene.lights.directional.push_back({});
    scene.lights.directional[0].direction = {0.0f, 0.0f, -1.0f};  // toward the point's face
    return scene;
}

std::size_t lit_pixels(const Image8& image) {
    std::size_t lit = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4)
        lit += image.rgba[i] + image.rgba[i + 1] + image.rgba[i + 2] > 150;
    return lit;
}

// A point is a lit square pointSize pixels across, at any distance, in the renderer and the
// reference alike.
TEST(PointCloud, EachPointIsALitSquareOfThePointSize) {
    const Scene scene = one_point_scene();
    Renderer renderer;
    for (const float size : {4.0f, 10.0f}) {
        RenderSettings s{.width = 160, .height = 120};
        s.pointSize = size;
        const Image8 image = test::render_color(renderer, scene, s);
        EXPECT_EQ(lit_pixels(image), std::size_t(size * size)) << size;
        EXPECT_EQ(lit_pixels(render_reference(scene, s)), std::size_t(size * size)) << size;
        Scene far = scene;
        far.camera.eye = {0.0f, 0.0f, 30.0f};
        EXPECT_EQ(lit_pixels(test::render_color(renderer, far, s)), std::size_t(size * size));
    }
    // The light arrives on the point's face: lit brighter than the ambient term alone.
    Scene dark = scene;
    dark.lights.directional[0].direction = {0.0f, 0.0f, 1.0f};
    RenderSettings s{.width = 160, .height = 120};
    EXPECT_EQ(lit_pixels(test::render_color(renderer, dark, s)), 0u);
    RenderSettings absurd = s;
    absurd.pointSize = 0.0f;
    EXPECT_THROW(test::render_color(renderer, scene, absurd), Error);
}

}  // namespace
}  // namespace stone
