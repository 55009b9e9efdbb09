// Resolving a rectangle of float pixels into 8-bit views. The renderer resolves each tile from
// its own storage (render.cpp) and resolve() a whole Framebuffer (resolve.cpp) through this one
// code, so both give the same bytes for the same values.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "stone/pipeline/resolve.h"

namespace stone {

// The frame a rectangle belongs to: its size (what a full-size view has) and how to read it.
struct FrameFormat {
    int width = 0;
    int height = 0;
    bool linearColor = false;  // colour and lighting hold linear light (sRGB-encode them)
    float nearPlane = 0.0f;
    float farPlane = 0.0f;
};

// Pixels [x0, x1) x [y0, y1) of a frame: pixel (x, y) at index (y - y0) * stride + (x - x0) of
// each array (null where that buffer was not written: its view is black). Where `spanBegin` is
// set, row y holds values only in columns [spanBegin[y - y0], spanEnd[y - y0]); every other pixel
// is background: colour `background`, depth 1, debug values 0.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    std::size_t stride = 0;
    const glm::vec3* color = nullptr;
    const float* depth = nullptr;
    const glm::vec3* normal = nullptr;
    const std::uint16_t* overdraw = nullptr;
    const glm::vec3* lighting = nullptr;
    const glm::vec2* uv = nullptr;
    const std::uint8_t* setup = nullptr;  // SetupCode per pixel
    const std::int32_t* spanBegin = nullptr;
    const std::int32_t* spanEnd = nullptr;
    glm::vec3 background{0.0f};
    bool blank = false;  // every pixel is background (what the spans say, known without them)
    // The binning view's value for the whole rectangle (one tile): its triangles as a share of
    // the most any tile of the frame holds.
    bool binned = false;  // false: no binning view (a Framebuffer holds none)
    float binShare = 0.0f;
};

// The eye distances a depth view's pixels span, for its auto-range.
struct DepthRange {
    float lo = INFINITY;
    float hi = -INFINITY;
    void add(float d) {
        lo = std::fmin(lo, d);
        hi = std::fmax(hi, d);
    }
    void add(const DepthRange& r) {
        lo = std::fmin(lo, r.lo);
        hi = std::fmax(hi, r.hi);
    }
};

// A colour value as the colour view writes it: opaque 8-bit RGBA (bytes R, G, B, A in memory
// order) in one word, clamped, and sRGB-encoded when the frame holds linear light.
std::uint32_t color_word(glm::vec3 color, bool linear);

// Writes the pixels of `image` (frame-sized, or a thumbnail as view_size makes it) whose samples
// lie in `rect`. The depth view is written in two steps: here each pixel gets its eye distance
// (drawn pixels widen `range`), and finish_depth turns distances into grey levels once the range
// of the whole image is known.
void resolve_rect(const PixelRect& rect, const FrameFormat& frame, View view, Image8& image,
                  DepthRange& range);

// Rows [y0, y1) of a depth view written by resolve_rect: near = white, far = dark grey over
// `range`, background black.
void finish_depth(Image8& image, const DepthRange& range, int y0, int y1);

}  // namespace stone
