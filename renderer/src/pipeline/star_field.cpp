// Star field: points at fixed pseudo-random directions, infinitely far: each is projected as a
// direction (w = 0, so the camera's position never moves it), listed under the tile it lands in,
// and drawn by that tile's job once it is shaded, only where no surface is. (Stars on a sphere
// around the origin showed as a ring round a large model framed from outside that sphere.)
#include <array>
#include <cmath>

#include "pipeline.h"
#include "shading_packet.h"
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

void place_star_field(const StarField& stars, const FrameUniforms& u, int tilesX, int tileCount,
                      StarSet& set) {
    set.tiles.resize(std::size_t(tileCount));
    const auto clear = [&] {
        for (std::vector<PlacedStar>& list : set.tiles) list.clear();
    };
    if (!stars.enabled || stars.count <= 0) {
        clear();
        set.placedFor.reset();
        return;
    }
    if (!(set.madeFor == stars) || set.stars.empty()) {
        set.madeFor = stars;
        set.placedFor.reset();
        set.stars = generate_stars(stars);
        const std::size_t padded = (set.stars.size() + 3) / 4 * 4;
        set.x.assign(padded, 0.0f);
        set.y.assign(padded, 0.0f);
        set.z.assign(padded, 0.0f);
        for (std::size_t i = 0; i < set.stars.size(); ++i) {
            set.x[i] = set.stars[i].direction.x;
            set.y[i] = set.stars[i].direction.y;
            set.z[i] = set.stars[i].direction.z;
        }
    }
    const int width = u.settings.width, height = u.settings.height;
    const float w = float(width);
    const float h = float(height);
    const bool linear = u.shading == ShadingModel::Pbr;
    const StarSet::Placement placement{u.clipFromWorld, width, height, tilesX, linear};
    if (set.placedFor == placement) return;
    set.placedFor = placement;
    clear();
    // Most stars lie outside the view. Four directions at a time are first tested, without a
    // division, against the frustum's side planes (|x| <= w, |y| <= w in clip space) and in front
    // (w > 0), loosened by `slack`, far more than the float rounding of the clip coordinates (each
    // a sum of three products of a direction's unit-bounded components) can move them; the stars
    // that pass are placed as before, so the stars placed are the same.
    const glm::mat4& m = u.clipFromWorld;
    const auto bound = [&](int row) {
        return std::fabs(m[0][row]) + std::fabs(m[1][row]) + std::fabs(m[2][row]);
    };
    const float slack = 1e-4f * (bound(0) + bound(1) + bound(3));
    const float nearest = 1e-6f - slack;
    // The rows x, y and w of the matrix's upper 3x3 (a direction's w is 0), one value per lane,
    // in registers across the loop (read through `m` they were loaded again for every four stars:
    // the lists written in the loop might alias it).
    const auto row = [&](int r) {
        return std::array<Floats4, 3>{Floats4{} + m[0][r], Floats4{} + m[1][r],
                                      Floats4{} + m[2][r]};
    };
    const std::array<Floats4, 3> rx = row(0), ry = row(1), rw = row(3);
    const Floats4 slack4 = Floats4{} + slack, nearest4 = Floats4{} + nearest;
    using Words = std::uint64_t __attribute__((vector_size(sizeof(Ints4))));
    for (std::size_t first = 0; first < set.x.size(); first += 4) {
        Floats4 dx, dy, dz;
        __builtin_memcpy(&dx, &set.x[first], sizeof dx);
        __builtin_memcpy(&dy, &set.y[first], sizeof dy);
        __builtin_memcpy(&dz, &set.z[first], sizeof dz);
        const Floats4 cx = dx * rx[0] + dy * rx[1] + dz * rx[2];
        const Floats4 cy = dx * ry[0] + dy * ry[1] + dz * ry[2];
        const Floats4 cw = dx * rw[0] + dy * rw[1] + dz * rw[2];
        const Floats4 reach = cw + slack4;
        const Ints4 maybe =
            (cw > nearest4) & (cx <= reach) & (-cx <= reach) & (cy <= reach) & (-cy <= reach);
        const Words words = (Words)maybe;
        if ((words[0] | words[1]) == 0) continue;
        for (std::size_t k = 0; k < 4; ++k) {
            const std::size_t i = first + k;
            if (!maybe[k] || i >= set.stars.size()) continue;  // outside, or the padding
            const Star& star = set.stars[i];
            const glm::vec4 clip = m * glm::vec4(star.direction, 0.0f);
            if (!(clip.w > 1e-6f)) continue;  // behind the camera
            const float sx = (clip.x / clip.w * 0.5f + 0.5f) * w;
            const float sy = (0.5f - clip.y / clip.w * 0.5f) * h;
            if (!(sx >= 0.0f && sx < w && sy >= 0.0f && sy < h)) continue;
            const int x = int(sx), y = int(sy);
            set.tiles[std::size_t(y / kTileSize) * tilesX + std::size_t(x / kTileSize)].push_back(
                {x, y, linear ? srgb_to_linear(star.color) : star.color});
        }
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
