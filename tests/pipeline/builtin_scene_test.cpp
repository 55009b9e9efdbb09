// The built-in scene as a new user first sees it: lit by its lights, not from behind.
#include <gtest/gtest.h>

#include <cmath>

#include "render_helpers.h"
#include "stone/assets/scene_io.h"
#include "stone/model/color.h"
#include "stone/model/mesh_shapes.h"

namespace stone {
namespace {

TEST(BuiltinScene, HasTheOriginalLabsLights) {
    const LoadedScene s = load_scene(builtin_scene_path());
    EXPECT_TRUE(s.warnings.empty());
    const Scene& sc = s.scene;
    ASSERT_EQ(sc.lights.directional.size(), 1u);
    EXPECT_EQ(sc.lights.directional[0].direction, glm::vec3(-0.577f, -0.577f, 0.577f));
    EXPECT_EQ(pack_color(sc.lights.directional[0].color), 0xFFC0C0F0u);
    ASSERT_EQ(sc.lights.point.size(), 1u);
    EXPECT_EQ(sc.lights.point[0].position, glm::vec3(-1.0f, 0.5f, 1.0f));
    EXPECT_EQ(pack_color(sc.lights.point[0].color), 0xFFFFFF00u);
    EXPECT_TRUE(sc.lights.point[0].pulse.enabled);
    EXPECT_EQ(sc.stars.count, 3000);
    const Bounds b = compute_bounds(*sc.mesh);
    EXPECT_NEAR(b.min.x, -1.9f, 0.05f);
    EXPECT_NEAR(b.max.z, 1.9f, 0.05f);
    EXPECT_NEAR(b.min.y, 0.0f, 0.02f);
    EXPECT_GT(sc.mesh->triangle_count(), 500u);
    EXPECT_EQ(sc.mesh->materials.size(), 2u);
    for (const Material& m : sc.mesh->materials) EXPECT_FALSE(m.textureMissing);
}

// The stone faces the camera sees (drawn pixels whose normal is within 45 degrees of horizontal:
// not the ground, not the tops) and how many of them each light reaches.
struct Reach {
    int stonePixels = 0;
    int directional = 0;
    int point = 0;
};

Reach light_reach(const Scene& scene) {
    Renderer renderer;
    RenderSettings settings;
    settings.width = 640;
    settings.height = 360;
    // At the pulse's largest radius.
    if (!scene.lights.point.empty() && scene.lights.point[0].pulse.enabled)
        settings.timeSeconds = scene.lights.point[0].pulse.periodSeconds * 0.5f;
    const std::uint32_t views = view_bit(View::Normals) | view_bit(View::Lighting);
    // Each light alone, without ambient: the lighting view is then the light that one brings.
    auto alone = [&](bool directional, bool point) {
        Scene s = scene;
        s.lights.ambient.strength = 0.0f;
        s.stars.enabled = false;
        for (DirectionalLight& d : s.lights.directional) d.enabled = directional;
        for (PointLight& p : s.lights.point) p.enabled = point;
        return test::render_floats(renderer, s, settings, views);
    };
    const Framebuffer directional = alone(true, false);
    const Framebuffer point = alone(false, true);
    auto brought = [](const glm::vec3& v) { return v.x + v.y + v.z > 0.3f; };
    Reach reach;
    for (std::size_t i = 0; i < directional.depth.size(); ++i) {
        if (directional.depth[i] >= 1.0f || std::fabs(directional.normal[i].y) > 0.7f) continue;
        ++reach.stonePixels;
        reach.directional += brought(directional.lighting[i]);
        reach.point += brought(point.lighting[i]);
    }
    return reach;
}

// The original lab's directional light travels toward +z; a camera looking toward -z (as ours
// did) saw it light 13% of the stone faces. The default camera looks across it.
TEST(BuiltinScene, ItsLightsReachTheStoneFacesTheCameraSees) {
    const Scene scene = load_scene(builtin_scene_path()).scene;
    ASSERT_EQ(scene.lights.directional.size(), 1u);
    ASSERT_EQ(scene.lights.point.size(), 1u);
    const Reach reach = light_reach(scene);
    ASSERT_GT(reach.stonePixels, 640 * 360 / 20);
    EXPECT_GT(reach.directional, reach.stonePixels * 6 / 10)
        << reach.directional << " of " << reach.stonePixels;
    EXPECT_GT(reach.point, reach.stonePixels / 100) << reach.point << " of " << reach.stonePixels;

    // The same measure fails the camera behind the light.
    Scene behind = scene;
    behind.camera.eye = {0.5f, 1.45f, 3.95f};
    behind.camera.target = {-0.3f, 0.3f, 0.4f};
    const Reach back = light_reach(behind);
    EXPECT_LT(back.directional, back.stonePixels * 2 / 10);
}

// The share of the drawn pixels that the scene's directional lights reach (without ambient, point
// and spot lights).
double directional_share(Scene scene) {
    scene.lights.ambient.strength = 0.0f;
    scene.stars.enabled = false;
    for (PointLight& p : scene.lights.point) p.enabled = false;
    for (SpotLight& p : scene.lights.spot) p.enabled = false;
    Renderer renderer;
    const RenderSettings settings{.width = 320, .height = 180};
    const Framebuffer f = test::render_floats(renderer, scene, settings, view_bit(View::Lighting));
    int drawn = 0, lit = 0;
    for (std::size_t i = 0; i < f.depth.size(); ++i) {
        if (f.depth[i] >= 1.0f) continue;
        ++drawn;
        lit += f.lighting[i].x + f.lighting[i].y + f.lighting[i].z > 0.3f;
    }
    return drawn ? double(lit) / drawn : 0.0;
}

// A mesh opened into the scene is seen from the side its light falls on: the built-in light
// travels toward +z, and the three-quarter view from +z sees it reach two fifths of a sphere.
TEST(BuiltinScene, AnOpenedMeshIsSeenFromTheSideItsLightFallsOn) {
    Scene scene = load_scene(builtin_scene_path()).scene;
    const auto sphere = std::make_shared<const Mesh>(make_uv_sphere(2000));
    open_mesh(scene, sphere, "sphere.obj", 16.0f / 9.0f);
    EXPECT_GT(directional_share(scene), 0.8);
    Scene threeQuarter = scene;
    threeQuarter.camera =
        frame_bounds(compute_bounds(*sphere), scene.camera.fovYDegrees, 16.0f / 9.0f);
    EXPECT_LT(directional_share(threeQuarter), 0.5);

    // The same about another up axis, and with a point light only.
    scene.camera.up = {0.0f, 0.0f, 1.0f};
    scene.lights.directional[0].direction = {0.0f, 1.0f, -0.3f};
    frame_mesh(scene, 16.0f / 9.0f);
    EXPECT_GT(directional_share(scene), 0.8);
    const glm::vec3 view = glm::normalize(scene.camera.eye - scene.camera.target);
    EXPECT_GT(view.z, 0.2f);  // above, up being +z
    scene.lights.directional.clear();
    scene.lights.point[0].position = {0.0f, -5.0f, 1.0f};
    scene.lights.point[0].pulse.enabled = false;
    frame_mesh(scene, 16.0f / 9.0f);
    EXPECT_LT(glm::normalize(scene.camera.eye - scene.camera.target).y, -0.5f);
}

}  // namespace
}  // namespace stone
