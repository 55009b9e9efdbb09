// Resolve: float buffers -> 8-bit RGBA images, one per view.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stone/framebuffer.h"

namespace stone {

enum class View { Color, Normals, Depth, Overdraw, Lighting, Uv };

const char* to_string(View view);
std::optional<View> parse_view(const std::string& name);
// The debug buffer a view needs (0 for colour and depth, which are always written).
std::uint32_t buffer_for_view(View view);

// Overdraw palette: 0 -> (0,0,0), 1 -> (0,0,255), 2 -> (0,255,0), 3 -> (255,255,0), 4+ ->
// (255,0,0).
std::uint32_t overdraw_color(std::uint16_t count);  // 0xAARRGGBB

struct Image8 {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // row 0 = top
};

// Colour: sRGB-encoded if the buffer is linear. Normals: n * 0.5 + 0.5. Depth: linearised with the
// frame's near/far and auto-ranged over the drawn pixels (near = white). Lighting: saturated.
// UV: (u, v, 0) wrapped to [0, 1). A view whose buffer was not written is black.
// width/height > 0 (and smaller than the frame) resolve a nearest-sampled smaller image, e.g. a
// thumbnail; depth is then auto-ranged over the sampled pixels.
Image8 resolve(const Framebuffer& framebuffer, View view, int width = 0, int height = 0);

}  // namespace stone
