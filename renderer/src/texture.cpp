// Texture construction, mip chains and sampling (nearest / bilinear / trilinear, repeat / clamp).
#include "stone/texture.h"

#include <algorithm>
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
    build_mips(t);
    return t;
}

void build_mips(Texture& t) {
    t.mips.clear();
    int w = t.width, h = t.height;
    const std::uint32_t* src = t.texels.data();
    while (w > 1 || h > 1) {
        MipLevel level;
        level.width = std::max(1, w / 2);
        level.height = std::max(1, h / 2);
        level.texels.resize(std::size_t(level.width) * level.height);
        for (int y = 0; y < level.height; ++y)
            for (int x = 0; x < level.width; ++x) {
                const int x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
                const int y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
                const std::uint32_t q[4] = {
                    src[std::size_t(y0) * w + x0], src[std::size_t(y0) * w + x1],
                    src[std::size_t(y1) * w + x0], src[std::size_t(y1) * w + x1]};
                std::uint32_t out = 0;
                for (int c = 0; c < 3; ++c) {
                    unsigned sum = 2;  // rounds the mean of four to nearest
                    for (std::uint32_t v : q) sum += (v >> (8 * c)) & 0xFF;
                    out |= (sum / 4) << (8 * c);
                }
                level.texels[std::size_t(y) * level.width + x] = out;
            }
        t.mips.push_back(std::move(level));
        w = t.mips.back().width;
        h = t.mips.back().height;
        src = t.mips.back().texels.data();
    }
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

namespace {

glm::vec3 bilinear(const std::uint32_t* texels, int w, int h, float rx, float ry, TextureWrap wrap,
                   const float* table) {
    const float fx = rx * float(w) - 0.5f;
    const float fy = (1.0f - ry) * float(h) - 0.5f;  // in [-0.5, h - 0.5]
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

}  // namespace

glm::vec3 sample(const Texture& texture, glm::vec2 uv, TextureFilter filter, TextureWrap wrap,
                 bool linear, float lod) {
    const std::uint32_t* texels = texture.texels.data();
    const float* table = linear ? tables().linear : tables().unorm;
    const int w = texture.width;
    const int h = texture.height;
    if (w <= 0 || h <= 0) return glm::vec3(1.0f);
    const float rx = reduce(uv.x, wrap);
    const float ry = reduce(uv.y, wrap);
    if (filter == TextureFilter::Nearest) {
        const int ix = wrap_near(floor_to_int(rx * float(w)), w, wrap);
        const int iy = wrap_near(floor_to_int((1.0f - ry) * float(h)), h, wrap);
        return decode(texels[std::size_t(iy) * w + ix], table);
    }
    const int levels = int(texture.mips.size());
    if (filter == TextureFilter::Bilinear || levels == 0 || !(lod > 0.0f))
        return bilinear(texels, w, h, rx, ry, wrap, table);
    const float l = std::fmin(lod, float(levels));
    const int l0 = int(l);
    const float t = l - float(l0);
    const auto level = [&](int i) {
        return i == 0 ? bilinear(texels, w, h, rx, ry, wrap, table)
                      : bilinear(texture.mips[i - 1].texels.data(), texture.mips[i - 1].width,
                                 texture.mips[i - 1].height, rx, ry, wrap, table);
    };
    const glm::vec3 a = level(l0);
    return t > 0.0f && l0 < levels ? a * (1.0f - t) + level(l0 + 1) * t : a;
}

}  // namespace stone
