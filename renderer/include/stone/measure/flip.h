// FLIP (LDR), the perceptual difference of Andersson, Nilsson, Akenine-Moller, Oskarsson, Astrom
// and Fairchild, "FLIP: A Difference Evaluator for Alternating Images", HPG 2020, implemented from
// the paper's formulas and constants:
//   colour: sRGB -> linear -> YyCxCz (linearised CIELAB); each channel filtered by its contrast
//     sensitivity function (sums of Gaussians in visual degrees: achromatic a1 = 1, b1 = 0.0047;
//     red-green a1 = 1, b1 = 0.0053; blue-yellow a1 = 34.1, b1 = 0.04, a2 = 13.5, b2 = 0.025),
//     back to linear RGB clamped to [0, 1], CIELAB with the Hunt adjustment (a, b scaled by
//     L / 100), HyAB distance, raised to qc = 0.7 and mapped to [0, 1] with pc = 0.4, pt = 0.95
//     against the distance between Hunt-adjusted green and blue;
//   features: edges and points of the achromatic channel (first and second derivatives of a
//     Gaussian of sigma = 0.5 * 0.082 degrees), dE_f = (max difference / sqrt 2)^qf, qf = 0.5;
//   per pixel: dE = dE_c ^ (1 - dE_f), in [0, 1]; 0 = indistinguishable.
// Images compare as sRGB-encoded display values; alpha is ignored. FLIP is symmetric in its two
// images.
#pragma once

#include <vector>

#include "stone/model/image.h"

namespace stone {

// The paper's default observer: 0.7 m from a 0.7 m wide, 3840-pixel monitor.
constexpr double kFlipDefaultPixelsPerDegree = 67.0206;

struct FlipResult {
    double mean = 0.0;       // the pooled value the paper reports
    std::vector<float> map;  // per pixel, row 0 = top
    int width = 0;
    int height = 0;
};

// Throws stone::Error when the sizes differ or an image is empty.
FlipResult flip(const Image8& reference, const Image8& test,
                double pixelsPerDegree = kFlipDefaultPixelsPerDegree);

// The FLIP map as a heatmap image (magma, as error_heatmap).
Image8 flip_heatmap(const FlipResult& result);

}  // namespace stone
