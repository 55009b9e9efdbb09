// Texture construction and sampling (nearest / bilinear, repeat / clamp).
#include "stone/texture.h"

#include <cmath>

#include "stone/color.h"

namespace stone {

namespace {

struct DecodeTables {
    float unorm[256];   // byte / 255
    float linear[256];  // sRGB-decoded
    DecodeTables() {
        for (int i = 0; i < 256; ++i) {
            unorm[i] = float(i) / 255.0f;
            linear[i] = srgb_to_linear(unorm[i]);
        }
    }
};

const DecodeTables& tables() {
    static const DecodeTables t;
    return t;
}

std::uint32_t quantize(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return std::uint32_t(v * 255.0f + 0.5f);
}

glm::vec3 decode(std::uint32_t t, const float* table) {
    return {table[t & 0xFF], table[(t >> 8) & 0xFF], table[(t >> 16) & 0xFF]};
}

}  // namespace

Texture make_texture(int width, int height, const std::vector<glm::vec3>& encodedTexels) {
    Texture t;
    t.width = width;
    t.height = height;
    t.texels.resize(encodedTexels.size());
    for (std::size_t i = 0; i < encodedTexels.size(); ++i) {
        const glm::vec3 c = encodedTexels[i];
        t.texels[i] = quantize(c.x) | quantize(c.y) << 8 | quantize(c.z) << 16;
    }
    return t;
}

glm::vec3 texel(const Texture& texture, std::size_t index, bool linear) {
    return decode(texture.texels[index], linear ? tables().linear : tables().unorm);
}

Texture make_checker_texture(int size, int cells) {
    std::vector<glm::vec3> texels(std::size_t(size) * size);
    const int cell = size / cells > 0 ? size / cells : 1;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
            texels[std::size_t(y) * size + x] =
                ((x / cell + y / cell) % 2 == 0) ? glm::vec3(1.0f, 0.0f, 1.0f) : glm::vec3(0.0f);
    return make_texture(size, size, texels);
}

namespace {

// Texel coordinate -> index for coordinates at most one texel outside [0, size): the callers
// reduce the coordinate to [0, size] first, so no modulo is needed per texel.
int wrap_near(int i, int size, TextureWrap wrap) {
    if (wrap == TextureWrap::Clamp) return i < 0 ? 0 : (i >= size ? size - 1 : i);
    return i < 0 ? i + size : (i >= size ? i - size : i);
}

// floor for the range sampling uses (|x| < 2^31); std::floor is a library call on baseline x86-64.
int floor_to_int(float x) {
    const int i = int(x);
    return i - (x < float(i));
}

// Repeat keeps the fractional part, clamp keeps [0, 1]; non-finite coordinates become 0.
float reduce(float x, TextureWrap wrap) {
    if (!std::isfinite(x)) return 0.0f;
    if (wrap == TextureWrap::Clamp) return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x);
    if (!(std::fabs(x) < 1e9f)) return 0.0f;  // beyond float's integer precision: no fraction
    return x - float(floor_to_int(x));
}

}  // namespace

glm::vec3 sample(const Texture& texture, glm::vec2 uv, TextureFilter filter, TextureWrap wrap,
                 bool linear) {
    const std::uint32_t* texels = texture.texels.data();
    const float* table = linear ? tables().linear : tables().unorm;
    const int w = texture.width;
    const int h = texture.height;
    if (w <= 0 || h <= 0) return glm::vec3(1.0f);
    const float x = reduce(uv.x, wrap) * float(w);
    const float y = (1.0f - reduce(uv.y, wrap)) * float(h);  // in [0, h]
    if (filter == TextureFilter::Nearest) {
        const int ix = wrap_near(floor_to_int(x), w, wrap);
        const int iy = wrap_near(floor_to_int(y), h, wrap);
        return decode(texels[std::size_t(iy) * w + ix], table);
    }
    const float fx = x - 0.5f;
    const float fy = y - 0.5f;
    const int x0 = floor_to_int(fx);
    const int y0 = floor_to_int(fy);
    const float tx = fx - float(x0);
    const float ty = fy - float(y0);
    const int ix0 = wrap_near(x0, w, wrap), ix1 = wrap_near(x0 + 1, w, wrap);
    const std::size_t row0 = std::size_t(wrap_near(y0, h, wrap)) * w;
    const std::size_t row1 = std::size_t(wrap_near(y0 + 1, h, wrap)) * w;
    const glm::vec3 top =
        decode(texels[row0 + ix0], table) * (1.0f - tx) + decode(texels[row0 + ix1], table) * tx;
    const glm::vec3 bottom =
        decode(texels[row1 + ix0], table) * (1.0f - tx) + decode(texels[row1 + ix1], table) * tx;
    return top * (1.0f - ty) + bottom * ty;
}

}  // namespace stone
