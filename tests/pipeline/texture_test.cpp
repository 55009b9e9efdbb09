#include "stone/model/texture.h"
#include "stone/pipeline/texture_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "render_helpers.h"
#include "stone/pipeline/render.h"
#include "stone/pipeline/resolve.h"

namespace stone {
namespace {

// 2x2: top-left red, top-right green, bottom-left blue, bottom-right white.
Texture quad() {
    return make_texture(2, 2, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}});
}

TEST(Texture, NearestPicksTheTexelUnderUv) {
    const Texture t = quad();
    // v = 0 is the bottom of the image.
    EXPECT_EQ(sample(t, {0.25f, 0.75f}, TextureFilter::Nearest, TextureWrap::Repeat),
              glm::vec3(1, 0, 0));
    EXPECT_EQ(sample(t, {0.75f, 0.75f}, TextureFilter::Nearest, TextureWrap::Repeat),
              glm::vec3(0, 1, 0));
    EXPECT_EQ(sample(t, {0.25f, 0.25f}, TextureFilter::Nearest, TextureWrap::Repeat),
              glm::vec3(0, 0, 1));
}

TEST(Texture, RepeatWrapsAndClampHolds) {
    const Texture t = quad();
    EXPECT_EQ(sample(t, {1.25f, 0.75f}, TextureFilter::Nearest, TextureWrap::Repeat),
              glm::vec3(1, 0, 0));
    EXPECT_EQ(sample(t, {-0.75f, 0.75f}, TextureFilter::Nearest, TextureWrap::Repeat),
              glm::vec3(1, 0, 0));
    EXPECT_EQ(sample(t, {1.25f, 0.75f}, TextureFilter::Nearest, TextureWrap::Clamp),
              glm::vec3(0, 1, 0));
    EXPECT_EQ(sample(t, {-3.0f, 0.75f}, TextureFilter::Nearest, TextureWrap::Clamp),
              glm::vec3(1, 0, 0));
}

TEST(Texture, BilinearBlendsBetweenTexelCentres) {
    const Texture t = quad();
    // At a texel centre: exactly that texel.
    EXPECT_EQ(sample(t, {0.25f, 0.75f}, TextureFilter::Bilinear, TextureWrap::Clamp),
              glm::vec3(1, 0, 0));
    // Halfway between the top two centres: the mean of red and green.
    const glm::vec3 mid = sample(t, {0.5f, 0.75f}, TextureFilter::Bilinear, TextureWrap::Clamp);
    EXPECT_NEAR(mid.x, 0.5f, 1e-6f);
    EXPECT_NEAR(mid.y, 0.5f, 1e-6f);
    // With repeat, the left edge blends with the right column.
    const glm::vec3 edge = sample(t, {0.0f, 0.75f}, TextureFilter::Bilinear, TextureWrap::Repeat);
    EXPECT_NEAR(edge.x, 0.5f, 1e-6f);
    EXPECT_NEAR(edge.y, 0.5f, 1e-6f);
    // The centre of the image: the mean of all four.
    const glm::vec3 c = sample(t, {0.5f, 0.5f}, TextureFilter::Bilinear, TextureWrap::Clamp);
    EXPECT_NEAR(c.x, 0.5f, 1e-6f);
    EXPECT_NEAR(c.z, 0.5f, 1e-6f);
}

TEST(Texture, NonFiniteUvIsDefined) {
    const Texture t = quad();
    const glm::vec3 c = sample(t, {NAN, INFINITY}, TextureFilter::Bilinear, TextureWrap::Repeat);
    EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
}

// The mip chain halves each side (rounding down, at least 1) and averages 2x2 blocks of encoded
// values, rounding to nearest.
TEST(Texture, MipChainAveragesBlocks) {
    const Texture t = make_texture(
        4, 2,
        {{1, 0, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}});
    ASSERT_EQ(t.mips.size(), 2u);
    EXPECT_EQ(t.mips[0].width, 2);
    EXPECT_EQ(t.mips[0].height, 1);
    EXPECT_EQ(t.mips[1].width, 1);
    EXPECT_EQ(t.mips[1].height, 1);
    EXPECT_EQ(t.mips[0].texels[0], 128u);              // red: (255 + 0 + 255 + 0 + 2) / 4
    EXPECT_EQ(t.mips[0].texels[1], 255u << 16);        // blue
    EXPECT_EQ(t.mips[1].texels[0], 64u | 128u << 16);  // red (128 + 0 + 128 + 0 + 2) / 4
}

// Trilinear at lod 0 is bilinear; at or beyond the chain's end the last level; between levels a
// blend of the two.
TEST(Texture, TrilinearBlendsTheLevelsAroundTheLod) {
    Texture t = make_texture(2, 2, {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}});
    t.mips[0].texels[0] = 255u << 8;  // level 1: green, to tell the levels apart
    const glm::vec2 uv(0.3f, 0.6f);
    EXPECT_EQ(sample(t, uv, TextureFilter::Trilinear, TextureWrap::Repeat, false, 0.0f),
              sample(t, uv, TextureFilter::Bilinear, TextureWrap::Repeat));
    EXPECT_EQ(sample(t, uv, TextureFilter::Trilinear, TextureWrap::Repeat, false, 5.0f),
              glm::vec3(0, 1, 0));
    const glm::vec3 half =
        sample(t, uv, TextureFilter::Trilinear, TextureWrap::Repeat, false, 0.5f);
    EXPECT_NEAR(half.x, 0.5f, 1e-6f);
    EXPECT_NEAR(half.y, 0.5f, 1e-6f);
    EXPECT_EQ(sample(t, uv, TextureFilter::Trilinear, TextureWrap::Repeat, false, NAN),
              glm::vec3(1, 0, 0));
}

// The pixel stage's level of detail: a quad that fills a 64x64 frame head-on with a texture of
// 64 * 2^k texels a side covers 2^k texels per pixel, so trilinear reads level k. Each level is
// painted its own colour to see which one was read.
TEST(Texture, TrilinearReadsTheLevelOfThePixelFootprint) {
    for (int k = 0; k <= 2; ++k) {
        const int size = 64 << k;
        auto tex = std::make_shared<Texture>(make_texture(
            size, size, std::vector<glm::vec3>(std::size_t(size) * size, glm::vec3(1, 0, 0))));
        const std::uint32_t colours[] = {255u << 8, 255u << 16, 255u | 255u << 8};
        for (std::size_t l = 0; l < tex->mips.size(); ++l)
            std::fill(tex->mips[l].texels.begin(), tex->mips[l].texels.end(), colours[l % 3]);
        auto m = std::make_shared<Mesh>();
        m->positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
        m->normals.assign(4, {0, 0, 1});
        m->uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        m->indices = {0, 1, 2, 0, 2, 3};
        Material mat;
        mat.texture = tex;
        mat.specularIntensity = 0.0f;
        m->materials.push_back(mat);
        m->groups.push_back({0, 2, 0});
        Scene scene;
        scene.mesh = m;
        scene.camera.eye = {0, 0, 1};
        scene.camera.target = {0, 0, 0};
        scene.camera.fovYDegrees = 90.0f;
        scene.camera.nearPlane = 0.1f;
        scene.stars.enabled = false;
        scene.lights.ambient = {{1, 1, 1}, 1.0f};
        RenderSettings settings{.width = 64, .height = 64};
        settings.filter = TextureFilter::Trilinear;
        Renderer renderer;
        const Framebuffer fb = test::render_floats(renderer, scene, settings);
        const glm::vec3 expected[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        const glm::vec3 c = fb.color[32 * 64 + 32];
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(c[ch], expected[k][ch], 0.02f) << k;
    }
}

}  // namespace
}  // namespace stone
