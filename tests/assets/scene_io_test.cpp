// Scene files: the documented keys, errors that name the key, warnings for unknown keys.
#include "stone/assets/scene_io.h"

#include <gtest/gtest.h>

#include "stone/model/color.h"
#include "stone/model/error.h"
#include "stone/model/mesh_shapes.h"
#include "temp_dir.h"

namespace stone {
namespace {

class SceneFiles : public ::testing::Test {
  protected:
    void SetUp() override { dir_.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"); }
    LoadedScene parse(const std::string& json) { return parse_scene(json, dir_.path(), "s.json"); }
    std::string error_of(const std::string& json) {
        try {
            parse(json);
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    }
    test::TempDir dir_;
};

TEST_F(SceneFiles, ReadsEveryDocumentedSection) {
    const LoadedScene s = parse(R"({
      "mesh": "tri.obj", "shading": "gouraud", "background": "#102030",
      "camera": {"eye": [1, 2, 3], "target": [0, 0, 0], "fov": 60, "near": 0.5, "far": 20},
      "ambient": {"color": [1, 0.5, 0], "strength": 0.3},
      "lights": {
        "directional": [{"direction": [-0.577, -0.577, 0.577], "color": "0xFFC0C0F0"}],
        "point": [{"position": [-1, 0.5, 1], "color": "0xFFFFFF00", "radius": 2, "falloff": "linear",
                   "pulse": {"enabled": true, "min_radius": 1, "max_radius": 3, "period": 2}}],
        "spot": [{"position": [0, 2, 0], "direction": [0, -1, 0], "inner_angle": 10, "outer_angle": 25,
                  "range": 4, "enabled": false}]
      },
      "material": {"specular_power": 100, "roughness": 0.2},
      "stars": {"count": 10, "seed": 9}
    })");
    const Scene& sc = s.scene;
    EXPECT_TRUE(s.warnings.empty());
    EXPECT_EQ(sc.shading, ShadingModel::Gouraud);
    EXPECT_EQ(pack_color(sc.background), 0xFF102030u);
    EXPECT_EQ(sc.camera.eye, glm::vec3(1, 2, 3));
    EXPECT_EQ(sc.camera.fovYDegrees, 60.0f);
    EXPECT_EQ(sc.lights.ambient.strength, 0.3f);
    ASSERT_EQ(sc.lights.directional.size(), 1u);
    EXPECT_EQ(pack_color(sc.lights.directional[0].color), 0xFFC0C0F0u);
    ASSERT_EQ(sc.lights.point.size(), 1u);
    EXPECT_EQ(pack_color(sc.lights.point[0].color), 0xFFFFFF00u);
    EXPECT_EQ(sc.lights.point[0].falloff, Falloff::Linear);
    EXPECT_TRUE(sc.lights.point[0].pulse.enabled);
    EXPECT_EQ(sc.lights.point[0].pulse.maxRadius, 3.0f);
    ASSERT_EQ(sc.lights.spot.size(), 1u);
    EXPECT_FALSE(sc.lights.spot[0].enabled);
    EXPECT_EQ(sc.lights.spot[0].outerAngleDegrees, 25.0f);
    EXPECT_EQ(*sc.materialOverride.specularPower, 100.0f);
    EXPECT_FALSE(sc.materialOverride.metallic.has_value());
    EXPECT_EQ(sc.stars.count, 10);
    EXPECT_EQ(sc.mesh->triangle_count(), 1u);
}

TEST_F(SceneFiles, ErrorsNameTheKeyAndTheProblem) {
    EXPECT_NE(error_of(R"({"mesh": "tri.obj", "lights": {"point": [{"radius": "big"}]}})")
                  .find("lights.point[0].radius must be a number"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"mesh": "tri.obj", "camera": {"fov": 500}})")
                  .find("camera.fov must be between"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"mesh": "tri.obj", "shading": "toon"})").find("shading must be"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"mesh": "tri.obj", "background": [2, 0, 0]})").find("background"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"shading": "phong"})").find("mesh is required"), std::string::npos);
    EXPECT_NE(error_of(R"({"mesh": "none.obj"})").find("none.obj"), std::string::npos);
    EXPECT_NE(error_of("{\n  \"mesh\": \"tri.obj\",\n  oops\n}").find("line 3"), std::string::npos);
    EXPECT_NE(error_of(R"([1, 2])").find("must be an object"), std::string::npos);
    // Found by fuzzing: a number beyond double's range is nlohmann's out_of_range, not a parse
    // error; it must still become a stone::Error naming the file.
    EXPECT_NE(error_of(R"({"mesh": 5E8888})").find("s.json: invalid JSON"), std::string::npos);
    EXPECT_NE(
        error_of(R"({"mesh": "tri.obj", "camera": {"near": 5, "far": 1}})").find("camera.far"),
        std::string::npos);
}

TEST_F(SceneFiles, UnknownKeysWarn) {
    const LoadedScene s = parse(R"({"mesh": "tri.obj", "colour": 1, "camera": {"zoom": 2}})");
    ASSERT_EQ(s.warnings.size(), 2u);
    const std::string all = s.warnings[0] + "\n" + s.warnings[1];
    EXPECT_NE(all.find("'colour'"), std::string::npos);
    EXPECT_NE(all.find("'camera.zoom'"), std::string::npos);
}

// Without a camera the scene frames its mesh as opening one does: from the side its light falls
// on (frame_mesh), here a light travelling toward -x seen from +x.
TEST_F(SceneFiles, WithoutACameraTheMeshIsFramedFromItsLitSide) {
    const LoadedScene s = parse(R"({"mesh": "tri.obj",
      "lights": {"directional": [{"direction": [-1, 0, 0]}]}})");
    const Camera& c = s.scene.camera;
    EXPECT_NEAR(glm::length(c.target - glm::vec3(0.5f, 0.5f, 0.0f)), 0.0f, 1e-5f);
    const glm::vec3 view = glm::normalize(c.eye - c.target);
    EXPECT_GT(view.x, 0.6f);  // the three-quarter view from +z: 0.45
    EXPECT_GT(view.y, 0.2f);  // and from above
    EXPECT_LT(c.nearPlane, glm::length(c.eye - c.target));
}

TEST_F(SceneFiles, SaveThenLoadRoundTrips) {
    LoadedScene a = parse(R"({"mesh": "tri.obj", "shading": "pbr",
      "lights": {"spot": [{"position": [1, 2, 3], "inner_angle": 5, "outer_angle": 15}]},
      "material": {"metallic": 0.7}})");
    const std::string path = dir_.file("saved.json");
    save_scene(path, a.scene);
    const LoadedScene b = load_scene(path);
    EXPECT_TRUE(b.warnings.empty());
    EXPECT_EQ(serialize_scene(b.scene), serialize_scene(a.scene));
    EXPECT_EQ(b.scene.shading, ShadingModel::Pbr);
    EXPECT_EQ(b.scene.lights.spot[0].position, glm::vec3(1, 2, 3));
    EXPECT_EQ(*b.scene.materialOverride.metallic, 0.7f);
    EXPECT_FALSE(b.settings.has_value());  // saved without settings
}

TEST_F(SceneFiles, RenderSettingsRoundTripAndKeepTheirDefaults) {
    const LoadedScene partial =
        parse(R"({"mesh": "tri.obj", "settings": {"supersample": 2, "filter": "trilinear"}})");
    ASSERT_TRUE(partial.settings.has_value());
    EXPECT_EQ(partial.settings->supersample, 2);
    EXPECT_EQ(partial.settings->filter, TextureFilter::Trilinear);
    EXPECT_EQ(partial.settings->renderScale, 1.0f);  // not in the file: the default
    EXPECT_TRUE(partial.settings->backfaceCulling);
    EXPECT_FALSE(parse(R"({"mesh": "tri.obj"})").settings.has_value());

    RenderSettings s;
    s.backfaceCulling = false;
    s.textures = false;
    s.filter = TextureFilter::Nearest;
    s.wrap = TextureWrap::Clamp;
    s.perspectiveCorrect = false;
    s.subpixelBits = 4;
    s.supersample = 4;
    s.renderScale = 0.25f;
    s.fastMath = true;
    s.pointSize = 7.0f;
    s.width = 77;  // not part of a scene
    const std::string path = dir_.file("with_settings.json");
    save_scene(path, partial.scene, s);
    const LoadedScene b = load_scene(path);
    EXPECT_TRUE(b.warnings.empty());
    ASSERT_TRUE(b.settings.has_value());
    EXPECT_EQ(serialize_scene(b.scene, b.settings), serialize_scene(partial.scene, s));
    EXPECT_FALSE(b.settings->backfaceCulling);
    EXPECT_FALSE(b.settings->textures);
    EXPECT_EQ(b.settings->filter, TextureFilter::Nearest);
    EXPECT_EQ(b.settings->wrap, TextureWrap::Clamp);
    EXPECT_FALSE(b.settings->perspectiveCorrect);
    EXPECT_EQ(b.settings->subpixelBits, 4);
    EXPECT_EQ(b.settings->supersample, 4);
    EXPECT_EQ(b.settings->renderScale, 0.25f);
    EXPECT_TRUE(b.settings->fastMath);
    EXPECT_EQ(b.settings->pointSize, 7.0f);
    EXPECT_EQ(b.settings->width, RenderSettings{}.width);

    // Copied into a window's settings, the window keeps its own size and threads.
    RenderSettings window;
    window.width = 300;
    window.threads = 3;
    copy_scene_settings(*b.settings, window);
    EXPECT_EQ(window.width, 300);
    EXPECT_EQ(window.threads, 3);
    EXPECT_EQ(window.supersample, 4);
    EXPECT_EQ(window.filter, TextureFilter::Nearest);
}

TEST_F(SceneFiles, BadRenderSettingsNameTheKey) {
    EXPECT_NE(error_of(R"({"mesh": "tri.obj", "settings": {"supersample": 3}})")
                  .find("settings.supersample must be 1, 2 or 4"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"mesh": "tri.obj", "settings": {"filter": "cubic"}})")
                  .find("settings.filter must be"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"mesh": "tri.obj", "settings": {"render_scale": 0}})")
                  .find("settings.render_scale must be between"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"mesh": "tri.obj", "settings": {"subpixel_bits": 6}})")
                  .find("settings.subpixel_bits must be 4 or 8"),
              std::string::npos);
    EXPECT_NE(
        error_of(R"({"mesh": "tri.obj", "settings": [1]})").find("settings must be an object"),
        std::string::npos);
}

// The one way a mesh is opened into a scene (CLI --mesh, the lab's start-up and its Open): at the
// origin, with its own materials, framed in world space with the scene's fov and up kept.
TEST(OpeningAMesh, ReplacesTheMeshAtTheOriginAndFramesIt) {
    Scene scene = load_scene(builtin_scene_path()).scene;
    scene.worldFromObject = glm::mat4(2.0f);
    scene.worldFromObject[3] = glm::vec4(10.0f, 0.0f, 0.0f, 1.0f);
    scene.materialOverride.baseColor = glm::vec3(1.0f, 0.0f, 0.0f);
    scene.camera.up = {0.0f, 0.0f, 1.0f};
    scene.camera.fovYDegrees = 35.0f;
    const std::size_t lights = scene.lights.directional.size();
    auto box = std::make_shared<Mesh>(make_uv_sphere(200, 0.5f));
    for (glm::vec3& p : box->positions) p += glm::vec3(3.0f, 0.0f, 0.0f);
    open_mesh(scene, box, "box.obj", 16.0f / 9.0f);
    EXPECT_EQ(scene.mesh, box);
    EXPECT_EQ(scene.meshPath, "box.obj");
    EXPECT_EQ(scene.worldFromObject, glm::mat4(1.0f));
    EXPECT_FALSE(scene.materialOverride.baseColor);
    EXPECT_EQ(scene.lights.directional.size(), lights);
    EXPECT_EQ(scene.camera.up, glm::vec3(0.0f, 0.0f, 1.0f));
    EXPECT_EQ(scene.camera.fovYDegrees, 35.0f);
    EXPECT_NEAR(glm::length(scene.camera.target - glm::vec3(3.0f, 0.0f, 0.0f)), 0.0f, 1e-4f);
    const float distance = glm::length(scene.camera.eye - scene.camera.target);
    EXPECT_GT(distance, 0.5f);
    EXPECT_LT(scene.camera.nearPlane, distance - 0.5f);
    EXPECT_GT(scene.camera.farPlane, distance + 0.5f);

    // frame_mesh frames the mesh where its transform puts it.
    scene.worldFromObject[3] = glm::vec4(0.0f, 5.0f, 0.0f, 1.0f);
    frame_mesh(scene, 1.0f);
    EXPECT_NEAR(glm::length(scene.camera.target - glm::vec3(3.0f, 5.0f, 0.0f)), 0.0f, 1e-4f);
}

}  // namespace
}  // namespace stone
