// Resolve: float buffers to 8-bit RGBA, one image per view.
#include "stone/resolve.h"

#include <cmath>
#include <vector>

#include "stone/color.h"
#include "stone/math.h"

namespace stone {

namespace {

constexpr View kViews[] = {View::Color,    View::Normals,  View::Depth,
                           View::Overdraw, View::Lighting, View::Uv};

void put(Image8& image, std::size_t i, glm::vec3 c) {
    const PackedColor p = pack_color(c);
    image.rgba[4 * i + 0] = std::uint8_t(p >> 16);
    image.rgba[4 * i + 1] = std::uint8_t(p >> 8);
    image.rgba[4 * i + 2] = std::uint8_t(p);
    image.rgba[4 * i + 3] = 255;
}

// Eye distance from window depth for the GL projection: z_ndc = 2 d - 1,
// distance = 2 n f / (f + n - z_ndc (f - n)).
float linear_depth(float d, float n, float f) {
    const float zNdc = 2.0f * d - 1.0f;
    return 2.0f * n * f / (f + n - zNdc * (f - n));
}

}  // namespace

const char* to_string(View view) {
    switch (view) {
        case View::Color:
            return "color";
        case View::Normals:
            return "normals";
        case View::Depth:
            return "depth";
        case View::Overdraw:
            return "overdraw";
        case View::Lighting:
            return "lighting";
        case View::Uv:
            return "uv";
    }
    return "color";
}

std::optional<View> parse_view(const std::string& name) {
    for (View v : kViews)
        if (name == to_string(v)) return v;
    return std::nullopt;
}

std::uint32_t buffer_for_view(View view) {
    switch (view) {
        case View::Normals:
            return kBufferNormals;
        case View::Overdraw:
            return kBufferOverdraw;
        case View::Lighting:
            return kBufferLighting;
        case View::Uv:
            return kBufferUv;
        default:
            return 0;
    }
}

std::uint32_t overdraw_color(std::uint16_t count) {
    static constexpr std::uint32_t kPalette[] = {0xFF000000u, 0xFF0000FFu, 0xFF00FF00u, 0xFFFFFF00u,
                                                 0xFFFF0000u};
    return kPalette[count < 4 ? count : 4];
}

Image8 resolve(const Framebuffer& fb, View view, int width, int height) {
    Image8 image;
    image.width = width > 0 && width < fb.width ? width : fb.width;
    image.height = height > 0 && height < fb.height ? height : fb.height;
    const std::size_t n = std::size_t(image.width) * image.height;
    image.rgba.assign(4 * n, 0);
    for (std::size_t k = 0; k < n; ++k) image.rgba[4 * k + 3] = 255;
    const std::uint32_t needed = buffer_for_view(view);
    if (needed != 0 && !(fb.buffers & needed)) return image;

    // The framebuffer pixel behind each output pixel (nearest, pixel centres).
    std::vector<std::size_t> source(n);
    for (int y = 0; y < image.height; ++y) {
        const std::size_t row =
            std::size_t((2 * y + 1) * fb.height / (2 * image.height)) * fb.width;
        for (int x = 0; x < image.width; ++x)
            source[std::size_t(y) * image.width + x] =
                row + std::size_t((2 * x + 1) * fb.width / (2 * image.width));
    }

    switch (view) {
        case View::Color:
            for (std::size_t k = 0; k < n; ++k) {
                const glm::vec3 c = fb.color[source[k]];
                put(image, k, fb.linearColor ? linear_to_srgb(c) : c);
            }
            break;
        case View::Normals:
            for (std::size_t k = 0; k < n; ++k)
                if (fb.depth[source[k]] < 1.0f) put(image, k, fb.normal[source[k]] * 0.5f + 0.5f);
            break;
        case View::Depth: {
            float lo = INFINITY, hi = -INFINITY;
            for (std::size_t k = 0; k < n; ++k)
                if (const float z = fb.depth[source[k]]; z < 1.0f) {
                    const float d = linear_depth(z, fb.nearPlane, fb.farPlane);
                    lo = std::fmin(lo, d);
                    hi = std::fmax(hi, d);
                }
            const float range = hi > lo ? hi - lo : 1.0f;
            for (std::size_t k = 0; k < n; ++k)
                if (const float z = fb.depth[source[k]]; z < 1.0f) {
                    const float d = linear_depth(z, fb.nearPlane, fb.farPlane);
                    // Near is white, far is dark grey; the background stays black.
                    put(image, k, glm::vec3(1.0f - 0.85f * (d - lo) / range));
                }
            break;
        }
        case View::Overdraw:
            for (std::size_t k = 0; k < n; ++k)
                put(image, k, unpack_color(overdraw_color(fb.overdraw[source[k]])));
            break;
        case View::Lighting:
            for (std::size_t k = 0; k < n; ++k) {
                const glm::vec3 l = fb.lighting[source[k]];
                put(image, k, fb.linearColor ? linear_to_srgb(l) : l);
            }
            break;
        case View::Uv:
            for (std::size_t k = 0; k < n; ++k)
                if (fb.depth[source[k]] < 1.0f) {
                    const glm::vec2 uv = fb.uv[source[k]];
                    put(image, k, {uv.x - std::floor(uv.x), uv.y - std::floor(uv.y), 0.0f});
                }
            break;
    }
    return image;
}

}  // namespace stone
