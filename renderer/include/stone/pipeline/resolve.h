// Resolve: float values -> 8-bit RGBA images, one per view. The renderer resolves each tile into
// the images a frame asks for before the tile is released (render.h); resolve() below does the
// same for a whole Framebuffer of float values (the reference renderer, tests).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stone/model/image.h"
#include "stone/pipeline/framebuffer.h"

namespace stone {

// Setup: primitive setup's outcome for the visible triangle (front faces grey, back faces drawn
// with culling off red, clipped triangles blue, the edges the near plane made yellow; each
// triangle its own shade). Bins: the triangles binned to each tile, as a heatmap over the frame.
enum class View { Color, Normals, Depth, Overdraw, Lighting, Uv, Setup, Bins };
constexpr int kViewCount = 8;

// The views in the order of the stages that make them: primitive setup, binning, the rasterizer
// (overdraw), the pixel stage (normals, lighting, uv), output merge (depth), the output (colour).
constexpr View kPipelineOrder[kViewCount] = {View::Setup,   View::Bins,     View::Overdraw,
                                             View::Normals, View::Lighting, View::Uv,
                                             View::Depth,   View::Color};
// The stage a view shows: "primitive setup", "binning", "rasterizer", "pixel stage",
// "output merge" or "output".
const char* stage_of(View view);

// A set of views is a mask of view_bit(view).
constexpr std::uint32_t view_bit(View view) {
    return 1u << int(view);
}
constexpr std::uint32_t kAllViews = (1u << kViewCount) - 1;

const char* to_string(View view);
std::optional<View> parse_view(const std::string& name);
// The debug buffer a view needs (0 for colour and depth, which are always written), and the
// buffers a set of views needs.
std::uint32_t buffer_for_view(View view);
std::uint32_t buffers_for_views(std::uint32_t views);

// Overdraw palette: 0 -> (0,0,0), 1 -> (0,0,255), 2 -> (0,255,0), 3 -> (255,255,0), 4+ ->
// (255,0,0).
std::uint32_t overdraw_color(std::uint16_t count);  // 0xAARRGGBB

// The size of an image of a frame, each side the asked one where it is > 0 and smaller than the
// frame's, else the frame's: smaller images (thumbnails) are nearest-sampled at pixel centres.
void view_size(int frameWidth, int frameHeight, int width, int height, int& outWidth,
               int& outHeight);

// Colour: sRGB-encoded if the buffer is linear. Normals: n * 0.5 + 0.5. Depth: linearised with the
// frame's near/far and auto-ranged over the drawn pixels (near = white). Lighting: saturated.
// UV: (u, v, 0) wrapped to [0, 1). A view whose buffer was not written is black.
// width/height as view_size takes them; a thumbnail's depth is auto-ranged over its own samples.
Image8 resolve(const Framebuffer& framebuffer, View view, int width = 0, int height = 0);

// The columns [begin, end) of an image's row outside which the row holds one word on each side
// (its first pixel's before begin, its last pixel's from end on): where a frame drew something.
struct RowSpan {
    int begin = 0, end = 0;
};

// Rows [y0, y1) of `to` (its size set, its pixels allocated) from `from` by bilinear
// interpolation between pixel centres (edges clamped), with 8-bit weights: across, then down,
// each step rounded to 8 bits. With `spans` (one per row of `from`), the output pixels that read
// only the words outside them are filled with their blend instead: the same bytes.
void upscale_bilinear(const Image8& from, Image8& to, int y0, int y1,
                      const RowSpan* spans = nullptr);

}  // namespace stone
