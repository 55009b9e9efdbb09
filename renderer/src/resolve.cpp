// Resolve: float buffers to 8-bit RGBA, one image per view.
#include "stone/resolve.h"

#include <cmath>
#include <vector>

#include "shading_packet.h"
#include "stone/color.h"
#include "stone/math.h"

namespace stone {

namespace {

constexpr View kViews[] = {View::Color,    View::Normals,  View::Depth,
                           View::Overdraw, View::Lighting, View::Uv};

// Pixel i of the image as opaque 8-bit RGBA (bytes R, G, B, A), one 32-bit store.
void put(Image8& image, std::size_t i, glm::vec3 c) {
    const PackedColor p = pack_color(c);  // 0xAARRGGBB
    const std::uint32_t rgba = (p & 0xFF00FF00u) | (p >> 16 & 0xFFu) | (p & 0xFFu) << 16;
    __builtin_memcpy(&image.rgba[4 * i], &rgba, 4);
}

// Pixels [k, k + kLanes) of the image from colours c[0..kLanes), as put() writes them, eight at
// once with no branches: the lab resolves its main view every frame, and put's saturation
// compiled to branches that took 13 ns a pixel.
void put_lanes(Image8& image, std::size_t k, const glm::vec3* c) {
    const Vec3Packet p = load_interleaved(c);
    const Lanes r = p.x, g = p.y, b = p.z;
    const auto byte = [](Lanes v) {
        return __builtin_convertvector(saturate(v) * 255.0f + 0.5f, LaneInts);
    };
    const LaneInts rgba = byte(r) | byte(g) << 8 | byte(b) << 16 | std::int32_t(0xFF000000u);
    __builtin_memcpy(&image.rgba[4 * k], &rgba, sizeof rgba);
}

// The colour view at full size from display values: every pixel eight at a time.
STONE_PACKET_CLONES void put_display_colors(Image8& image, const Framebuffer& fb) {
    const std::size_t n = std::size_t(image.width) * image.height;
    std::size_t k = 0;
    for (; k + kLanes <= n; k += kLanes) put_lanes(image, k, &fb.color[k]);
    for (; k < n; ++k) put(image, k, fb.color[k]);
}

// Calls f(k, i) for output pixel k and the framebuffer pixel i behind it (nearest, pixel
// centres); at full size i = k.
template <typename F>
void for_each_source(const Image8& image, const Framebuffer& fb, F&& f) {
    if (image.width == fb.width && image.height == fb.height) {
        const std::size_t n = std::size_t(fb.width) * fb.height;
        for (std::size_t k = 0; k < n; ++k) f(k, k);
        return;
    }
    std::vector<std::size_t> column(std::size_t(image.width));
    for (int x = 0; x < image.width; ++x)
        column[std::size_t(x)] = std::size_t((2 * x + 1) * fb.width / (2 * image.width));
    for (int y = 0; y < image.height; ++y) {
        const std::size_t row =
            std::size_t((2 * y + 1) * fb.height / (2 * image.height)) * fb.width;
        const std::size_t first = std::size_t(y) * image.width;
        for (int x = 0; x < image.width; ++x) f(first + x, row + column[std::size_t(x)]);
    }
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
    image.rgba.resize(4 * n);
    const bool fullSize = image.width == fb.width && image.height == fb.height;
    if (view == View::Color && fullSize && !fb.linearColor) {  // writes every pixel
        put_display_colors(image, fb);
        return image;
    }
    const std::uint32_t black = 0xFF000000u;
    for (std::size_t k = 0; k < n; ++k) __builtin_memcpy(&image.rgba[4 * k], &black, 4);
    const std::uint32_t needed = buffer_for_view(view);
    if (needed != 0 && !(fb.buffers & needed)) return image;

    switch (view) {
        case View::Color:
            if (fb.linearColor) {
                for_each_source(image, fb, [&](std::size_t k, std::size_t i) {
                    put(image, k, linear_to_srgb(fb.color[i]));
                });
            } else {
                for_each_source(image, fb,
                                [&](std::size_t k, std::size_t i) { put(image, k, fb.color[i]); });
            }
            break;
        case View::Normals:
            for_each_source(image, fb, [&](std::size_t k, std::size_t i) {
                if (fb.depth[i] < 1.0f) put(image, k, fb.normal[i] * 0.5f + 0.5f);
            });
            break;
        case View::Depth: {
            float lo = INFINITY, hi = -INFINITY;
            for_each_source(image, fb, [&](std::size_t, std::size_t i) {
                if (const float z = fb.depth[i]; z < 1.0f) {
                    const float d = linear_depth(z, fb.nearPlane, fb.farPlane);
                    lo = std::fmin(lo, d);
                    hi = std::fmax(hi, d);
                }
            });
            const float range = hi > lo ? hi - lo : 1.0f;
            for_each_source(image, fb, [&](std::size_t k, std::size_t i) {
                if (const float z = fb.depth[i]; z < 1.0f) {
                    const float d = linear_depth(z, fb.nearPlane, fb.farPlane);
                    // Near is white, far is dark grey; the background stays black.
                    put(image, k, glm::vec3(1.0f - 0.85f * (d - lo) / range));
                }
            });
            break;
        }
        case View::Overdraw:
            for_each_source(image, fb, [&](std::size_t k, std::size_t i) {
                put(image, k, unpack_color(overdraw_color(fb.overdraw[i])));
            });
            break;
        case View::Lighting:
            for_each_source(image, fb, [&](std::size_t k, std::size_t i) {
                const glm::vec3 l = fb.lighting[i];
                put(image, k, fb.linearColor ? linear_to_srgb(l) : l);
            });
            break;
        case View::Uv:
            for_each_source(image, fb, [&](std::size_t k, std::size_t i) {
                if (fb.depth[i] < 1.0f) {
                    const glm::vec2 uv = fb.uv[i];
                    put(image, k, {uv.x - std::floor(uv.x), uv.y - std::floor(uv.y), 0.0f});
                }
            });
            break;
    }
    return image;
}

}  // namespace stone
