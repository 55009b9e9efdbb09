// The accuracy tools: FLIP on image pairs with known answers, the reference renderer against the
// fast one, and the ladder's settings (subpixel bits, supersampling, presets).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "render_helpers.h"
#include "stone/assets/scene_io.h"
#include "stone/measure/accuracy.h"
#include "stone/measure/flip.h"
#include "stone/measure/image_metrics.h"
#include "stone/measure/quality.h"
#include "stone/measure/reference_render.h"
#include "stone/model/error.h"

namespace stone {
namespace {

Image8 uniform(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    Image8 im{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4, 255)};
    for (std::size_t i = 0; i < std::size_t(w) * h; ++i) {
        im.rgba[4 * i] = r;
        im.rgba[4 * i + 1] = g;
        im.rgba[4 * i + 2] = b;
    }
    return im;
}

// Black left of column `edge`, white from it on.
Image8 edge_image(int w, int h, int edge) {
    Image8 im = uniform(w, h, 0, 0, 0);
    for (int y = 0; y < h; ++y)
        for (int x = edge; x < w; ++x)
            for (int c = 0; c < 3; ++c) im.rgba[4 * (std::size_t(y) * w + x) + c] = 255;
    return im;
}

Image8 noisy(const Image8& base, int amplitude, unsigned seed) {
    Image8 im = base;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> d(-amplitude, amplitude);
    for (std::size_t i = 0; i < im.rgba.size(); ++i)
        if (i % 4 != 3) im.rgba[i] = std::uint8_t(std::clamp(int(im.rgba[i]) + d(rng), 0, 255));
    return im;
}

TEST(Flip, IdenticalImagesScoreZero) {
    const Image8 a = noisy(edge_image(48, 32, 20), 40, 1);
    const FlipResult f = flip(a, a);
    EXPECT_EQ(f.mean, 0.0);
    for (float v : f.map) EXPECT_EQ(v, 0.0f);
}

// Uniform images have no features and are unchanged by the filters, so every pixel is the colour
// term alone. Black against white, by the paper's formulas: HyAB = 100 (L* 0 to 100, no
// chroma), 100^0.7 = 25.1189; cmax = HyAB(Hunt(green), Hunt(blue))^0.7 = 41.2755; 25.1189 is
// above pc * cmax = 16.510, so dE = 0.95 + (25.1189 - 16.510) / (41.2755 - 16.510) * 0.05 =
// 0.96738.
TEST(Flip, BlackAgainstWhiteIsTheHandWorkedValue) {
    const FlipResult f = flip(uniform(24, 16, 0, 0, 0), uniform(24, 16, 255, 255, 255));
    EXPECT_NEAR(f.mean, 0.96738, 2e-4);
    for (float v : f.map) EXPECT_NEAR(v, 0.96738, 2e-4);
}

TEST(Flip, IsSymmetric) {
    const Image8 a = noisy(edge_image(40, 30, 12), 30, 2);
    const Image8 b = noisy(edge_image(40, 30, 15), 30, 3);
    EXPECT_NEAR(flip(a, b).mean, flip(b, a).mean, 1e-9);
}

TEST(Flip, ColourShiftsScoreByTheirSize) {
    const Image8 grey = uniform(24, 16, 128, 128, 128);
    const double small = flip(grey, uniform(24, 16, 134, 128, 128)).mean;
    const double large = flip(grey, uniform(24, 16, 200, 128, 128)).mean;
    EXPECT_GT(small, 0.0);
    EXPECT_LT(small, 0.1);
    EXPECT_GT(large, 2.0 * small);
    EXPECT_LT(large, 1.0);
}

// A one-pixel shift of an edge is an error only near the edge.
TEST(Flip, AShiftedEdgeErrsOnlyNearTheEdge) {
    const FlipResult f = flip(edge_image(80, 20, 40), edge_image(80, 20, 41));
    EXPECT_GT(f.map[10 * 80 + 40], 0.5f);  // the pixel that changed
    EXPECT_GT(f.mean, 0.0);
    for (int y = 0; y < 20; ++y) {
        EXPECT_EQ(f.map[y * 80 + 2], 0.0f);
        EXPECT_EQ(f.map[y * 80 + 77], 0.0f);
    }
}

TEST(Flip, MoreNoiseScoresHigher) {
    const Image8 base = uniform(48, 32, 100, 140, 90);
    const double a = flip(base, noisy(base, 4, 7)).mean;
    const double b = flip(base, noisy(base, 32, 7)).mean;
    EXPECT_GT(a, 0.0);
    EXPECT_GT(b, a);
}

TEST(Flip, RefusesMismatchedImages) {
    EXPECT_THROW(flip(uniform(4, 4, 0, 0, 0), uniform(5, 4, 0, 0, 0)), Error);
}

Scene builtin_without_stars() {
    Scene s = load_scene(builtin_scene_path()).scene;
    s.stars.enabled = false;
    return s;
}

Image8 render_image(const Scene& scene, const RenderSettings& settings) {
    Renderer renderer;
    return test::render_color(renderer, scene, settings);
}

// The fast renderer at its most accurate rung and the double-precision reference agree to the
// exact preset's bar (48 dB, mean FLIP 0.01), for one sample and for 4x4 supersampling.
TEST(ReferenceRender, AgreesWithTheFastRendererAtItsMostAccurateRung) {
    const Scene scene = builtin_without_stars();
    RenderSettings settings{.width = 320, .height = 180, .timeSeconds = 2.0f};
    Image8 ref = render_reference(scene, settings, 1);
    Image8 fast = render_image(scene, settings);
    EXPECT_GT(compare_images(ref, fast).psnrDb, 48.0);
    EXPECT_LT(flip(ref, fast).mean, 0.01);
    settings.supersample = 4;
    ref = render_reference(scene, settings, 4);
    fast = render_image(scene, settings);
    EXPECT_GT(compare_images(ref, fast).psnrDb, 48.0);
    EXPECT_LT(flip(ref, fast).mean, 0.01);
}

// The reference sees what the cheaper rungs get wrong, each by a margin.
TEST(ReferenceRender, ScoresTheCheapRungsWorse) {
    Scene scene = builtin_without_stars();
    const RenderSettings base{.width = 320, .height = 180, .timeSeconds = 2.0f};
    const Image8 ref = render_reference(scene, base, 1);
    const double exact = compare_images(ref, render_image(scene, base)).psnrDb;
    RenderSettings affine = base;
    affine.perspectiveCorrect = false;
    EXPECT_LT(compare_images(ref, render_image(scene, affine)).psnrDb, exact - 10.0);
    scene.shading = ShadingModel::Gouraud;
    EXPECT_LT(compare_images(ref, render_image(scene, base)).psnrDb, exact - 10.0);
    // Aliasing: one sample per pixel against the 4x4 reference.
    scene.shading = ShadingModel::Phong;
    const Image8 ref4 = render_reference(scene, base, 4);
    EXPECT_GT(flip(ref4, render_image(scene, base)).mean,
              2.0 * flip(ref, render_image(scene, base)).mean + 1e-3);
}

TEST(ReferenceRender, PhysicallyBasedScenesUseTheirModel) {
    Scene scene = builtin_without_stars();
    scene.shading = ShadingModel::Pbr;
    const RenderSettings settings{.width = 160, .height = 90};
    const Image8 ref = render_reference(scene, settings, 1);
    EXPECT_GT(compare_images(ref, render_image(scene, settings)).psnrDb, 48.0);
    scene.shading = ShadingModel::Phong;
    EXPECT_LT(compare_images(ref, render_image(scene, settings)).psnrDb, 30.0);
}

TEST(ReferenceRender, RefusesOtherSampleCounts) {
    const Scene scene = builtin_without_stars();
    EXPECT_THROW(render_reference(scene, RenderSettings{.width = 8, .height = 8}, 3), Error);
}

TEST(Quality, SettingsOutsideTheirRangesAreRefused) {
    const Scene scene = builtin_without_stars();
    Renderer renderer;
    RenderSettings s{.width = 16, .height = 16};
    s.subpixelBits = 6;
    EXPECT_THROW(test::render_color(renderer, scene, s), Error);
    s.subpixelBits = 8;
    s.supersample = 3;
    EXPECT_THROW(test::render_color(renderer, scene, s), Error);
    s.supersample = 4;
    s.width = 8000;
    EXPECT_THROW(test::render_color(renderer, scene, s), Error);  // 32000 pixels wide
}

// Supersampling returns a frame of the asked size whose colour is the block average of the large
// frame's.
TEST(Quality, SupersamplingAveragesTheLargeFrame) {
    const Scene scene = builtin_without_stars();
    Renderer renderer;
    const Framebuffer big =
        test::render_floats(renderer, scene, RenderSettings{.width = 160, .height = 90});
    RenderSettings s{.width = 80, .height = 45};
    s.supersample = 2;
    const Framebuffer small = test::render_floats(renderer, scene, s);
    ASSERT_EQ(small.width, 80);
    ASSERT_EQ(small.height, 45);
    for (int y = 0; y < 45; y += 7)
        for (int x = 0; x < 80; x += 5) {
            const glm::vec3 sum =
                big.color[(2 * y) * 160 + 2 * x] + big.color[(2 * y) * 160 + 2 * x + 1] +
                big.color[(2 * y + 1) * 160 + 2 * x] + big.color[(2 * y + 1) * 160 + 2 * x + 1];
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(small.color[y * 80 + x][c], sum[c] / 4.0f, 1e-6f);
        }
}

// Fast maths touches the specular highlight only: the same picture without specular, a different
// (wider-lobed, so brighter in total) one with it.
TEST(Quality, FastMathChangesOnlyTheHighlight) {
    Scene scene = builtin_without_stars();
    RenderSettings exact{.width = 160, .height = 90, .timeSeconds = 2.0f};
    RenderSettings fast = exact;
    fast.fastMath = true;
    const auto total = [](const Image8& im) {
        double sum = 0.0;
        for (std::uint8_t v : im.rgba) sum += v;
        return sum;
    };
    const Image8 a = render_image(scene, exact), b = render_image(scene, fast);
    EXPECT_NE(a.rgba, b.rgba);
    EXPECT_GT(total(b), total(a));
    scene.materialOverride.specularIntensity = 0.0f;
    EXPECT_EQ(render_image(scene, exact).rgba, render_image(scene, fast).rgba);
}

TEST(CullingGain, CountsWhatCullingSkipsOnTheBuiltinScene) {
    const Scene scene = load_scene(builtin_scene_path()).scene;
    RenderSettings settings;
    settings.width = 320;
    settings.height = 180;
    Renderer renderer;
    const CullingGain gain = measure_culling_gain(renderer, scene, settings, 3);
    // The stones are closed boxes: about half their faces turn away from any camera.
    EXPECT_GT(gain.culled, scene.mesh->triangle_count() / 4);
    EXPECT_GT(gain.onMs, 0.0);
    EXPECT_GT(gain.offMs, 0.0);
    // Without culling the hidden back faces are rasterized, but the depth test leaves the picture
    // (and, the visibility buffer shading each pixel once, the pixels shaded) as they were.
    EXPECT_EQ(gain.pixelsShadedOff, gain.pixelsShadedOn);
    RenderSettings off = settings;
    off.backfaceCulling = false;
    Frame frame;
    EXPECT_EQ(renderer.render(scene, off, {}, frame).trianglesCulled, 0u);
}

// The speed-up is the base's figure over the rung's in the same round, then quantiles of those
// ratios: not the ratio of the two medians (the rounds' medians here are 4 and 2, a ratio of 2).
TEST(SpeedUp, IsTheMedianOfTheRoundsRatios) {
    const SpeedUp up = speed_up({2.0, 4.0, 6.0, 8.0, 4.0}, {1.0, 1.0, 3.0, 2.0, 2.0});
    // Ratios 2, 4, 2, 4, 2.
    EXPECT_DOUBLE_EQ(up.median, 2.0);
    EXPECT_DOUBLE_EQ(up.p25, 2.0);
    EXPECT_DOUBLE_EQ(up.p75, 4.0);
    const SpeedUp same = speed_up({3.0, 5.0}, {3.0, 5.0});
    EXPECT_DOUBLE_EQ(same.median, 1.0);
}

// Every rung gets a figure a round; rungs may share a renderer. (Which is faster is left to the
// lab's GUI test, at a size where noise cannot swap them.)
TEST(TimeInterleaved, GivesEachRungAFigureEachRound) {
    const Scene scene = load_scene(builtin_scene_path()).scene;
    Renderer renderer;
    RenderSettings small;
    small.width = 64;
    small.height = 36;
    RenderSettings large = small;
    large.supersample = 2;
    const std::vector<std::vector<double>> ms =
        time_interleaved({{&renderer, scene, small}, {&renderer, scene, large}}, 2, 3);
    ASSERT_EQ(ms.size(), 2u);
    for (const std::vector<double>& rung : ms) {
        ASSERT_EQ(rung.size(), 3u);
        for (double m : rung) EXPECT_GT(m, 0.0);
    }
}

}  // namespace
}  // namespace stone
