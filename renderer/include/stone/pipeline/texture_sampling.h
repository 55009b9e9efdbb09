// Sampling a texture at one uv, the scalar form of the pixel stage's per-lane sampling.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "stone/model/texture.h"

namespace stone {

// uv (0,0) is the bottom-left of the image (OBJ convention). Texel centres sit at (i + 0.5) / size.
// `linear` decodes sRGB to linear light. Non-finite uv samples texel (0, 0). `lod` (trilinear
// only) is log2 of the texels per pixel, clamped to the chain; non-finite means level 0.
glm::vec3 sample(const Texture& texture, glm::vec2 uv, TextureFilter filter, TextureWrap wrap,
                 bool linear = false, float lod = 0.0f);

}  // namespace stone
