// The shading models over packets of kLanes surface points, one value per lane in vector types
// (shading.cpp builds them for x86-64-v3 and for baseline x86-64 and picks one at load time). The
// scalar shade_blinn_phong / shade_pbr in shading.h run a one-lane packet: there is one
// implementation of each model. Internal to the renderer.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "stone/pipeline/inspect.h"
#include "stone/pipeline/shading.h"

namespace stone {

constexpr int kLanes = 8;

// One float, or one 32-bit integer / comparison mask (all bits set = true), per lane: GCC's and
// Clang's vector extensions. Arithmetic, comparisons and ?: work lane by lane and compile to
// vector instructions (two SSE registers per value on baseline x86-64, one AVX register in the
// x86-64-v3 build), so the shading maths stays in registers instead of going through arrays that
// the auto-vectoriser may or may not take. Lanes are read and written with [i].
using Lanes = float __attribute__((vector_size(kLanes * sizeof(float))));
using LaneInts = std::int32_t __attribute__((vector_size(kLanes * sizeof(std::int32_t))));
// One double per lane (the rasterizer's wide edge values: arithmetic and conversions only).
using Doubles = double __attribute__((vector_size(kLanes * sizeof(double))));
// Half a packet: four lanes. Doubles are worked on four at a time where comparisons or loops are
// involved (one AVX register each): GCC compares wider vectors of doubles lane by lane and keeps
// them in memory across loops.
using Floats4 = float __attribute__((vector_size(4 * sizeof(float))));
using Ints4 = std::int32_t __attribute__((vector_size(4 * sizeof(std::int32_t))));
using Doubles4 = double __attribute__((vector_size(4 * sizeof(double))));
using Longs4 = std::int64_t __attribute__((vector_size(4 * sizeof(std::int64_t))));

// Lanes [4 half, 4 half + 4) of v.
inline Floats4 half_of(Lanes v, int half) {
    Floats4 h;
    __builtin_memcpy(&h, reinterpret_cast<const float*>(&v) + 4 * half, sizeof h);
    return h;
}

inline Lanes from_halves(Floats4 low, Floats4 high) {
    Lanes v;
    __builtin_memcpy(reinterpret_cast<float*>(&v), &low, sizeof low);
    __builtin_memcpy(reinterpret_cast<float*>(&v) + 4, &high, sizeof high);
    return v;
}

// Lanes of a and b by constant indices (indices from kLanes name b's): GCC's __builtin_shuffle,
// Clang's __builtin_shufflevector (the fuzz build). Mask is the index vector type GCC wants (as
// many lanes of the same width as the inputs).
#if defined(__clang__)
#define STONE_SHUFFLE(Mask, a, b, ...) __builtin_shufflevector(a, b, __VA_ARGS__)
#else
#define STONE_SHUFFLE(Mask, a, b, ...) __builtin_shuffle(a, b, Mask{__VA_ARGS__})
#endif

inline Lanes splat(float v) {
    return Lanes{} + v;
}

inline Lanes lanes_sqrt(Lanes v) {
    Lanes r{};
    for (int i = 0; i < kLanes; ++i) r[i] = std::sqrt(v[i]);  // one vector square root
    return r;
}

// The one-lane form, for terms written once for float and for Lanes.
inline float lanes_sqrt(float v) {
    return std::sqrt(v);
}

inline Lanes lanes_min(Lanes a, Lanes b) {
    return a < b ? a : b;
}

inline Lanes lanes_max(Lanes a, Lanes b) {
    return a > b ? a : b;
}

// True when any lane of the mask is set: the mask's 64-bit words folded together by halves (two
// shuffles and ors in registers, then one word out).
inline bool any_lane(LaneInts mask) {
    using Words = std::uint64_t __attribute__((vector_size(sizeof(LaneInts))));
    static_assert(kLanes == 8);
    Words w = (Words)mask;
    w |= STONE_SHUFFLE(Words, w, w, 2, 3, 0, 1);
    w |= STONE_SHUFFLE(Words, w, w, 1, 0, 3, 2);
    return w[0] != 0;
}

// The lanes whose bit is set in `bits` (bit i: lane i), as a mask.
inline LaneInts lanes_of(std::uint32_t bits) {
    LaneInts bit{};
    for (int i = 0; i < kLanes; ++i) bit[i] = 1 << i;
    return ((LaneInts{} + std::int32_t(bits)) & bit) != 0;
}

// The lanes folded into one by `pick` (lane-wise), by halves.
template <typename F>
std::int32_t fold_lanes(LaneInts v, F pick) {
    static_assert(kLanes == 8);
    v = pick(v, STONE_SHUFFLE(LaneInts, v, v, 4, 5, 6, 7, 0, 1, 2, 3));
    v = pick(v, STONE_SHUFFLE(LaneInts, v, v, 2, 3, 0, 1, 6, 7, 4, 5));
    return pick(v, STONE_SHUFFLE(LaneInts, v, v, 1, 0, 3, 2, 5, 4, 7, 6))[0];
}

// The bits of a mask's set lanes (bit i: lane i), the inverse of lanes_of: each lane's bit where
// it is set, the lanes or-ed together.
inline std::uint32_t bits_of(LaneInts mask) {
    LaneInts bit{};
    for (int i = 0; i < kLanes; ++i) bit[i] = 1 << i;
    return std::uint32_t(fold_lanes(mask & bit, [](LaneInts a, LaneInts b) { return a | b; }));
}

// Clamps to [0, 1] per lane; NaN maps to 0 (as stone::saturate). For eight lanes and four.
inline Lanes saturate(Lanes x) {
    return x > 0.0f ? (x < 1.0f ? x : splat(1.0f)) : splat(0.0f);
}
inline Floats4 saturate(Floats4 x) {
    return x > 0.0f ? (x < 1.0f ? x : Floats4{} + 1.0f) : Floats4{};
}

// Functions whose loops run over packets are built twice, for x86-64-v3 (AVX2 and FMA: fused
// multiply-adds took a sixth off the built-in scene's frame) and for baseline x86-64; the dynamic
// loader picks one for the running CPU (GCC's target_clones, an ifunc). flatten inlines every
// helper into each clone, so the helpers are built for the same target. The two builds round
// differently (a fused multiply-add rounds once), so their images may differ in the last bit of a
// few pixels; one machine always runs the same build, whatever the thread count.
// Not under the sanitizers: their runtimes start after ifunc resolvers run.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define STONE_PACKET_CLONES __attribute__((target_clones("arch=x86-64-v3", "default"), flatten))
#else
#define STONE_PACKET_CLONES
#endif

// Write Vec3Packet{} where zeros are wanted.
struct Vec3Packet {
    Lanes x;
    Lanes y;
    Lanes z;
};

inline Lanes dot(const Vec3Packet& a, const Vec3Packet& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// The Blinn-Phong highlight saturate(N.H)^power per lane, the power function chosen once per
// material and frame (FrameMaterial): whole powers (the usual Phong exponents) by squaring, others
// by pow01, fast maths by Schlick's rational; power <= 0 gives 1 (pow(x, 0)).
struct Highlight {
    bool powered = false, fast = false, whole = false;
    float power = 0.0f;

    Highlight() = default;
    Highlight(float specularPower, bool fastMath)
        : powered(specularPower > 0.0f),
          fast(fastMath),
          // std::fmin's choice (NaN gives 1e30) without its call into libm.
          power(specularPower < 1e30f ? specularPower : 1e30f) {
        whole = power >= 1.0f && power <= 1024.0f && power == std::floor(power);
    }

    Lanes of(Lanes nDotH) const;  // below the power functions
};

// Points on one material: position (world), unit normal (world) and base colour per lane.
struct SurfacePacket {
    Vec3Packet position;
    Vec3Packet normal;
    Vec3Packet baseColor;  // display values for Blinn-Phong, linear for PBR
    float specularIntensity = 0.0f;
    Highlight highlight;  // of the material's specular power (and RenderSettings::fastMath)
    Lanes metallic{};     // per lane: a metallic-roughness texture varies them
    Lanes roughness{};
};

// safe_normalize per lane, with a fallback per lane, for v whose squared length is l2 and length
// sqrt(l2) (the caller may need the length too: one square root serves both).
inline Vec3Packet normalize_lanes(const Vec3Packet& v, Lanes l2, Lanes length,
                                  const Vec3Packet& fallback) {
    const LaneInts ok = (l2 > 1e-30f) & (l2 <= 3.4028235e38f);
    const Lanes inv = 1.0f / (ok ? length : splat(1.0f));
    return {ok ? v.x * inv : fallback.x, ok ? v.y * inv : fallback.y, ok ? v.z * inv : fallback.z};
}

inline Vec3Packet normalize_lanes(const Vec3Packet& v, const Vec3Packet& fallback) {
    const Lanes l2 = dot(v, v);
    return normalize_lanes(v, l2, lanes_sqrt(l2), fallback);
}

inline void set_lane(Vec3Packet& p, int lane, glm::vec3 v) {
    p.x[lane] = v.x;
    p.y[lane] = v.y;
    p.z[lane] = v.z;
}

inline glm::vec3 get_lane(const Vec3Packet& p, int lane) {
    return {p.x[lane], p.y[lane], p.z[lane]};
}

inline Vec3Packet broadcast(glm::vec3 v) {
    return {splat(v.x), splat(v.y), splat(v.z)};
}

// An 8x8 transpose: out[j][i] = in[i][j]. Pairs of rows interleaved, then pairs of pairs, then
// halves: 24 shuffles.
inline void transpose_lanes(const Lanes (&in)[kLanes], Lanes (&out)[kLanes]) {
    static_assert(kLanes == 8);
    Lanes t[kLanes], q[kLanes];
#pragma GCC unroll 4
    for (int i = 0; i < kLanes; i += 2) {
        t[i] = STONE_SHUFFLE(LaneInts, in[i], in[i + 1], 0, 8, 1, 9, 4, 12, 5, 13);
        t[i + 1] = STONE_SHUFFLE(LaneInts, in[i], in[i + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
#pragma GCC unroll 4
    for (int i = 0; i < kLanes; i += 4)
#pragma GCC unroll 2
        for (int j = 0; j < 2; ++j) {
            q[i + 2 * j] =
                STONE_SHUFFLE(LaneInts, t[i + j], t[i + j + 2], 0, 1, 8, 9, 4, 5, 12, 13);
            q[i + 2 * j + 1] =
                STONE_SHUFFLE(LaneInts, t[i + j], t[i + j + 2], 2, 3, 10, 11, 6, 7, 14, 15);
        }
#pragma GCC unroll 4
    for (int a = 0; a < 4; ++a) {
        out[a] = STONE_SHUFFLE(LaneInts, q[a], q[a + 4], 0, 1, 2, 3, 8, 9, 10, 11);
        out[a + 4] = STONE_SHUFFLE(LaneInts, q[a], q[a + 4], 4, 5, 6, 7, 12, 13, 14, 15);
    }
}

// kLanes vec3s (x y z x y z ...) to and from a packet: three vector loads or stores and shuffles,
// instead of a lane insert or extract per float.
static_assert(sizeof(glm::vec3) == 3 * sizeof(float) && kLanes == 8);

inline Vec3Packet load_interleaved(const glm::vec3* in) {
    Lanes in0, in1, in2;  // [x0 y0 z0 x1 y1 z1 x2 y2] [z2 x3 y3 z3 x4 y4 z4 x5] [y5 ... z7]
    __builtin_memcpy(&in0, reinterpret_cast<const float*>(in), sizeof in0);
    __builtin_memcpy(&in1, reinterpret_cast<const float*>(in) + kLanes, sizeof in1);
    __builtin_memcpy(&in2, reinterpret_cast<const float*>(in) + 2 * kLanes, sizeof in2);
    // Lanes of the first two inputs (indices 8.. name the second), then the third's put in.
    const Lanes x01 = STONE_SHUFFLE(LaneInts, in0, in1, 0, 3, 6, 9, 12, 15, 0, 0);
    const Lanes y01 = STONE_SHUFFLE(LaneInts, in0, in1, 1, 4, 7, 10, 13, 0, 0, 0);
    const Lanes z01 = STONE_SHUFFLE(LaneInts, in0, in1, 2, 5, 8, 11, 14, 0, 0, 0);
    return {STONE_SHUFFLE(LaneInts, x01, in2, 0, 1, 2, 3, 4, 5, 10, 13),
            STONE_SHUFFLE(LaneInts, y01, in2, 0, 1, 2, 3, 4, 8, 11, 14),
            STONE_SHUFFLE(LaneInts, z01, in2, 0, 1, 2, 3, 4, 9, 12, 15)};
}

inline void store_interleaved(const Vec3Packet& c, glm::vec3* out) {
    // [x0 y0 z0 x1 y1 z1 x2 y2] [z2 x3 y3 z3 x4 y4 z4 x5] [y5 z5 x6 y6 z6 x7 y7 z7]: pairs of
    // inputs first (indices 8.. name the second), then the third input's lanes put in.
    const Lanes xy0 = STONE_SHUFFLE(LaneInts, c.x, c.y, 0, 8, 0, 1, 9, 0, 2, 10);
    const Lanes xz1 = STONE_SHUFFLE(LaneInts, c.x, c.z, 10, 3, 0, 11, 4, 0, 12, 5);
    const Lanes yz2 = STONE_SHUFFLE(LaneInts, c.y, c.z, 5, 13, 0, 6, 14, 0, 7, 15);
    const Lanes out0 = STONE_SHUFFLE(LaneInts, xy0, c.z, 0, 1, 8, 3, 4, 9, 6, 7);
    const Lanes out1 = STONE_SHUFFLE(LaneInts, xz1, c.y, 0, 1, 11, 3, 4, 12, 6, 7);
    const Lanes out2 = STONE_SHUFFLE(LaneInts, yz2, c.x, 0, 1, 14, 3, 4, 15, 6, 7);
    __builtin_memcpy(reinterpret_cast<float*>(out), &out0, sizeof out0);
    __builtin_memcpy(reinterpret_cast<float*>(out) + kLanes, &out1, sizeof out1);
    __builtin_memcpy(reinterpret_cast<float*>(out) + 2 * kLanes, &out2, sizeof out2);
}

// One light's terms on every lane as a shading model computed them: the pixel inspector's record
// (PixelInspection's LightTerms say what each is).
struct LightTracePacket {
    LightKind kind;
    int index;  // in FrameLights' list of that kind
    Vec3Packet travel;
    Lanes nDotL, attenuation, cone;
    Vec3Packet half;
    Lanes nDotH, highlight;
    Vec3Packet diffuse, specular;
};

// What a shading model records when given a trace: every light, also those that reach no lane
// (their terms are zero where they would have been skipped).
struct ShadeTrace {
    std::vector<LightTracePacket> lights;
    Vec3Packet toViewer;
};

// Blinn-Phong light per lane, as LightSample: colour = diffuse * baseColor + specular. With
// `trace`, also each light's terms.
void shade_blinn_phong_packet(const FrameLights& lights, const SurfacePacket& surface,
                              glm::vec3 cameraPosition, Vec3Packet& diffuse, Vec3Packet& specular,
                              ShadeTrace* trace = nullptr);

// Cook-Torrance per lane, as shade_pbr: outgoing linear radiance and the irradiance arriving.
void shade_pbr_packet(const FrameLights& lights, const SurfacePacket& surface,
                      glm::vec3 cameraPosition, Vec3Packet& color, Vec3Packet& irradiance,
                      ShadeTrace* trace = nullptr);

// x^y for x in [0, 1] and y > 0 (x outside is clamped): 2^(y log2 x), log2 by the atanh series
// on a mantissa in [sqrt(1/2), sqrt(2)) and exp2 by its Taylor series on [-1/2, 1/2], in float.
// Relative error about 1e-7 * (1 + |y log2 x|): below the rounding already in x itself (an ulp of
// x moves x^y by y * 6e-8 relative), and far below 8-bit output. Branch-free: selects per lane.
// Inline: called in per-lane loops.
inline Lanes pow01(Lanes x, float y) {
    const Lanes xc = saturate(x);
    // Denormals carry no exponent in their bits: scale them up first.
    const LaneInts tiny = xc < 1e-30f;
    const Lanes xs = tiny ? xc * 1.2676506e30f : xc;  // 2^100
    const LaneInts bits = (LaneInts)xs;
    Lanes m = (Lanes)((bits & 0x007FFFFF) | 0x3F800000);  // [1, 2)
    const LaneInts high = m > 1.41421356f;
    m = high ? m * 0.5f : m;
    const LaneInts exponentBits = (bits >> 23) - 127 - (tiny & 100) - high;  // high is -1 or 0
    const Lanes exponent = __builtin_convertvector(exponentBits, Lanes);
    const Lanes s = (m - 1.0f) / (m + 1.0f);  // |s| < 0.1716
    const Lanes s2 = s * s;
    const Lanes series =
        1.0f + s2 * (1.0f / 3 + s2 * (1.0f / 5 + s2 * (1.0f / 7 + s2 * (1.0f / 9))));
    const Lanes log2x = exponent + (2.0f * 1.44269504f) * s * series;
    // <= 0; below 2^-150 the result is 0 anyway
    const Lanes t = lanes_min(lanes_max(y * log2x, splat(-200.0f)), splat(0.0f));
    const LaneInts n = __builtin_convertvector(t - 0.5f, LaneInts);  // round to nearest (t <= 0)
    const Lanes g = (t - __builtin_convertvector(n, Lanes)) * 0.693147181f;  // |g| <= 0.347
    const Lanes e =
        1.0f +
        g * (1.0f +
             g * (1.0f / 2 +
                  g * (1.0f / 6 +
                       g * (1.0f / 24 + g * (1.0f / 120 + g * (1.0f / 720 + g * (1.0f / 5040)))))));
    // 2^n as two float factors so n down to -200 stays representable step by step.
    const LaneInts n1 = n > -126 ? n : -126;
    const LaneInts n2 = n - n1 > -126 ? n - n1 : -126;
    const Lanes f1 = (Lanes)((n1 + 127) << 23), f2 = (Lanes)((n2 + 127) << 23);
    return xc > 0.0f ? e * f1 * f2 : splat(0.0f);  // 0^y = 0
}

// x^n for x in [0, 1] (clamped) and a whole n in [1, 1024], by squaring in double: about log2 n
// multiplies instead of pow01's log and exp series and division, and closer to the exact power
// (each multiply rounds to double; one rounding to float at the end).
inline Lanes pow01_whole(Lanes x, unsigned n) {
    const Lanes xc = saturate(x);
    Doubles4 square[2] = {__builtin_convertvector(half_of(xc, 0), Doubles4),
                          __builtin_convertvector(half_of(xc, 1), Doubles4)};
    Doubles4 result[2] = {Doubles4{} + 1.0, Doubles4{} + 1.0};
    for (;;) {
        if (n & 1)
            for (int h = 0; h < 2; ++h) result[h] *= square[h];
        n >>= 1;
        if (!n) break;
        for (int h = 0; h < 2; ++h) square[h] *= square[h];
    }
    return from_halves(__builtin_convertvector(result[0], Floats4),
                       __builtin_convertvector(result[1], Floats4));
}

// One lane of pow01 (tests and scalar callers).
inline float pow01(float x, float y) {
    return pow01(splat(x), y)[0];
}

// Schlick's rational stand-in for x^n on [0, 1] ("An Inexpensive BRDF Model for Physically-based
// Rendering", 1994): x / (n - n x + x). Exact at 0 and 1, one division instead of a log and an
// exp; the lobe is wider than the true power's (the fast-maths rung). n > 0.
inline Lanes pow01_fast(Lanes x, float n) {
    const Lanes xc = saturate(x);
    return xc / (n - n * xc + xc);
}

inline Lanes Highlight::of(Lanes nDotH) const {
    return !powered ? splat(1.0f)
           : fast   ? pow01_fast(nDotH, power)
           : whole  ? pow01_whole(nDotH, unsigned(power))
                    : pow01(nDotH, power);
}

}  // namespace stone
