#include "stone/measure/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "stone/model/color.h"
#include "stone/model/error.h"

namespace stone {

void check_comparable(const Image8& a, const Image8& b) {
    if (a.width <= 0 || a.height <= 0 || b.width <= 0 || b.height <= 0)
        throw Error("cannot compare an empty image");
    if (a.width != b.width || a.height != b.height)
        throw Error("images differ in size (" + std::to_string(a.width) + "x" +
                    std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                    std::to_string(b.height) + ")");
}

ImageError compare_images(const Image8& a, const Image8& b) {
    check_comparable(a, b);
    const std::size_t pixels = std::size_t(a.width) * a.height;
    double sumSquared = 0.0, sum = 0.0;
    int worst = 0;
    for (std::size_t p = 0; p < pixels; ++p)
        for (int c = 0; c < 3; ++c) {
            const int d = std::abs(int(a.rgba[4 * p + c]) - int(b.rgba[4 * p + c]));
            worst = std::max(worst, d);
            sum += d;
            sumSquared += double(d) * d;
        }
    const double samples = 3.0 * double(pixels);
    ImageError e;
    e.maxAbsError = worst / 255.0;
    e.meanAbsError = sum / samples / 255.0;
    const double mse = sumSquared / samples / (255.0 * 255.0);
    e.psnrDb = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    return e;
}

Image8 error_heatmap(const Image8& a, const Image8& b) {
    check_comparable(a, b);
    std::vector<float> values(std::size_t(a.width) * a.height);
    for (std::size_t p = 0; p < values.size(); ++p) {
        int d = 0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::abs(int(a.rgba[4 * p + c]) - int(b.rgba[4 * p + c])));
        // sqrt spreads small errors over more of the ramp: 1/255 is already a dark red.
        values[p] = float(std::sqrt(d / 255.0));
    }
    return heatmap_image(values, a.width, a.height);
}

Image8 heatmap_image(const std::vector<float>& values, int width, int height) {
    if (width <= 0 || height <= 0 || values.size() != std::size_t(width) * height)
        throw Error("heatmap values do not match the image size");
    Image8 out;
    out.width = width;
    out.height = height;
    out.rgba.resize(4 * values.size());
    for (std::size_t p = 0; p < values.size(); ++p) {
        magma(values[p], &out.rgba[4 * p]);
        out.rgba[4 * p + 3] = 255;
    }
    return out;
}

}  // namespace stone
