#include "stone/texture.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace stone
