// Texture construction and sampling (nearest / bilinear, repeat / clamp).
#include "stone/texture.h"

#include <cmath>

#include "stone/color.h"

namespace stone {

Texture make_texture(int width, int height, std::vector<glm::vec3> encodedTexels) {
    Texture t;
    t.width = width;
    t.height = height;
    t.texels = std::move(encodedTexels);
    t.linearTexels.resize(t.texels.size());
    for (std::size_t i = 0; i < t.texels.size(); ++i)
        t.linearTexels[i] = srgb_to_linear(t.texels[i]);
    return t;
}

Texture make_checker_texture(int size, int cells) {
    std::vector<glm::vec3> texels(std::size_t(size) * size);
    const int cell = size / cells > 0 ? size / cells : 1;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
            texels[std::size_t(y) * size + x] =
                ((x / cell + y / cell) % 2 == 0) ? glm::vec3(1.0f, 0.0f, 1.0f) : glm::vec3(0.0f);
    return make_texture(size, size, std::move(texels));
}

namespace {

int wrap_index(int i, int size, TextureWrap wrap) {
    if (wrap == TextureWrap::Clamp) return i < 0 ? 0 : (i >= size ? size - 1 : i);
    const int m = i % size;
    return m < 0 ? m + size : m;
}

// Keeps texel coordinates in a range where float -> int conversion is defined.
float bounded(float x) {
    if (!std::isfinite(x)) return 0.0f;
    return std::fmod(x, 1048576.0f);
}

}  // namespace

glm::vec3 sample(const Texture& texture, glm::vec2 uv, TextureFilter filter, TextureWrap wrap,
                 bool linear) {
    const std::vector<glm::vec3>& texels = linear ? texture.linearTexels : texture.texels;
    const int w = texture.width;
    const int h = texture.height;
    if (w <= 0 || h <= 0) return glm::vec3(1.0f);
    // Clamp wraps to [0, 1] first; repeat keeps the fraction (fmod in bounded keeps it exact).
    float u = bounded(uv.x);
    float v = bounded(uv.y);
    if (wrap == TextureWrap::Clamp) {
        u = u < 0.0f ? 0.0f : (u > 1.0f ? 1.0f : u);
        v = v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
    }
    const float x = u * float(w);
    const float y = (1.0f - v) * float(h);
    auto at = [&](int ix, int iy) {
        return texels[std::size_t(wrap_index(iy, h, wrap)) * w + wrap_index(ix, w, wrap)];
    };
    if (filter == TextureFilter::Nearest) return at(int(std::floor(x)), int(std::floor(y)));
    const float fx = x - 0.5f;
    const float fy = y - 0.5f;
    const float x0 = std::floor(fx);
    const float y0 = std::floor(fy);
    const float tx = fx - x0;
    const float ty = fy - y0;
    const int ix = int(x0);
    const int iy = int(y0);
    const glm::vec3 top = at(ix, iy) * (1.0f - tx) + at(ix + 1, iy) * tx;
    const glm::vec3 bottom = at(ix, iy + 1) * (1.0f - tx) + at(ix + 1, iy + 1) * tx;
    return top * (1.0f - ty) + bottom * ty;
}

}  // namespace stone
