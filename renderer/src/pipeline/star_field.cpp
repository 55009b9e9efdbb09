// Star field: points at fixed pseudo-random directions, infinitely far: each is projected as a
// direction (w = 0, so the camera's position never moves it), listed under the tile it lands in,
// and drawn by that tile's job once it is shaded, only where no surface is. (Stars on a sphere
// around the origin showed as a ring round a large model framed from outside that sphere.)
#include <cmath>

#include "pipeline.h"
#include "stone/model/color.h"

namespace stone {

namespace {

// PCG32 (O'Neill, "PCG: A Family of Simple Fast Space-Efficient Statistically Good Algorithms for
// Random Number Generation", 2014): deterministic across platforms, unlike std::uniform_*.
struct Pcg32 {
    std::uint64_t state;
    explicit Pcg32(std::uint64_t seed)
        : state(seed * 6364136223846793005ULL + 1442695040888963407ULL) {}
    std::uint32_t next() {
        const std::uint64_t old = state;
        state = old * 6364136223846793005ULL + 1442695040888963407ULL;
        const std::uint32_t xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
        const std::uint32_t rot = std::uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    float uniform() { return float(next() >> 8) * (1.0f / 16777216.0f); }
};

}  // namespace

std::vector<Star> generate_stars(const StarField& field) {
    std::vector<Star> stars;
    if (!field.enabled || field.count <= 0) return stars;
    Pcg32 rng(field.seed);
    for (int s = 0; s < field.count; ++s) {
        // Uniform on the sphere: z uniform in [-1, 1], azimuth uniform (Archimedes).
        const float z = 2.0f * rng.uniform() - 1.0f;
        const float phi = 6.2831853f * rng.uniform();
        const float r = std::sqrt(std::fmax(0.0f, 1.0f - z * z));
        const float brightness = 0.25f + 0.75f * rng.uniform() * rng.uniform();
        const float tint = rng.uniform();
        // Slightly blue or warm white, as display values.
        stars.push_back({glm::vec3(r * std::cos(phi), z, r * std::sin(phi)),
                         glm::vec3(0.85f + 0.15f * tint, 0.9f, 1.0f - 0.15f * tint) * brightness});
    }
    return stars;
}

void place_star_field(const StarField& stars, const FrameUniforms& u, int tilesX, StarSet& set,
                      std::vector<std::vector<PlacedStar>>& tileStars) {
    for (std::vector<PlacedStar>& list : tileStars) list.clear();
    if (!stars.enabled || stars.count <= 0) return;
    if (!(set.madeFor == stars) || set.stars.empty()) {
        set.madeFor = stars;
        set.stars = generate_stars(stars);
    }
    const int width = u.settings.width, height = u.settings.height;
    const float w = float(width);
    const float h = float(height);
    const bool linear = u.shading == ShadingModel::Pbr;
    for (const Star& star : set.stars) {
        const glm::vec4 clip = u.clipFromWorld * glm::vec4(star.direction, 0.0f);
        if (!(clip.w > 1e-6f)) continue;  // behind the camera
        const float sx = (clip.x / clip.w * 0.5f + 0.5f) * w;
        const float sy = (0.5f - clip.y / clip.w * 0.5f) * h;
        if (!(sx >= 0.0f && sx < w && sy >= 0.0f && sy < h)) continue;
        const int x = int(sx), y = int(sy);
        tileStars[std::size_t(y / kTileSize) * tilesX + std::size_t(x / kTileSize)].push_back(
            {x, y, linear ? srgb_to_linear(star.color) : star.color});
    }
}

void draw_stars(const std::vector<PlacedStar>& stars, const TileVisibility& tile,
                TileBuffers& out) {
    for (const PlacedStar& star : stars) {
        if (star.y < tile.y0 || star.y >= tile.y1) continue;  // in another band of the tile
        const std::size_t i = tile.pixel(star.x, star.y);
        if (!(out.depth[i] < 1.0f)) out.color[i] = star.color;  // no surface there
    }
}

}  // namespace stone
