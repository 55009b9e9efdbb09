// Textures and their sampling: nearest or bilinear, repeat or clamp.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stone {

// Trilinear: bilinear in the two mip levels around the pixel's texel footprint, blended
// (minified textures stop shimmering; magnified ones sample level 0 as bilinear does).
enum class TextureFilter { Nearest, Bilinear, Trilinear };
enum class TextureWrap { Repeat, Clamp };

// "nearest", "bilinear", "trilinear"; "repeat", "clamp": the names the CLI and scene files use.
const char* to_string(TextureFilter filter);
const char* to_string(TextureWrap wrap);
std::optional<TextureFilter> parse_texture_filter(const std::string& name);
std::optional<TextureWrap> parse_texture_wrap(const std::string& name);

// 8 bits per channel as in the file (sRGB-encoded for colour images), 4 bytes per texel: a third
// of the memory of float texels, so sampling stays in cache. Values decode through 256-entry
// tables, to the display value (byte / 255) or to linear light (sRGB-decoded) for the PBR path.
struct MipLevel {
    int width = 0;
    int height = 0;
    std::vector<std::uint32_t> texels;
};

struct Texture {
    int width = 0;
    int height = 0;
    std::vector<std::uint32_t> texels;  // 0x00BBGGRR, row 0 = top of the image
    // Levels 1.. of the mip chain, each half the size of the one before (rounded down, at least
    // 1), texels the mean of a 2x2 block of encoded values. Empty: trilinear samples level 0.
    std::vector<MipLevel> mips;
};

// Fills texture.mips from its texels (load_texture and make_texture call it).
void build_mips(Texture& texture);

// Builds a texture from encoded values in [0, 1] (row 0 = top), rounded to 8 bits.
Texture make_texture(int width, int height, const std::vector<glm::vec3>& encodedTexels);

// Texel `index` (y * width + x) as a display value, or sRGB-decoded when `linear`.
glm::vec3 texel(const Texture& texture, std::size_t index, bool linear = false);

// The visible fallback for a missing texture: magenta/black checker of `cells` x `cells`.
Texture make_checker_texture(int size = 64, int cells = 8);

// The 256-entry decode table: byte / 255, or sRGB-decoded to linear light when `linear`.
const float* texel_decode_table(bool linear);

}  // namespace stone
