// Lighting terms and the Blinn-Phong and Cook-Torrance shading models (formulas in DESIGN.md).
#include "stone/pipeline/shading.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "shading_packet.h"
#include "stone/model/math.h"

namespace stone {

namespace {

constexpr float kPi = 3.14159265358979f;

bool positive_finite(float x) {
    return x > 0.0f && std::isfinite(x);
}

}  // namespace

// ---- Lights for one frame --------------------------------------------------------------------

float point_radius_at(const PointLight& light, float timeSeconds) {
    const RadiusPulse& p = light.pulse;
    if (!p.enabled) return light.radius;
    if (!positive_finite(p.periodSeconds) || !std::isfinite(timeSeconds)) return p.minRadius;
    const float phase = std::fmod(timeSeconds, p.periodSeconds) / p.periodSeconds;
    return p.minRadius + (p.maxRadius - p.minRadius) * (0.5f - 0.5f * std::cos(2.0f * kPi * phase));
}

FrameLights resolve_lights(const LightSet& lights, float timeSeconds) {
    FrameLights frame;
    // A light pointing nowhere (zero direction) points straight down rather than producing NaN.
    const glm::vec3 down(0.0f, -1.0f, 0.0f);
    for (const DirectionalLight& l : lights.directional)
        if (l.enabled)
            frame.directional.push_back({safe_normalize(l.direction, down), l.color * l.intensity});
    for (const PointLight& l : lights.point)
        if (l.enabled)
            frame.point.push_back(
                {l.position, l.color * l.intensity, point_radius_at(l, timeSeconds), l.falloff});
    for (const SpotLight& l : lights.spot) {
        if (!l.enabled) continue;
        // Angles are clamped to [0, 180] degrees; an outer angle inside the inner one is raised to
        // it.
        const float inner = glm::radians(std::fmin(std::fmax(l.innerAngleDegrees, 0.0f), 180.0f));
        const float outer =
            std::fmax(inner, glm::radians(std::fmin(std::fmax(l.outerAngleDegrees, 0.0f), 180.0f)));
        frame.spot.push_back({l.position, safe_normalize(l.direction, down), l.color * l.intensity,
                              std::cos(inner), std::cos(outer), l.range, l.falloff});
    }
    frame.ambient = lights.ambient.color * lights.ambient.strength;
    return frame;
}

// ---- The original lab's terms ----------------------------------------------------------------
//
// Each term is written once, for T = float (the scalar functions in shading.h) and T = Lanes (the
// packets below): arithmetic and ?: read the same for both.

namespace {

template <typename T>
T constant(float v) {
    return T{} + v;
}

// The falloff curves of distance_attenuation for x = saturate(d / r), r valid.
template <Falloff F, typename T>
T falloff_curve(T x, T distance) {
    if constexpr (F == Falloff::Linear) return 1.0f - x;
    if constexpr (F == Falloff::Quadratic) return (1.0f - x) * (1.0f - x);
    if constexpr (F == Falloff::InverseSquare) {
        const T x2 = x * x;
        const T window = saturate(1.0f - x2 * x2);
        const T d = distance > 0.01f ? distance : constant<T>(0.01f);
        return window * window / (d * d);
    }
}

// spot_cone for surfaceRatio = saturate(dot(toSurface, coneDirection)).
template <typename T>
T cone_weight(T surfaceRatio, float cosInner, float cosOuter) {
    const float edge = cosInner - cosOuter;
    // Equal (or nearly equal) cone angles: a hard cut instead of a division by ~0.
    if (!(edge > 1e-6f)) return surfaceRatio >= cosOuter ? constant<T>(1.0f) : constant<T>(0.0f);
    return 1.0f - saturate((cosInner - surfaceRatio) / edge);
}

template <typename T, typename A>
T d_ggx(T NoH, A alpha) {
    const A a = alpha > 0.002f ? alpha : constant<A>(0.002f);
    const A a2 = a * a;
    const T nh = saturate(NoH);
    const T f = (nh * a2 - nh) * nh + 1.0f;  // (NoH^2 (a^2 - 1) + 1), >= a^2 > 0
    return a2 / (kPi * f * f);
}

template <typename T, typename A>
T v_smith_ggx_correlated(T NoV, T NoL, A alpha) {
    const T nv = saturate(NoV) > 1e-4f ? saturate(NoV) : constant<T>(1e-4f);
    const T nl = saturate(NoL) > 1e-4f ? saturate(NoL) : constant<T>(1e-4f);
    const A a2 = alpha * alpha;
    const T ggxV = nl * lanes_sqrt(nv * nv * (1.0f - a2) + a2);
    const T ggxL = nv * lanes_sqrt(nl * nl * (1.0f - a2) + a2);
    return 0.5f / (ggxV + ggxL);
}

// Schlick's (1 - VoH)^5: F = f0 + (1 - f0) * weight.
template <typename T>
T schlick_weight(T VoH) {
    const T m = 1.0f - saturate(VoH);
    const T m2 = m * m;
    return m2 * m2 * m;
}

}  // namespace

float lambert_ratio(glm::vec3 lightTravel, glm::vec3 normal) {
    return saturate(glm::dot(-lightTravel, normal));
}

float distance_attenuation(float distance, float radius, Falloff falloff) {
    if (!positive_finite(radius)) return 0.0f;
    const float x = saturate(distance / radius);
    switch (falloff) {
        case Falloff::Linear:
            return falloff_curve<Falloff::Linear>(x, distance);
        case Falloff::Quadratic:
            return falloff_curve<Falloff::Quadratic>(x, distance);
        case Falloff::InverseSquare:
            return falloff_curve<Falloff::InverseSquare>(x, distance);
    }
    return 0.0f;
}

float spot_cone(glm::vec3 toSurface, glm::vec3 coneDirection, float cosInner, float cosOuter) {
    return cone_weight(saturate(glm::dot(toSurface, coneDirection)), cosInner, cosOuter);
}

// ---- Physically based terms ------------------------------------------------------------------

float D_GGX(float NoH, float alpha) {
    return d_ggx(NoH, alpha);
}

float V_SmithGGXCorrelated(float NoV, float NoL, float alpha) {
    return v_smith_ggx_correlated(NoV, NoL, alpha);
}

glm::vec3 F_Schlick(glm::vec3 f0, float VoH) {
    return f0 + (glm::vec3(1.0f) - f0) * schlick_weight(VoH);
}

float Fd_Lambert() {
    return 1.0f / kPi;
}

// ---- Shading models, over packets ------------------------------------------------------------
//
// Lane-wise arithmetic with selects instead of branches; the conditions that skip a light in the
// formulas (behind the surface, attenuated to zero, outside the cone) become a zero weight.
// Light-wide choices (falloff, specular on/off) are hoisted out.

namespace {

// The light one source delivers to every lane: direction of travel and a weight (attenuation
// times cone; 0 = no light) that scales its radiance; which light it is, for traces.
struct IncidentPacket {
    Vec3Packet travel;
    Lanes weight;
    glm::vec3 radiance;
    LightKind kind;
    int index;
    Lanes attenuation, cone;
};

// Distance attenuation per lane; the falloff is one per light, so the switch sits outside.
Lanes attenuate(Lanes distance, float radius, Falloff falloff) {
    if (!positive_finite(radius)) return Lanes{};
    const Lanes x = saturate(distance / radius);
    switch (falloff) {
        case Falloff::Linear:
            return falloff_curve<Falloff::Linear>(x, distance);
        case Falloff::Quadratic:
            return falloff_curve<Falloff::Quadratic>(x, distance);
        case Falloff::InverseSquare:
            return falloff_curve<Falloff::InverseSquare>(x, distance);
    }
    return Lanes{};
}

Vec3Packet offsets_from(const Vec3Packet& position, glm::vec3 origin) {
    return {position.x - origin.x, position.y - origin.y, position.z - origin.z};
}

// Unit vectors from each lane's position to the camera; the normal where the camera sits on the
// surface (no view direction: looking along the normal is the limit that keeps BRDFs finite).
Vec3Packet to_viewer(const SurfacePacket& s, glm::vec3 cameraPosition) {
    const Vec3Packet toCamera{cameraPosition.x - s.position.x, cameraPosition.y - s.position.y,
                              cameraPosition.z - s.position.z};
    return normalize_lanes(toCamera, s.normal);
}

// Half vectors normalize(-travel + v); the normal where they vanish (light straight at the viewer).
Vec3Packet half_vectors(const Vec3Packet& v, const Vec3Packet& travel, const Vec3Packet& n) {
    return normalize_lanes({v.x - travel.x, v.y - travel.y, v.z - travel.z}, n);
}

// True when some lane's squared distance d2 may be inside `radius`: beyond it by a margin far
// above the rounding of sqrt and d / r, every lane's attenuation is 0 (NaN, infinite or huge radii
// answer true or false as attenuate then gives 0 anyway), and the light is skipped before its
// square roots and divisions.
bool may_reach(Lanes d2, float radius) {
    return any_lane(d2 < radius * radius * 1.0001f);
}

// Calls f(IncidentPacket) for every light, in the order directional, point, spot; unless `all`
// (a trace, which lists every light), a point or spot light that reaches no lane (weight 0 on all
// of them, beyond its radius or outside its cone) is skipped: its terms would all be zero.
template <typename F>
void for_each_light_packet(const FrameLights& lights, const Vec3Packet& position, bool all, F&& f) {
    IncidentPacket in;
    in.kind = LightKind::Directional;
    in.index = 0;
    for (const FrameDirectional& l : lights.directional) {
        in.travel = broadcast(l.direction);
        in.weight = in.attenuation = in.cone = splat(1.0f);
        in.radiance = l.radiance;
        f(in);
        ++in.index;
    }
    // A surface point exactly at the light has no incident direction: treat it as lit head-on
    // (straight down, the up-facing default normal's opposite).
    const Vec3Packet down = broadcast({0.0f, -1.0f, 0.0f});
    in.kind = LightKind::Point;
    in.index = -1;
    in.cone = splat(1.0f);
    for (const FramePoint& l : lights.point) {
        ++in.index;
        const Vec3Packet d = offsets_from(position, l.position);
        const Lanes d2 = dot(d, d);
        if (!all && !may_reach(d2, l.radius)) continue;
        const Lanes distance = lanes_sqrt(d2);
        in.weight = in.attenuation = attenuate(distance, l.radius, l.falloff);
        if (!all && !any_lane(in.weight > 0.0f)) continue;
        in.travel = normalize_lanes(d, d2, distance, down);
        in.radiance = l.radiance;
        f(in);
    }
    in.kind = LightKind::Spot;
    in.index = -1;
    for (const FrameSpot& l : lights.spot) {
        ++in.index;
        const Vec3Packet d = offsets_from(position, l.position);
        const Lanes d2 = dot(d, d);
        if (!all && !may_reach(d2, l.range)) continue;
        const Lanes distance = lanes_sqrt(d2);
        const Vec3Packet direction = broadcast(l.direction);
        in.travel = normalize_lanes(d, d2, distance, direction);
        in.attenuation = attenuate(distance, l.range, l.falloff);
        in.cone = cone_weight(saturate(dot(in.travel, direction)), l.cosInner, l.cosOuter);
        in.weight = in.attenuation * in.cone;
        if (!all && !any_lane(in.weight > 0.0f)) continue;
        in.radiance = l.radiance;
        f(in);
    }
}

Vec3Packet scaled(glm::vec3 radiance, Lanes w) {
    return {radiance.x * w, radiance.y * w, radiance.z * w};
}

// The trace's record of one light (kept out of the shading loops: only traces call it). Vectors
// by reference: the x86-64-v3 clones and this baseline function pass them by value differently.
[[gnu::noinline, gnu::cold]] void record_light(ShadeTrace& trace, const IncidentPacket& in,
                                               const Lanes& nDotL, const Vec3Packet& half,
                                               const Lanes& nDotH, const Lanes& highlight,
                                               const Vec3Packet& diffuse,
                                               const Vec3Packet& specular) {
    trace.lights.push_back({in.kind, in.index, in.travel, nDotL, in.attenuation, in.cone, half,
                            nDotH, highlight, diffuse, specular});
}

// The shading models' lanes, with a trace (Traced) or without: the untraced build, which every
// frame runs, has no trace test in its loops.
template <bool Traced>
void blinn_phong_lanes(const FrameLights& lights, const SurfacePacket& s, glm::vec3 cameraPosition,
                       Vec3Packet& diffuse, Vec3Packet& specular, ShadeTrace* trace) {
    const Vec3Packet n = s.normal;
    const Vec3Packet v = to_viewer(s, cameraPosition);
    Vec3Packet dif = broadcast(lights.ambient), spec{};
    const bool withSpecular = s.specularIntensity > 0.0f;
    const Highlight& highlightOf = s.highlight;
    if (Traced) trace->toViewer = v;
    for_each_light_packet(lights, s.position, Traced, [&](const IncidentPacket& in) {
        const Lanes r = saturate(-dot(in.travel, n));
        const LaneInts lit = (r > 0.0f) & (in.weight > 0.0f);
        const Lanes w = lit ? in.weight * r : splat(0.0f);
        dif.x += in.radiance.x * w;
        dif.y += in.radiance.y * w;
        dif.z += in.radiance.z * w;
        // No lane lit: no highlight either (a trace still wants the half vector's terms).
        if (!Traced && (!withSpecular || !any_lane(lit))) return;
        const Vec3Packet h = half_vectors(v, in.travel, n);
        const Lanes nh = saturate(dot(n, h));
        const Lanes highlight = highlightOf.of(nh);
        const Lanes ws = lit ? in.weight * (s.specularIntensity * highlight) : splat(0.0f);
        if (withSpecular) {
            spec.x += in.radiance.x * ws;
            spec.y += in.radiance.y * ws;
            spec.z += in.radiance.z * ws;
        }
        if (Traced)
            record_light(*trace, in, r, h, nh, highlight, scaled(in.radiance, w),
                         withSpecular ? scaled(in.radiance, ws) : Vec3Packet{});
    });
    diffuse = {saturate(dif.x), saturate(dif.y), saturate(dif.z)};
    specular = spec;
}

template <bool Traced>
void pbr_lanes(const FrameLights& lights, const SurfacePacket& s, glm::vec3 cameraPosition,
               Vec3Packet& color, Vec3Packet& irradiance, ShadeTrace* trace) {
    const Vec3Packet n = s.normal;
    const Vec3Packet v = to_viewer(s, cameraPosition);
    const Lanes metallic = saturate(s.metallic);
    const Lanes roughness = saturate(s.roughness);
    const Lanes alpha = roughness * roughness;
    const Vec3Packet& base = s.baseColor;
    const Vec3Packet diffuseColor{base.x * (1.0f - metallic), base.y * (1.0f - metallic),
                                  base.z * (1.0f - metallic)};
    const Lanes dielectric = 0.04f * (1.0f - metallic);
    const Vec3Packet f0{dielectric + base.x * metallic, dielectric + base.y * metallic,
                        dielectric + base.z * metallic};
    const Lanes NoV = dot(n, v);
    Vec3Packet out{lights.ambient.x * (diffuseColor.x + f0.x),
                   lights.ambient.y * (diffuseColor.y + f0.y),
                   lights.ambient.z * (diffuseColor.z + f0.z)};
    Vec3Packet arriving = broadcast(lights.ambient);
    if (Traced) trace->toViewer = v;
    for_each_light_packet(lights, s.position, Traced, [&](const IncidentPacket& in) {
        const Lanes NoL = saturate(-dot(n, in.travel));
        const LaneInts lit = (NoL > 0.0f) & (in.weight > 0.0f);
        if (!Traced && !any_lane(lit)) return;  // every term below would be zero
        const Vec3Packet hn = half_vectors(v, in.travel, n);
        const Lanes NoH = saturate(dot(n, hn));
        const Lanes VoH = saturate(dot(v, hn));
        const Lanes specular = d_ggx(NoH, alpha) * v_smith_ggx_correlated(NoV, NoL, alpha);
        const Lanes fresnel = schlick_weight(VoH);
        // Radiance is scaled by pi so intensity 1 on a white Lambert surface reflects 1.
        const Lanes scale = lit ? kPi * NoL * in.weight : splat(0.0f);
        // A channel's diffuse and specular reflectance, then its outgoing radiance.
        const auto diffusePart = [&](Lanes diffuseC) { return diffuseC * Fd_Lambert(); };
        const auto specularPart = [&](Lanes f0C) {
            return specular * (f0C + (1.0f - f0C) * fresnel);
        };
        const auto channel = [&](Lanes diffuseC, Lanes f0C, float radiance) {
            return (diffusePart(diffuseC) + specularPart(f0C)) * scale * radiance;
        };
        out.x += channel(diffuseColor.x, f0.x, in.radiance.x);
        out.y += channel(diffuseColor.y, f0.y, in.radiance.y);
        out.z += channel(diffuseColor.z, f0.z, in.radiance.z);
        if (Traced) {  // each lobe's share of the light's radiance
            const auto lobe = [&](const auto& part, const Vec3Packet& c) {
                return Vec3Packet{part(c.x) * scale * in.radiance.x,
                                  part(c.y) * scale * in.radiance.y,
                                  part(c.z) * scale * in.radiance.z};
            };
            record_light(*trace, in, NoL, hn, NoH, specular, lobe(diffusePart, diffuseColor),
                         lobe(specularPart, f0));
        }
        const Lanes incoming = lit ? NoL * in.weight : splat(0.0f);
        arriving.x += in.radiance.x * incoming;
        arriving.y += in.radiance.y * incoming;
        arriving.z += in.radiance.z * incoming;
    });
    color = out;
    irradiance = arriving;
}

}  // namespace

STONE_PACKET_CLONES
void shade_blinn_phong_packet(const FrameLights& lights, const SurfacePacket& s,
                              glm::vec3 cameraPosition, Vec3Packet& diffuse, Vec3Packet& specular,
                              ShadeTrace* trace) {
    if (trace)
        blinn_phong_lanes<true>(lights, s, cameraPosition, diffuse, specular, trace);
    else
        blinn_phong_lanes<false>(lights, s, cameraPosition, diffuse, specular, nullptr);
}

STONE_PACKET_CLONES
void shade_pbr_packet(const FrameLights& lights, const SurfacePacket& s, glm::vec3 cameraPosition,
                      Vec3Packet& color, Vec3Packet& irradiance, ShadeTrace* trace) {
    if (trace)
        pbr_lanes<true>(lights, s, cameraPosition, color, irradiance, trace);
    else
        pbr_lanes<false>(lights, s, cameraPosition, color, irradiance, nullptr);
}

// ---- Shading models, one surface point: a one-lane packet ----------------------------------

float blinn_phong_specular(glm::vec3 normal, glm::vec3 lightTravel, glm::vec3 toViewer,
                           float power) {
    // The shading models' own half vector and highlight, on one lane.
    const Vec3Packet n = broadcast(normal);
    const Lanes nh = saturate(dot(n, half_vectors(broadcast(toViewer), broadcast(lightTravel), n)));
    return Highlight(power, false).of(nh)[0];
}

namespace {

SurfacePacket one_lane(const SurfaceSample& s) {
    SurfacePacket p{};  // the unused lanes hold zeros
    p.position.x[0] = s.position.x;
    p.position.y[0] = s.position.y;
    p.position.z[0] = s.position.z;
    p.normal.x[0] = s.normal.x;
    p.normal.y[0] = s.normal.y;
    p.normal.z[0] = s.normal.z;
    p.baseColor.x[0] = s.baseColor.x;
    p.baseColor.y[0] = s.baseColor.y;
    p.baseColor.z[0] = s.baseColor.z;
    p.specularIntensity = s.specularIntensity;
    p.highlight = Highlight(s.specularPower, false);
    p.metallic[0] = s.metallic;
    p.roughness[0] = s.roughness;
    return p;
}

glm::vec3 lane0(const Vec3Packet& p) {
    return {p.x[0], p.y[0], p.z[0]};
}

}  // namespace

LightSample shade_blinn_phong(const FrameLights& lights, const SurfaceSample& s,
                              glm::vec3 cameraPosition) {
    Vec3Packet diffuse, specular;
    shade_blinn_phong_packet(lights, one_lane(s), cameraPosition, diffuse, specular);
    return {lane0(diffuse), lane0(specular)};
}

glm::vec3 shade_pbr(const FrameLights& lights, const SurfaceSample& s, glm::vec3 cameraPosition,
                    glm::vec3* irradiance) {
    Vec3Packet color, arriving;
    shade_pbr_packet(lights, one_lane(s), cameraPosition, color, arriving);
    if (irradiance) *irradiance = lane0(arriving);
    return lane0(color);
}

}  // namespace stone
