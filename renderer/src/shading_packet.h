// The shading models over packets of kLanes surface points in structure-of-arrays form, so the
// compiler vectorises every per-light loop (shading.cpp builds them for x86-64-v3 and for
// baseline x86-64 and picks one at load time). The scalar shade_blinn_phong / shade_pbr in shading.h run a
// one-lane packet: there is one implementation of each model. Internal to the renderer.
#pragma once

#include <cmath>
#include <cstdint>

#include "stone/shading.h"

namespace stone {

constexpr int kLanes = 8;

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

// No member initialisers: packets are built lane by lane in the hot loops; write Vec3Packet{}
// where zeros are wanted.
struct Vec3Packet {
    float x[kLanes];
    float y[kLanes];
    float z[kLanes];
};

// Points on one material: position (world), unit normal (world) and base colour per lane.
struct SurfacePacket {
    Vec3Packet position;
    Vec3Packet normal;
    Vec3Packet baseColor;  // display values for Blinn-Phong, linear for PBR
    float specularIntensity = 0.0f;
    float specularPower = 0.0f;
    float metallic = 0.0f;
    float roughness = 0.0f;
    bool fastMath = false;  // RenderSettings::fastMath
};

// safe_normalize per lane, with a fallback per lane.
inline void normalize_lanes(const Vec3Packet& v, const Vec3Packet& fallback, Vec3Packet& out) {
    for (int i = 0; i < kLanes; ++i) {
        const float l2 = v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i];
        const bool ok = (l2 > 1e-30f) & (l2 <= 3.4028235e38f);  // & not &&: no branch
        const float inv = 1.0f / std::sqrt(ok ? l2 : 1.0f);
        out.x[i] = ok ? v.x[i] * inv : fallback.x[i];
        out.y[i] = ok ? v.y[i] * inv : fallback.y[i];
        out.z[i] = ok ? v.z[i] * inv : fallback.z[i];
    }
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
    Vec3Packet p;
    for (int i = 0; i < kLanes; ++i) {
        p.x[i] = v.x;
        p.y[i] = v.y;
        p.z[i] = v.z;
    }
    return p;
}

// Blinn-Phong light per lane, as LightSample: colour = diffuse * baseColor + specular.
void shade_blinn_phong_packet(const FrameLights& lights, const SurfacePacket& surface,
                              glm::vec3 cameraPosition, Vec3Packet& diffuse, Vec3Packet& specular);

// Cook-Torrance per lane, as shade_pbr: outgoing linear radiance and the irradiance arriving.
void shade_pbr_packet(const FrameLights& lights, const SurfacePacket& surface,
                      glm::vec3 cameraPosition, Vec3Packet& color, Vec3Packet& irradiance);

// x^y for x in [0, 1] and y > 0 (x outside is clamped): 2^(y log2 x), log2 by the atanh series
// on a mantissa in [sqrt(1/2), sqrt(2)) and exp2 by its Taylor series on [-1/2, 1/2], in float.
// Relative error about 1e-7 * (1 + |y log2 x|): below the rounding already in x itself (an ulp of
// x moves x^y by y * 6e-8 relative), and far below 8-bit output. Branch-free for the vectoriser.
// Inline: called in per-lane loops.
inline float pow01(float x, float y) {
    const float xc = x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
    // Denormals carry no exponent in their bits: scale them up first.
    const bool tiny = xc < 1e-30f;
    const float xs = tiny ? xc * 1.2676506e30f : xc;  // 2^100
    std::uint32_t bits;
    __builtin_memcpy(&bits, &xs, 4);
    const std::uint32_t mantissaBits = (bits & 0x007FFFFFu) | 0x3F800000u;
    float m;
    __builtin_memcpy(&m, &mantissaBits, 4);  // [1, 2)
    const bool high = m > 1.41421356f;
    m = high ? m * 0.5f : m;
    const float exponent = float(int(bits >> 23) - 127 - (tiny ? 100 : 0) + (high ? 1 : 0));
    const float s = (m - 1.0f) / (m + 1.0f);  // |s| < 0.1716
    const float s2 = s * s;
    const float series =
        1.0f + s2 * (1.0f / 3 + s2 * (1.0f / 5 + s2 * (1.0f / 7 + s2 * (1.0f / 9))));
    const float log2x = exponent + (2.0f * 1.44269504f) * s * series;
    float t = y * log2x;            // <= 0
    t = t > -200.0f ? t : -200.0f;  // below 2^-150 the result is 0 anyway
    t = t < 0.0f ? t : 0.0f;
    const int n = int(t - 0.5f);                    // round to nearest (t <= 0)
    const float g = (t - float(n)) * 0.693147181f;  // |g| <= 0.347
    const float e =
        1.0f +
        g * (1.0f +
             g * (1.0f / 2 +
                  g * (1.0f / 6 +
                       g * (1.0f / 24 + g * (1.0f / 120 + g * (1.0f / 720 + g * (1.0f / 5040)))))));
    // 2^n as two float factors so n down to -200 stays representable step by step.
    const int n1 = n > -126 ? n : -126;
    const int n2 = n - n1 > -126 ? n - n1 : -126;
    const std::uint32_t b1 = std::uint32_t(n1 + 127) << 23, b2 = std::uint32_t(n2 + 127) << 23;
    float f1, f2;
    __builtin_memcpy(&f1, &b1, 4);
    __builtin_memcpy(&f2, &b2, 4);
    return e * f1 * f2 * float(xc > 0.0f);  // 0^y = 0 (a product: a select blocks vectorising)
}

// Schlick's rational stand-in for x^n on [0, 1] ("An Inexpensive BRDF Model for Physically-based
// Rendering", 1994): x / (n - n x + x). Exact at 0 and 1, one division instead of a log and an
// exp; the lobe is wider than the true power's (the fast-maths rung). n > 0.
inline float pow01_fast(float x, float n) {
    const float xc = x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
    return xc / (n - n * xc + xc);
}

}  // namespace stone
