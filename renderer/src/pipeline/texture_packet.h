// Texture sampling over packets of kLanes coordinates: every step is a loop over all lanes with
// selects instead of branches, so the pixel stage's x86-64-v3 clone turns it into vector code
// (texel fetches become gathers). The public stone::sample runs a one-lane packet: there is one
// implementation of each filter. Internal to the renderer.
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

// Texels per lane, decoded and times `weight`, added to `out`. Display values decode by
// arithmetic (the table holds the same products), linear light by the table.
inline void decode_add(LaneInts t, Lanes weight, bool linear, Vec3Packet& out) {
    const LaneInts r = t & 0xFF, gr = (t >> 8) & 0xFF, b = (t >> 16) & 0xFF;
    if (!linear) {
        const float unorm = 1.0f / 255.0f;
        out.x += __builtin_convertvector(r, Lanes) * unorm * weight;
        out.y += __builtin_convertvector(gr, Lanes) * unorm * weight;
        out.z += __builtin_convertvector(b, Lanes) * unorm * weight;
        return;
    }
    const float* table = texel_decode_table(true);
    Lanes dr{}, dg{}, db{};
    for (int i = 0; i < kLanes; ++i) {
        dr[i] = table[r[i]];
        dg[i] = table[gr[i]];
        db[i] = table[b[i]];
    }
    out.x += dr * weight;
    out.y += dg * weight;
    out.z += db * weight;
}

// The texels at `index` per lane, decoded and times `weight`, added to `out`.
inline void fetch_add(const Grid& g, LaneInts index, Lanes weight, bool linear, Vec3Packet& out) {
    LaneInts t{};
    for (int i = 0; i < kLanes; ++i) t[i] = std::int32_t(g.texels[index[i]]);
    decode_add(t, weight, linear, out);
}

// The texel at `index` and its right-hand neighbour in the same row per lane, as the low and the
// high half of one 64-bit read, decoded and added as fetch_add does.
inline void fetch_pair_add(const Grid& g, LaneInts index, Lanes leftWeight, Lanes rightWeight,
                           bool linear, Vec3Packet& out) {
    using Pairs = std::uint64_t __attribute__((vector_size(kLanes * sizeof(std::uint64_t))));
    Pairs pairs{};
    for (int i = 0; i < kLanes; ++i) {
        std::uint64_t pair;
        __builtin_memcpy(&pair, &g.texels[index[i]], sizeof pair);
        pairs[i] = pair;
    }
    decode_add(__builtin_convertvector(pairs & 0xFFFFFFFFu, LaneInts), leftWeight, linear, out);
    decode_add(__builtin_convertvector(pairs >> 32, LaneInts), rightWeight, linear, out);
}

// Bilinear at reduced coordinates (rx, ry), each lane's result times `scale` added to `out`.
// When no lane's right-hand texel wraps round (or is clamped) to another column, each row's two
// texels are read at once.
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
    const Lanes w00 = (1.0f - tx) * (1.0f - ty) * scale, w10 = tx * (1.0f - ty) * scale;
    const Lanes w01 = (1.0f - tx) * ty * scale, w11 = tx * ty * scale;
    if (!any_lane(ix1 != ix0 + 1)) {
        fetch_pair_add(g, row0 + ix0, w00, w10, linear, out);
        fetch_pair_add(g, row1 + ix0, w01, w11, linear, out);
        return;
    }
    fetch_add(g, row0 + ix0, w00, linear, out);
    fetch_add(g, row0 + ix1, w10, linear, out);
    fetch_add(g, row1 + ix0, w01, linear, out);
    fetch_add(g, row1 + ix1, w11, linear, out);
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
    Vec3Packet out{};
    if (filter == TextureFilter::Nearest) {
        const LaneInts ix = wrap_near(floor_to_int(rx * float(top.width)), top.width, clamp);
        const LaneInts iy =
            wrap_near(floor_to_int((1.0f - ry) * float(top.height)), top.height, clamp);
        fetch_add(top, iy * top.width + ix, splat(1.0f), linear, out);
        return out;
    }
    const int levels = int(texture.mips.size());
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
