// Error metrics on image pairs whose answers are worked by hand.
#include "stone/measure/image_metrics.h"

#include <gtest/gtest.h>

#include <array>

#include <cmath>

#include "stone/model/error.h"

namespace stone {
namespace {

Image8 flat_image(int w, int h, std::uint8_t value) {
    Image8 image{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4, value)};
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
}

TEST(ImageMetrics, IdenticalImagesHaveNoError) {
    const Image8 a = flat_image(8, 4, 100);
    const ImageError e = compare_images(a, a);
    EXPECT_TRUE(std::isinf(e.psnrDb));
    EXPECT_EQ(e.maxAbsError, 0.0);
    EXPECT_EQ(e.meanAbsError, 0.0);
}

TEST(ImageMetrics, UniformShiftOfOneLevel) {
    // Every channel off by 1/255: MSE = 1/255^2, PSNR = 20 log10(255) = 48.13 dB.
    const ImageError e = compare_images(flat_image(8, 4, 100), flat_image(8, 4, 101));
    EXPECT_NEAR(e.psnrDb, 20.0 * std::log10(255.0), 1e-9);
    EXPECT_NEAR(e.maxAbsError, 1.0 / 255.0, 1e-12);
    EXPECT_NEAR(e.meanAbsError, 1.0 / 255.0, 1e-12);
}

TEST(ImageMetrics, OneWrongChannelAndSymmetry) {
    // One channel of one pixel of 10x10 off by the full range: max 1, mean 1/300,
    // MSE 1/300 -> PSNR 10 log10(300).
    const Image8 a = flat_image(10, 10, 0);
    Image8 b = a;
    b.rgba[4 * 37 + 1] = 255;
    const ImageError ab = compare_images(a, b), ba = compare_images(b, a);
    EXPECT_EQ(ab.maxAbsError, 1.0);
    EXPECT_NEAR(ab.meanAbsError, 1.0 / 300.0, 1e-12);
    EXPECT_NEAR(ab.psnrDb, 10.0 * std::log10(300.0), 1e-9);
    EXPECT_EQ(ab.psnrDb, ba.psnrDb);
    EXPECT_EQ(ab.meanAbsError, ba.meanAbsError);
    // Alpha is not compared.
    b = a;
    b.rgba[3] = 0;
    EXPECT_TRUE(std::isinf(compare_images(a, b).psnrDb));
}

// Magma: near-black where equal, light yellow at the full range, a dark purple for a one-level
// error (the square root keeps it visible), brighter with the error.
TEST(ImageMetrics, HeatmapIsMagmaFromEqualToTheFullRange) {
    const Image8 a = flat_image(4, 1, 0);
    Image8 b = a;
    b.rgba[4 * 1 + 0] = 1;    // pixel 1: a one-level error
    b.rgba[4 * 2 + 1] = 64;   // pixel 2: a quarter of the range
    b.rgba[4 * 3 + 2] = 255;  // pixel 3: the full range
    const Image8 h = error_heatmap(a, b);
    const auto rgb = [&](int p) {
        return std::array<int, 3>{h.rgba[4 * p], h.rgba[4 * p + 1], h.rgba[4 * p + 2]};
    };
    EXPECT_EQ(rgb(0), (std::array<int, 3>{0, 0, 4}));
    EXPECT_EQ(rgb(3), (std::array<int, 3>{252, 253, 191}));
    EXPECT_GT(rgb(1)[2], rgb(1)[1]);  // purple: more blue than green
    EXPECT_GT(rgb(2)[0], rgb(1)[0]);
    EXPECT_GT(rgb(3)[1], rgb(2)[1]);
}

TEST(ImageMetrics, RefusesDifferentSizes) {
    EXPECT_THROW(compare_images(flat_image(2, 2, 0), flat_image(2, 3, 0)), Error);
    EXPECT_THROW(compare_images(Image8{}, Image8{}), Error);
}

}  // namespace
}  // namespace stone
