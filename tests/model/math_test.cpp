#include "stone/model/math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace stone {
namespace {

TEST(Saturate, ClampsAndMapsNanToZero) {
    EXPECT_EQ(saturate(-0.5f), 0.0f);
    EXPECT_EQ(saturate(0.25f), 0.25f);
    EXPECT_EQ(saturate(7.0f), 1.0f);
    EXPECT_EQ(saturate(std::numeric_limits<float>::quiet_NaN()), 0.0f);
    EXPECT_EQ(saturate(std::numeric_limits<float>::infinity()), 1.0f);
    EXPECT_EQ(saturate(-std::numeric_limits<float>::infinity()), 0.0f);
}

TEST(SafeNormalize, UnitForOrdinaryVectors) {
    const glm::vec3 n = safe_normalize({3.0f, 0.0f, 4.0f});
    EXPECT_FLOAT_EQ(n.x, 0.6f);
    EXPECT_FLOAT_EQ(n.z, 0.8f);
}

TEST(SafeNormalize, FallbackForZeroTinyAndNonFinite) {
    const glm::vec3 fallback(0.0f, 1.0f, 0.0f);
    EXPECT_EQ(safe_normalize(glm::vec3(0.0f), fallback), fallback);
    EXPECT_EQ(safe_normalize(glm::vec3(1e-20f, 0.0f, 0.0f), fallback), fallback);
    EXPECT_EQ(safe_normalize(glm::vec3(NAN, 1.0f, 0.0f), fallback), fallback);
    EXPECT_EQ(safe_normalize(glm::vec3(INFINITY, 1.0f, 0.0f), fallback), fallback);
    EXPECT_EQ(safe_normalize(glm::vec3(0.0f)), glm::vec3(0.0f, 0.0f, 1.0f));
    // Large but finite vectors still normalise (no overflow to inf in the length).
    const glm::vec3 big = safe_normalize(glm::vec3(1e18f, 0.0f, 0.0f), fallback);
    EXPECT_FLOAT_EQ(big.x, 1.0f);
}

}  // namespace
}  // namespace stone
