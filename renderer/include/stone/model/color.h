// Colour helpers. Lighting works on linear float RGB; packed 0xAARRGGBB values appear only at
// the edges (scene inputs, 8-bit output).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "stone/model/math.h"

namespace stone {

using PackedColor = std::uint32_t;  // 0xAARRGGBB

// 0xAARRGGBB <-> RGB in [0, 1] (alpha dropped / set). pack saturates and rounds (inline: resolve
// packs every pixel of every view each frame).
glm::vec3 unpack_color(PackedColor c);
inline PackedColor pack_color(glm::vec3 rgb, std::uint8_t alpha = 0xFF) {
    const glm::vec3 s = saturate(rgb) * 255.0f + 0.5f;
    return (PackedColor(alpha) << 24) | (PackedColor(s.x) << 16) | (PackedColor(s.y) << 8) |
           PackedColor(s.z);
}

// sRGB transfer functions (IEC 61966-2-1), exact piecewise form.
float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);
glm::vec3 srgb_to_linear(glm::vec3 encoded);
glm::vec3 linear_to_srgb(glm::vec3 linear);

// The 8-bit sRGB encoding of a linear value: exactly the channel pack_color(linear_to_srgb(x))
// gives (NaN and below 0 -> 0, above 1 -> 255), by two table reads instead of a power: the
// physically based model's every pixel is encoded on resolve.
std::uint8_t linear_to_srgb_byte(float linear);

// t in [0, 1] (outside clamped, NaN as 1) in the magma colour map (van der Walt and Smith's
// perceptually uniform map for matplotlib, the one the FLIP paper draws its error maps in):
// near-black through purple and orange to light yellow, as 8-bit R, G, B.
void magma(float t, std::uint8_t rgb[3]);

}  // namespace stone
