// A GL texture that shows one resolved view: re-allocated when the size changes, otherwise
// updated in place with glTexSubImage2D; nearest filtering so the rasterizer's pixels stay pixels.
#pragma once

#include <cstdint>

#include "stone/pipeline/resolve.h"

namespace lab {

class ViewTexture {
  public:
    ViewTexture();
    ~ViewTexture();
    ViewTexture(const ViewTexture&) = delete;
    ViewTexture& operator=(const ViewTexture&) = delete;

    void upload(const stone::Image8& image);
    std::uint32_t id() const { return id_; }
    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0; }

  private:
    std::uint32_t id_ = 0;
    int width_ = 0;
    int height_ = 0;
};

}  // namespace lab
