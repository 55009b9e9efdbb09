// Colour helpers: packed 0xAARRGGBB and linear float versions, sRGB transfer functions.
#include "stone/color.h"

#include <cmath>

#include "stone/math.h"

namespace stone {

namespace {

std::uint32_t channel(PackedColor c, int shift) {
    return (c >> shift) & 0xFFu;
}

}  // namespace

PackedColor combine_colors(PackedColor a, PackedColor b) {
    PackedColor result = 0;
    for (int shift = 0; shift < 32; shift += 8) {
        const std::uint32_t sum = channel(a, shift) + channel(b, shift);
        result |= (sum > 255u ? 255u : sum) << shift;
    }
    return result;
}

PackedColor modulate_colors(PackedColor a, PackedColor b) {
    PackedColor result = 0;
    for (int shift = 0; shift < 32; shift += 8) {
        const std::uint32_t product = channel(a, shift) * channel(b, shift);
        result |= ((product + 127u) / 255u) << shift;
    }
    return result;
}

glm::vec3 combine_colors(glm::vec3 a, glm::vec3 b) {
    return saturate(a + b);
}

glm::vec3 modulate_colors(glm::vec3 a, glm::vec3 b) {
    return a * b;
}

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

}  // namespace stone
