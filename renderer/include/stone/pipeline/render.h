// The renderer: draws a Scene into a Frame's 8-bit images. The stages run in DESIGN.md's order:
// vertex -> primitive setup (cull, clip) -> rasterization -> pixel -> output merge -> resolve,
// the last four per tile in the tile's own storage.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <memory>
#include <optional>

#include "stone/model/render_settings.h"
#include "stone/model/scene.h"
#include "stone/pipeline/framebuffer.h"
#include "stone/pipeline/inspect.h"
#include "stone/pipeline/resolve.h"

namespace stone {

// What a frame delivers. Each tile keeps its colour, depth and debug values in its own storage
// while it is drawn and resolves them into these images before it is released, so a frame writes
// 4 bytes a pixel per image and reads nothing back; a debug value no requested view shows is not
// computed.
struct FrameRequest {
    std::uint32_t views = view_bit(View::Color);  // views resolved at full size
    std::uint32_t thumbnails = 0;                 // views resolved at thumbnail size
    int thumbnailWidth = 0;                       // as view_size takes them
    int thumbnailHeight = 0;
    // Also keep every pixel's float values, for callers that need them (reference comparisons,
    // tests): colour, depth and the debug buffers of the requested views, at full size. Costs
    // 16 bytes a pixel and more written, and the tiles' fast path for empty pixels.
    bool floats = false;
    // An output pixel (from the top left) to explain: Frame::inspection traces its shading. Costs
    // one pixel's shading more.
    std::optional<glm::ivec2> inspect = std::nullopt;
};

struct Frame {
    std::array<Image8, kViewCount> views;       // by View; empty where not asked for
    std::array<Image8, kViewCount> thumbnails;  // the same, at thumbnail size
    Framebuffer floats;                         // with FrameRequest::floats; else empty
    PixelInspection inspection;                 // with FrameRequest::inspect; else not inside

    const Image8& view(View v) const { return views[std::size_t(v)]; }
};

struct StageTimes {
    double vertexMs = 0.0;
    double setupMs = 0.0;    // culling, clipping, snapping, binning
    double rasterMs = 0.0;   // the tiles (coverage, shading, stars, resolve) and the depth view
    double starsMs = 0.0;    // placing the star field (beside setup; tiles draw their stars)
    double upscaleMs = 0.0;  // a render-scaled frame's images upscaled to the output size
    double totalMs = 0.0;
};

struct RenderStats {
    std::uint64_t trianglesIn = 0;
    std::uint64_t trianglesCulled = 0;   // back-facing (after snapping)
    std::uint64_t trianglesClipped = 0;  // needed clipping against the near/far plane or guard band
    std::uint64_t trianglesDropped = 0;  // non-finite, degenerate or wholly outside
    std::uint64_t trianglesDrawn = 0;    // reached rasterization
    std::uint64_t pixelsShaded = 0;
    StageTimes times;
};

// Owns the worker threads (made for settings.threads, remade when it changes) and per-frame
// scratch memory; holds no scene state, so one Renderer can
// draw any number of scenes and views. Not itself thread-safe: one render() at a time.
class Renderer {
  public:
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Draws the frame `request` asks for into `frame`, whose memory is reused frame after frame
    // (an image not asked for is left empty). Throws stone::Error for settings outside their
    // documented ranges (size, subpixel bits, supersampling) and for a scene without a mesh.
    RenderStats render(const Scene& scene, const RenderSettings& settings,
                       const FrameRequest& request, Frame& frame);

  private:
    // render's frame, on the pool or the calling thread as ThreadChoice decided for it;
    // `toUpscale`: render_scaled's frame, whose images it upscales next.
    RenderStats draw(const Scene& scene, const RenderSettings& settings,
                     const FrameRequest& request, Frame& frame, bool toUpscale = false);
    RenderStats render_scaled(const Scene& scene, const RenderSettings& settings,
                              const FrameRequest& request, Frame& frame);

    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace stone
