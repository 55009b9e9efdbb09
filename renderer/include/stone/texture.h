// Textures and their sampling: nearest or bilinear, repeat or clamp.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace stone {

enum class TextureFilter { Nearest, Bilinear };
enum class TextureWrap { Repeat, Clamp };

struct Texture {
    int width = 0;
    int height = 0;
    std::vector<glm::vec3> texels;        // as stored in the file (sRGB-encoded for colour images)
    std::vector<glm::vec3> linearTexels;  // the same, sRGB-decoded, for the gamma-correct pipeline
};

// Builds a texture from encoded texels (row 0 = top of the image), filling linearTexels too.
Texture make_texture(int width, int height, std::vector<glm::vec3> encodedTexels);

// The visible fallback for a missing texture: magenta/black checker of `cells` x `cells`.
Texture make_checker_texture(int size = 64, int cells = 8);

// uv (0,0) is the bottom-left of the image (OBJ convention). Texel centres sit at (i + 0.5) / size.
// `linear` picks linearTexels. Non-finite uv samples texel (0, 0).
glm::vec3 sample(const Texture& texture, glm::vec2 uv, TextureFilter filter, TextureWrap wrap,
                 bool linear = false);

}  // namespace stone
