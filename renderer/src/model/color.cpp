// Colour helpers: packed 0xAARRGGBB and linear float versions, sRGB transfer functions.
#include "stone/model/color.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "stone/model/math.h"

namespace stone {

namespace {

std::uint32_t channel(PackedColor c, int shift) {
    return (c >> shift) & 0xFFu;
}

}  // namespace

glm::vec3 unpack_color(PackedColor c) {
    return glm::vec3(float(channel(c, 16)), float(channel(c, 8)), float(channel(c, 0))) / 255.0f;
}

float srgb_to_linear(float encoded) {
    const float c = saturate(encoded);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float linear) {
    const float c = saturate(linear);
    return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

glm::vec3 srgb_to_linear(glm::vec3 e) {
    return {srgb_to_linear(e.x), srgb_to_linear(e.y), srgb_to_linear(e.z)};
}

glm::vec3 linear_to_srgb(glm::vec3 l) {
    return {linear_to_srgb(l.x), linear_to_srgb(l.y), linear_to_srgb(l.z)};
}

namespace {

// The byte pack_color makes of linear_to_srgb(x): the definition the table reproduces.
std::uint8_t srgb_byte_exact(float x) {
    return std::uint8_t(saturate(linear_to_srgb(x)) * 255.0f + 0.5f);
}

std::uint32_t bits_of(float x) {
    std::uint32_t b;
    std::memcpy(&b, &x, 4);
    return b;
}

float float_of(std::uint32_t b) {
    float x;
    std::memcpy(&x, &b, 4);
    return x;
}

// Below 2^-13 every value encodes to 0 (2^-13 * 12.92 * 255 + 0.5 < 1); from there to 1 the
// floats are split into buckets of 2^15 consecutive bit patterns (8 mantissa bits: 256 buckets an
// octave). The encoding rises by at most one byte inside a bucket (its steepest slope, about 3300
// bytes per unit near the linear segment's end, times a bucket's width there, is below 0.03; near
// 1 it is 170 bytes per unit times 2^-9), so a bucket's first byte plus one comparison with the
// next byte's threshold gives the exact byte.
constexpr std::uint32_t kSrgbFirstBits = 0x39000000u;  // 2^-13
constexpr int kSrgbBucketShift = 15;
constexpr std::uint32_t kSrgbBuckets = (0x3F800000u - kSrgbFirstBits) >> kSrgbBucketShift;

struct SrgbTable {
    std::uint8_t first[kSrgbBuckets];  // byte at each bucket's lowest value
    float threshold[257];              // smallest value encoding to each byte; 256: never reached

    SrgbTable() {
        // The encoding is monotonic: each threshold by bisection on the bit patterns in [0, 1].
        threshold[0] = 0.0f;
        for (int v = 1; v < 256; ++v) {
            std::uint32_t lo = 0, hi = 0x3F800000u;  // encodes below v at lo, to v or more at hi
            while (hi - lo > 1) {
                const std::uint32_t mid = lo + (hi - lo) / 2;
                (srgb_byte_exact(float_of(mid)) >= v ? hi : lo) = mid;
            }
            threshold[v] = float_of(hi);
        }
        threshold[256] = INFINITY;
        for (std::uint32_t k = 0; k < kSrgbBuckets; ++k)
            first[k] = srgb_byte_exact(float_of(kSrgbFirstBits + (k << kSrgbBucketShift)));
    }
};

}  // namespace

std::uint8_t linear_to_srgb_byte(float x) {
    static const SrgbTable table;
    if (!(x >= float_of(kSrgbFirstBits))) return 0;  // NaN too
    if (x >= 1.0f) return 255;
    const std::uint8_t first = table.first[(bits_of(x) - kSrgbFirstBits) >> kSrgbBucketShift];
    return std::uint8_t(first + (x >= table.threshold[first + 1]));
}

void magma(float t, std::uint8_t rgb[3]) {
    // By linear interpolation between eleven of its colours.
    static constexpr std::uint8_t kMagma[11][3] = {{0, 0, 4},       {20, 14, 54},   {59, 15, 112},
                                                   {101, 26, 128},  {140, 41, 129}, {183, 55, 121},
                                                   {222, 73, 104},  {246, 110, 92}, {254, 159, 109},
                                                   {254, 207, 146}, {252, 253, 191}};
    const double at = std::clamp(std::isfinite(t) ? double(t) : 1.0, 0.0, 1.0) * 10.0;
    const int i = std::min(int(at), 9);
    const double f = at - i;
    for (int c = 0; c < 3; ++c)
        rgb[c] =
            std::uint8_t(std::lround(kMagma[i][c] + (double(kMagma[i + 1][c]) - kMagma[i][c]) * f));
}

}  // namespace stone
