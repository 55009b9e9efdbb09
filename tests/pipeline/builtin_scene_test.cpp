// The built-in scene as a new user first sees it: lit by its lights, not from behind.
#include <gtest/gtest.h>

#include <cmath>

#include "render_helpers.h"
#include "stone/assets/scene_io.h"
#include "stone/model/color.h"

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

}  // namespace
}  // namespace stone
