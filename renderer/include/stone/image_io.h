// Image files: the one place that touches stb_image / stb_image_write.
#pragma once

#include <string>

#include "stone/resolve.h"
#include "stone/texture.h"

namespace stone {

// Largest texture accepted (either side), checked from the header before decoding.
constexpr int kMaxTextureSide = 16384;

// PNG, JPG, TGA, BMP. Throws stone::Error naming the file and the problem.
Texture load_texture(const std::string& path);

// Written as write_file writes (complete or not at all); throws stone::Error when it cannot be.
void write_png(const std::string& path, const Image8& image);

}  // namespace stone
