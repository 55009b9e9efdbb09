// The GPU view against the CPU renderer, under an Xvfb of the test's own (Mesa llvmpipe): the
// same scene through both must agree to PSNR >= 40 dB with at least 99% of pixels within 3/255 on
// every channel, for every shading model, on the built-in scene and on a sphere under every kind
// of light, and under each texture filter, wrap and interpolation setting.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "gl_context.h"
#include "gl_renderer.h"
#include "render_helpers.h"
#include "stone/assets/image_io.h"
#include "stone/assets/scene_io.h"
#include "stone/measure/image_metrics.h"
#include "stone/model/error.h"
#include "stone/model/mesh_shapes.h"
#include "temp_dir.h"
#include "xvfb.h"

namespace stone {
namespace {

class GlView : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        xvfb_ = std::make_unique<::test::Xvfb>();
        ASSERT_FALSE(xvfb_->display().empty()) << "Xvfb did not start";
        setenv("DISPLAY", xvfb_->display().c_str(), 1);
        context_ = std::make_unique<gl::OffscreenContext>();
        gpu_ = std::make_unique<gl::Renderer>();
    }
    static void TearDownTestSuite() {
        gpu_.reset();
        context_.reset();
        xvfb_.reset();
    }

    // Both renderers' colour images of the scene, and how far apart they are.
    static void expect_agreement(const Scene& scene, const RenderSettings& settings,
                                 const std::string& what) {
        Renderer cpu;
        const Image8 a = test::render_color(cpu, scene, settings);
        const Image8 b = gpu_->render(scene, settings);
        ASSERT_EQ(b.width, a.width);
        ASSERT_EQ(b.height, a.height);
        const ImageError error = compare_images(a, b);
        std::size_t close = 0;
        for (std::size_t p = 0; p < a.rgba.size(); p += 4) {
            bool near = true;
            for (int c = 0; c < 3; ++c)
                near = near && std::abs(int(a.rgba[p + c]) - b.rgba[p + c]) <= 3;
            close += near ? 1 : 0;
        }
        const double share = double(close) / double(a.rgba.size() / 4);
        EXPECT_GE(error.psnrDb, 40.0) << what;
        EXPECT_GE(share, 0.99) << what;
    }

    static std::unique_ptr<::test::Xvfb> xvfb_;
    static std::unique_ptr<gl::OffscreenContext> context_;
    static std::unique_ptr<gl::Renderer> gpu_;
};

std::unique_ptr<::test::Xvfb> GlView::xvfb_;
std::unique_ptr<gl::OffscreenContext> GlView::context_;
std::unique_ptr<gl::Renderer> GlView::gpu_;

constexpr ShadingModel kModels[] = {ShadingModel::Flat, ShadingModel::Gouraud, ShadingModel::Phong,
                                    ShadingModel::Pbr};

// A glossy sphere under a directional light, a point light of each falloff (one of them pulsing)
// and a spot light with a soft cone, on a grey background.
Scene lit_sphere() {
    Scene s;
    s.mesh = std::make_shared<const Mesh>(make_uv_sphere(20000));
    s.camera.eye = {0.0f, 0.4f, 3.2f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.lights.directional.push_back({true, {0.5f, -0.6f, -0.6f}, {0.5f, 0.55f, 0.7f}, 1.0f});
    s.lights.point.push_back(
        {true, {1.2f, 0.8f, 1.4f}, {1.0f, 0.9f, 0.7f}, 1.0f, 3.0f, Falloff::Linear, {}});
    s.lights.point.push_back(
        {true, {-1.0f, 0.2f, 1.2f}, {0.3f, 0.6f, 1.0f}, 1.5f, 2.5f, Falloff::InverseSquare, {}});
    s.lights.point.push_back({true,
                              {0.0f, -1.3f, 1.0f},
                              {0.9f, 0.3f, 0.2f},
                              1.0f,
                              2.0f,
                              Falloff::Quadratic,
                              {true, 0.5f, 2.5f, 3.0f}});
    s.lights.spot.push_back({true,
                             {0.0f, 2.5f, 1.5f},
                             {0.0f, -0.85f, -0.5f},
                             {1.0f, 1.0f, 0.9f},
                             1.2f,
                             12.0f,
                             25.0f,
                             6.0f,
                             Falloff::Quadratic});
    s.lights.ambient = {{1.0f, 1.0f, 1.0f}, 0.05f};
    s.materialOverride.baseColor = glm::vec3(0.7f, 0.45f, 0.3f);
    s.materialOverride.specularIntensity = 0.7f;
    s.materialOverride.specularPower = 48.0f;
    s.materialOverride.roughness = 0.35f;
    s.materialOverride.metallic = 0.2f;
    s.stars.enabled = false;
    s.background = {0.2f, 0.2f, 0.22f};
    return s;
}

TEST_F(GlView, AgreesWithTheCpuOnTheBuiltinSceneForEveryModel) {
    Scene scene = load_scene(builtin_scene_path()).scene;  // stars included
    const RenderSettings settings{.width = 480, .height = 270, .timeSeconds = 0.7f};
    for (ShadingModel model : kModels) {
        scene.shading = model;
        expect_agreement(scene, settings, to_string(model));
    }
}

TEST_F(GlView, AgreesWithTheCpuOnALitSphereForEveryModel) {
    Scene scene = lit_sphere();
    for (float time : {0.0f, 1.1f})
        for (ShadingModel model : kModels) {
            scene.shading = model;
            expect_agreement(scene, {.width = 400, .height = 300, .timeSeconds = time},
                             std::string(to_string(model)) + " at " + std::to_string(time) + " s");
        }
}

TEST_F(GlView, AgreesWithTheCpuForEachFilterWrapAndInterpolation) {
    const Scene scene = load_scene(builtin_scene_path()).scene;
    const RenderSettings base{.width = 480, .height = 270};
    for (TextureFilter filter :
         {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear}) {
        RenderSettings s = base;
        s.filter = filter;
        expect_agreement(scene, s, to_string(filter));
    }
    RenderSettings s = base;
    s.wrap = TextureWrap::Clamp;
    expect_agreement(scene, s, "clamp");
    s = base;
    s.perspectiveCorrect = false;
    expect_agreement(scene, s, "affine");
    s = base;
    s.fastMath = true;
    s.backfaceCulling = false;
    expect_agreement(scene, s, "fast maths, no culling");
}

// The comparison can fail: a GPU view lit by other formulas would not pass it (here, the sphere
// without its spot light against the CPU's with it).
TEST_F(GlView, AWrongPictureFailsTheComparison) {
    Scene scene = lit_sphere();
    scene.shading = ShadingModel::Phong;
    const RenderSettings settings{.width = 400, .height = 300};
    Renderer cpu;
    const Image8 a = test::render_color(cpu, scene, settings);
    scene.lights.spot.clear();
    const ImageError error = compare_images(a, gpu_->render(scene, settings));
    EXPECT_LT(error.psnrDb, 40.0);
}

TEST_F(GlView, RefusesWhatItDoesNotDraw) {
    Scene scene = lit_sphere();
    for (int i = 0; i <= gl::Renderer::kMostLights; ++i) scene.lights.point.push_back({});
    EXPECT_THROW(gpu_->render(scene, {.width = 64, .height = 64}), Error);
    scene = lit_sphere();
    EXPECT_THROW(gpu_->render(scene, {.width = 0, .height = 64}), Error);
    // It still draws after refusing.
    const Image8 image = gpu_->render(scene, {.width = 64, .height = 48});
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
}

// stonelab-cli render --gl end to end: a PNG of the asked size, the CPU's picture within the
// bounds.
TEST_F(GlView, TheCliRendersThroughOpenGl) {
    test::TempDir dir;
    const std::string common = " render --size 320x180 --shading pbr --out ";
    ASSERT_EQ(std::system(
                  (std::string(STONE_CLI) + common + dir.file("cpu.png") + " >/dev/null").c_str()),
              0);
    ASSERT_EQ(std::system((std::string(STONE_CLI) + common + dir.file("gl.png") + " --gl >" +
                           dir.file("out"))
                              .c_str()),
              0);
    EXPECT_NE(test::read_file(dir.file("out")).find("OpenGL (llvmpipe"), std::string::npos)
        << test::read_file(dir.file("out"));
    const Texture gpu = load_texture(dir.file("gl.png"));
    EXPECT_EQ(gpu.width, 320);
    EXPECT_EQ(gpu.height, 180);
    EXPECT_EQ(std::system((std::string(STONE_CLI) + " compare " + dir.file("cpu.png") + " " +
                           dir.file("gl.png") + " --min-psnr 40 >/dev/null")
                              .c_str()),
              0);
}

// A DISPLAY that names no X server: one error line naming it, exit 1, nothing written.
TEST_F(GlView, TheCliSaysWhenTheDisplayIsMissing) {
    test::TempDir dir;
    const std::string cmd = std::string("env DISPLAY=:987 ") + STONE_CLI + " render --gl --out " +
                            dir.file("x.png") + " 2>" + dir.file("err");
    const int raw = std::system(cmd.c_str());
    EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 1);
    const std::string err = test::read_file(dir.file("err"));
    EXPECT_EQ(err.rfind("error: OpenGL needs a display: cannot open ':987'", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}

}  // namespace
}  // namespace stone
