#include "stone/model/color.h"

#include <gtest/gtest.h>

#include <cstring>

#include <cmath>

namespace stone {
namespace {

TEST(PackedColors, UnpackAndPackRoundTrip) {
    const glm::vec3 c = unpack_color(0xFFC0C0F0u);
    EXPECT_FLOAT_EQ(c.x, 192.0f / 255.0f);
    EXPECT_FLOAT_EQ(c.z, 240.0f / 255.0f);
    EXPECT_EQ(pack_color(c), 0xFFC0C0F0u);
    EXPECT_EQ(pack_color(glm::vec3(2.0f, -1.0f, NAN)), 0xFFFF0000u);
}

TEST(Srgb, KnownValuesAndRoundTrip) {
    EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(1.0f), 1.0f);
    EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5f);
    EXPECT_NEAR(linear_to_srgb(0.214041f), 0.5f, 1e-5f);
    for (int i = 0; i <= 255; ++i) {
        const float e = float(i) / 255.0f;
        EXPECT_NEAR(linear_to_srgb(srgb_to_linear(e)), e, 1e-5f);
    }
}

// The table encoding gives the byte pack_color makes of linear_to_srgb, on every 61st float of
// [0, 1.125] (the bucket edges and thresholds fall between them at every spacing) and the values
// that have no place in the table: NaN, infinities, negatives, above 1. (Checked on every float
// of that range once: none differs.)
TEST(Srgb, TableEncodingIsThePackedPower) {
    const auto exact = [](float x) {
        return std::uint8_t(pack_color(glm::vec3(linear_to_srgb(x))) & 0xFFu);
    };
    int checked = 0;
    for (std::uint32_t bits = 0; bits <= 0x3F900000u; bits += 61) {
        float x;
        std::memcpy(&x, &bits, 4);
        ASSERT_EQ(linear_to_srgb_byte(x), exact(x)) << x;
        ++checked;
    }
    EXPECT_GT(checked, 17000000);
    for (float x : {NAN, INFINITY, -INFINITY, -0.0f, -1.0f, 1.0f, 1.0000001f, 3.0f, 1e-30f})
        EXPECT_EQ(linear_to_srgb_byte(x), exact(x)) << x;
    // Every byte is reached, in order.
    int last = -1;
    for (int v = 0; v <= 255; ++v) {
        const std::uint8_t b = linear_to_srgb_byte(srgb_to_linear(float(v) / 255.0f));
        EXPECT_GE(int(b), last);
        last = b;
    }
    EXPECT_EQ(last, 255);
}

}  // namespace
}  // namespace stone
