// Image files: the one place that touches stb_image / stb_image_write.
#pragma once

#include <cstdint>
#include <string>

#include "stone/model/image.h"
#include "stone/model/texture.h"

namespace stone {

// Largest texture accepted (either side), checked from the header before decoding.
constexpr int kMaxTextureSide = 16384;
// The texture memory budget: at most this many texels (8192 x 8192: 256 MB as 8-bit RGBA, 341 MB
// with its mip levels), checked from the header before decoding, so a small file that declares a
// huge image is refused at once instead of costing gigabytes.
constexpr std::uint64_t kMaxTextureTexels = std::uint64_t(8192) * 8192;

// An image file larger than this is refused before it is read.
constexpr std::uint64_t kMaxTextureFileBytes = std::uint64_t(1) << 30;

// PNG, JPG, TGA, BMP. Throws stone::Error naming the file and the problem.
Texture load_texture(const std::string& path);
// The same from the file's bytes in memory (an image inside a glTF file); `name` for messages.
Texture decode_texture(const std::string& bytes, const std::string& name);

// Written as write_file writes (complete or not at all); throws stone::Error when it cannot be.
void write_png(const std::string& path, const Image8& image);

}  // namespace stone
