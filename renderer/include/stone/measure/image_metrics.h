// Error metrics between two images of the same size (issue 7's ladder scores rungs with these):
// PSNR, maximum and mean absolute error over the RGB channels, in [0, 1] units (alpha ignored).
#pragma once

#include <vector>

#include "stone/model/image.h"

namespace stone {

struct ImageError {
    double psnrDb = 0.0;        // 10 log10(1 / MSE); +infinity for identical images
    double maxAbsError = 0.0;   // largest channel difference
    double meanAbsError = 0.0;  // mean channel difference
};

// Throws stone::Error when the sizes differ or an image is empty.
void check_comparable(const Image8& a, const Image8& b);

// Throws as check_comparable.
ImageError compare_images(const Image8& a, const Image8& b);

// Per-pixel error heatmap: the square root of the largest channel difference on the ramp of
// heatmap_image, so small errors stay visible.
Image8 error_heatmap(const Image8& a, const Image8& b);

// Values in [0, 1] (row 0 = top; outside clamped, NaN as 1) in the magma colour map: near-black
// through purple and orange to light yellow.
Image8 heatmap_image(const std::vector<float>& values, int width, int height);

}  // namespace stone
