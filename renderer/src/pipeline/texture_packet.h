// Texture sampling over packets of kLanes coordinates: every step is a loop over all lanes with
// selects instead of branches, so the pixel stage's x86-64-v3 clone turns it into vector code
// (texel fetches stay scalar loads, put together into vectors: GCC's generic tuning emits no
// gathers). The public stone::sample runs a one-lane packet: there is one implementation of each
// filter. Internal to the renderer.
#pragma once

#include <algorithm>
#include <cstdint>

#include "shading_packet.h"
#include "stone/model/texture.h"

namespace stone {

namespace texture_lanes {

// One level of a texture: its texels, row 0 at the top.
struct Grid {
    const std::uint32_t* texels;
    int width, height;
};

// floor for the range sampling uses (|x| < 2^31), per lane.
inline LaneInts floor_to_int(Lanes x) {
    const LaneInts i = __builtin_convertvector(x, LaneInts);
    return i + (x < __builtin_convertvector(i, Lanes));  // true is -1
}

// Texel coordinate -> index for coordinates at most one texel outside [0, size): coordinates are
// reduced to [0, size] first, so no modulo is needed per texel.
inline LaneInts wrap_near(LaneInts i, int size, bool clamp) {
    if (clamp) return i < 0 ? LaneInts{} : (i >= size ? LaneInts{} + (size - 1) : i);
    return i < 0 ? i + size : (i >= size ? i - size : i);
}

// Repeat keeps the fractional part, clamp keeps [0, 1]; non-finite coordinates become 0, and so
// do repeated ones beyond float's integer precision (no fraction left).
inline Lanes reduce(Lanes x, bool clamp) {
    const LaneInts finite = (x >= -3.4028235e38f) & (x <= 3.4028235e38f);  // false for NaN too
    if (clamp) return finite ? saturate(x) : Lanes{};
    const LaneInts small = (x > -1e9f) & (x < 1e9f);
    const Lanes within = small ? x : Lanes{};
    const Lanes fraction = within - __builtin_convertvector(floor_to_int(within), Lanes);
    return finite & small ? fraction : Lanes{};
}

// Texels per lane, decoded: display values as their bytes (0 to 255, scaled once at the end),
// linear light by the table (already in [0, 1]).
inline Vec3Packet decode(LaneInts t, bool linear) {
    const LaneInts r = t & 0xFF, gr = (t >> 8) & 0xFF, b = (t >> 16) & 0xFF;
    if (!linear)
        return {__builtin_convertvector(r, Lanes), __builtin_convertvector(gr, Lanes),
                __builtin_convertvector(b, Lanes)};
    const float* table = texel_decode_table(true);
    Vec3Packet out;
    for (int i = 0; i < kLanes; ++i) {
        out.x[i] = table[r[i]];
        out.y[i] = table[gr[i]];
        out.z[i] = table[b[i]];
    }
    return out;
}

// What one decoded unit is worth: decode leaves display values as bytes.
inline float decoded_unit(bool linear) {
    return linear ? 1.0f : 1.0f / 255.0f;
}

// The texels at `index` per lane.
inline LaneInts fetch(const Grid& g, LaneInts index) {
    LaneInts t{};
    for (int i = 0; i < kLanes; ++i) t[i] = std::int32_t(g.texels[index[i]]);
    return t;
}

// The texel at `index` per lane (`left`) and its right-hand neighbour in the same row (`right`),
// read as one 64-bit word a lane. Lanes 0, 1, 4, 5 go to one vector of words and 2, 3, 6, 7 to
// the other, so that the low halves of the two, taken per 128-bit half, are the lanes in order
// (and so are the high halves): one shuffle each.
inline void fetch_pairs(const Grid& g, LaneInts index, LaneInts& left, LaneInts& right) {
    using Pairs = std::uint64_t __attribute__((vector_size(4 * sizeof(std::uint64_t))));
    const auto pair = [&](int i) {
        std::uint64_t p;
        __builtin_memcpy(&p, &g.texels[index[i]], sizeof p);
        return p;
    };
    const Pairs a = {pair(0), pair(1), pair(4), pair(5)};
    const Pairs b = {pair(2), pair(3), pair(6), pair(7)};
    LaneInts x, y;
    __builtin_memcpy(&x, &a, sizeof x);
    __builtin_memcpy(&y, &b, sizeof y);
    static_assert(kLanes == 8);
    left = STONE_SHUFFLE(LaneInts, x, y, 0, 2, 8, 10, 4, 6, 12, 14);
    right = STONE_SHUFFLE(LaneInts, x, y, 1, 3, 9, 11, 5, 7, 13, 15);
}

inline Lanes lerp(Lanes a, Lanes b, Lanes t) {
    return a + t * (b - a);
}

// Bilinear at reduced coordinates (rx, ry), each lane's result times `scale` added to `out`:
// across each row, then between the rows. When no lane's right-hand texel wraps round (or is
// clamped) to another column, each row's two texels are read at once.
inline void bilinear_add(const Grid& g, Lanes rx, Lanes ry, bool clamp, bool linear, Lanes scale,
                         Vec3Packet& out) {
    const Lanes fx = rx * float(g.width) - 0.5f;
    const Lanes fy = (1.0f - ry) * float(g.height) - 0.5f;  // in [-0.5, h - 0.5]
    const LaneInts x0 = floor_to_int(fx);
    const LaneInts y0 = floor_to_int(fy);
    const Lanes tx = fx - __builtin_convertvector(x0, Lanes);
    const Lanes ty = fy - __builtin_convertvector(y0, Lanes);
    const LaneInts ix0 = wrap_near(x0, g.width, clamp), ix1 = wrap_near(x0 + 1, g.width, clamp);
    const LaneInts row0 = wrap_near(y0, g.height, clamp) * g.width;
    const LaneInts row1 = wrap_near(y0 + 1, g.height, clamp) * g.width;
    LaneInts t00, t10, t01, t11;  // t10: the texel right of t00, t01 the one below it
    if (!any_lane(ix1 != ix0 + 1)) {
        fetch_pairs(g, row0 + ix0, t00, t10);
        fetch_pairs(g, row1 + ix0, t01, t11);
    } else {
        t00 = fetch(g, row0 + ix0);
        t10 = fetch(g, row0 + ix1);
        t01 = fetch(g, row1 + ix0);
        t11 = fetch(g, row1 + ix1);
    }
    const Vec3Packet c00 = decode(t00, linear), c10 = decode(t10, linear);
    const Vec3Packet c01 = decode(t01, linear), c11 = decode(t11, linear);
    const Lanes s = scale * decoded_unit(linear);
    out.x += lerp(lerp(c00.x, c10.x, tx), lerp(c01.x, c11.x, tx), ty) * s;
    out.y += lerp(lerp(c00.y, c10.y, tx), lerp(c01.y, c11.y, tx), ty) * s;
    out.z += lerp(lerp(c00.z, c10.z, tx), lerp(c01.z, c11.z, tx), ty) * s;
}

inline Grid level_grid(const Texture& t, int level) {
    if (level == 0) return {t.texels.data(), t.width, t.height};
    const MipLevel& m = t.mips[std::size_t(level) - 1];
    return {m.texels.data(), m.width, m.height};
}

}  // namespace texture_lanes

// stone::sample (texture.h) for kLanes coordinates; `lod` is read for trilinear only.
inline Vec3Packet sample_lanes(const Texture& texture, Lanes u, Lanes v, Lanes lod,
                               TextureFilter filter, TextureWrap wrap, bool linear) {
    using namespace texture_lanes;
    if (texture.width <= 0 || texture.height <= 0) return broadcast(glm::vec3(1.0f));
    const bool clamp = wrap == TextureWrap::Clamp;
    const Lanes rx = reduce(u, clamp), ry = reduce(v, clamp);
    const Grid top = level_grid(texture, 0);
    if (filter == TextureFilter::Nearest) {
        const LaneInts ix = wrap_near(floor_to_int(rx * float(top.width)), top.width, clamp);
        const LaneInts iy =
            wrap_near(floor_to_int((1.0f - ry) * float(top.height)), top.height, clamp);
        const Vec3Packet c = decode(fetch(top, iy * top.width + ix), linear);
        const float unit = decoded_unit(linear);
        return {c.x * unit, c.y * unit, c.z * unit};
    }
    const int levels = int(texture.mips.size());
    Vec3Packet out{};
    if (filter == TextureFilter::Bilinear || levels == 0) {
        bilinear_add(top, rx, ry, clamp, linear, splat(1.0f), out);
        return out;
    }
    // Trilinear: each lane blends level l0 (weight 1 - t) and l0 + 1 (weight t); a lod at or
    // below 0, or not a number, samples level 0 as bilinear does. The lanes' levels differ, so
    // each level from the lowest l0 to the highest l0 + 1 is sampled for every lane with the
    // lane's weight for it (0 where the lane does not use it).
    const Lanes l = lod > 0.0f ? lanes_min(lod, splat(float(levels))) : Lanes{};
    const LaneInts l0 = __builtin_convertvector(l, LaneInts);
    const Lanes t = l - __builtin_convertvector(l0, Lanes);
    int lowest = levels, highest = 0;
    for (int i = 0; i < kLanes; ++i) {
        lowest = std::min(lowest, int(l0[i]));
        highest = std::max(highest, int(l0[i]) + (t[i] > 0.0f ? 1 : 0));
    }
    for (int level = lowest; level <= highest; ++level) {
        const Lanes weight = (l0 == level ? 1.0f - t : Lanes{}) + (l0 + 1 == level ? t : Lanes{});
        bilinear_add(level_grid(texture, level), rx, ry, clamp, linear, weight, out);
    }
    return out;
}

}  // namespace stone
