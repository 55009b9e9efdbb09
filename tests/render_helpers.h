// Rendering for tests that look at float values: FrameRequest::floats.
#pragma once

#include <utility>

#include "stone/pipeline/render.h"

namespace stone::test {

// The frame's float values, with the debug buffers of `views`.
inline Framebuffer render_floats(Renderer& renderer, const Scene& scene,
                                 const RenderSettings& settings,
                                 std::uint32_t views = view_bit(View::Color),
                                 RenderStats* stats = nullptr) {
    Frame frame;
    const RenderStats s = renderer.render(scene, settings, {.views = views, .floats = true}, frame);
    if (stats) *stats = s;
    return std::move(frame.floats);
}

// The frame's colour view.
inline Image8 render_color(Renderer& renderer, const Scene& scene, const RenderSettings& settings) {
    Frame frame;
    renderer.render(scene, settings, {}, frame);
    return std::move(frame.views[int(View::Color)]);
}

}  // namespace stone::test
