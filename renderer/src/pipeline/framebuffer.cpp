// Framebuffer allocation: colour and depth always, debug buffers only when asked for.
#include "stone/pipeline/framebuffer.h"

namespace stone {

void Framebuffer::resize(int w, int h, std::uint32_t wanted) {
    width = w;
    height = h;
    buffers = wanted;
    const std::size_t n = std::size_t(w) * std::size_t(h);
    color.resize(n);
    depth.resize(n);
    normal.resize(wanted & kBufferNormals ? n : 0);
    overdraw.resize(wanted & kBufferOverdraw ? n : 0);
    lighting.resize(wanted & kBufferLighting ? n : 0);
    uv.resize(wanted & kBufferUv ? n : 0);
    setup.resize(wanted & kBufferSetup ? n : 0);
}

}  // namespace stone
