// Texture construction, texel decoding and mip chains.
#include "stone/model/texture.h"

#include <algorithm>

#include "stone/model/color.h"

namespace stone {

const char* to_string(TextureFilter filter) {
    switch (filter) {
        case TextureFilter::Nearest:
            return "nearest";
        case TextureFilter::Bilinear:
            return "bilinear";
        case TextureFilter::Trilinear:
            return "trilinear";
    }
    return "bilinear";
}

const char* to_string(TextureWrap wrap) {
    return wrap == TextureWrap::Clamp ? "clamp" : "repeat";
}

std::optional<TextureFilter> parse_texture_filter(const std::string& name) {
    for (TextureFilter f :
         {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear})
        if (name == to_string(f)) return f;
    return std::nullopt;
}

std::optional<TextureWrap> parse_texture_wrap(const std::string& name) {
    for (TextureWrap w : {TextureWrap::Repeat, TextureWrap::Clamp})
        if (name == to_string(w)) return w;
    return std::nullopt;
}

namespace {

struct DecodeTables {
    float unorm[256];   // byte / 255 (as the product sampling computes it)
    float linear[256];  // sRGB-decoded
    DecodeTables() {
        for (int i = 0; i < 256; ++i) {
            unorm[i] = float(i) * (1.0f / 255.0f);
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

const float* texel_decode_table(bool linear) {
    return linear ? tables().linear : tables().unorm;
}

glm::vec3 texel(const Texture& texture, std::size_t index, bool linear) {
    return decode(texture.texels[index], texel_decode_table(linear));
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

}  // namespace stone
