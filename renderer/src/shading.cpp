// Lighting terms and the Blinn-Phong and Cook-Torrance shading models (formulas in DESIGN.md).
#include "stone/shading.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "shading_packet.h"
#include "stone/math.h"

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

float lambert_ratio(glm::vec3 lightTravel, glm::vec3 normal) {
    return saturate(glm::dot(-lightTravel, normal));
}

namespace {

// The falloff curves of distance_attenuation for x = saturate(d / r), r valid.
template <Falloff F>
float falloff_curve(float x, float distance) {
    if constexpr (F == Falloff::Linear) return 1.0f - x;
    if constexpr (F == Falloff::Quadratic) return (1.0f - x) * (1.0f - x);
    if constexpr (F == Falloff::InverseSquare) {
        const float x2 = x * x;
        const float window = saturate(1.0f - x2 * x2);
        const float d = distance > 0.01f ? distance : 0.01f;
        return window * window / (d * d);
    }
}

}  // namespace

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
    const float surfaceRatio = saturate(glm::dot(toSurface, coneDirection));
    const float edge = cosInner - cosOuter;
    // Equal (or nearly equal) cone angles: a hard cut instead of a division by ~0.
    if (!(edge > 1e-6f)) return surfaceRatio >= cosOuter ? 1.0f : 0.0f;
    return 1.0f - saturate((cosInner - surfaceRatio) / edge);
}

float blinn_phong_specular(glm::vec3 normal, glm::vec3 lightTravel, glm::vec3 toViewer,
                           float power) {
    const glm::vec3 h = safe_normalize(-lightTravel + toViewer, normal);
    const float nh = saturate(glm::dot(normal, h));
    if (!(power > 0.0f)) return 1.0f;
    return pow01(nh, std::fmin(power, 1e30f));
}

// ---- Physically based terms ------------------------------------------------------------------

float D_GGX(float NoH, float alpha) {
    const float a = alpha > 0.002f ? alpha : 0.002f;
    const float a2 = a * a;
    const float nh = saturate(NoH);
    const float f = (nh * a2 - nh) * nh + 1.0f;  // (NoH^2 (a^2 - 1) + 1), >= a^2 > 0
    return a2 / (kPi * f * f);
}

float V_SmithGGXCorrelated(float NoV, float NoL, float alpha) {
    const float nv = saturate(NoV) > 1e-4f ? saturate(NoV) : 1e-4f;
    const float nl = saturate(NoL) > 1e-4f ? saturate(NoL) : 1e-4f;
    const float a2 = alpha * alpha;
    const float ggxV = nl * std::sqrt(nv * nv * (1.0f - a2) + a2);
    const float ggxL = nv * std::sqrt(nl * nl * (1.0f - a2) + a2);
    return 0.5f / (ggxV + ggxL);
}

glm::vec3 F_Schlick(glm::vec3 f0, float VoH) {
    const float m = 1.0f - saturate(VoH);
    const float m2 = m * m;
    return f0 + (glm::vec3(1.0f) - f0) * (m2 * m2 * m);
}

float Fd_Lambert() {
    return 1.0f / kPi;
}

// ---- Shading models, over packets ------------------------------------------------------------
//
// Every loop runs over all kLanes lanes with selects instead of branches, so it vectorises; the
// conditions that skip a light in the formulas (behind the surface, attenuated to zero, outside
// the cone) become a zero weight. Light-wide choices (falloff, specular on/off) are hoisted out.

namespace {

// The light one source delivers to every lane: direction of travel and a weight (attenuation
// times cone; 0 = no light) that scales its radiance.
struct IncidentPacket {
    Vec3Packet travel;
    float weight[kLanes];
    glm::vec3 radiance;
};

template <Falloff F>
void attenuate_lanes(const float* distance, float radius, float* weight) {
    if (!positive_finite(radius)) {
        for (int i = 0; i < kLanes; ++i) weight[i] = 0.0f;
        return;
    }
    for (int i = 0; i < kLanes; ++i)
        weight[i] = falloff_curve<F>(saturate(distance[i] / radius), distance[i]);
}

// Distance attenuation per lane; the falloff is one per light, so the switch sits outside.
void attenuate(const float* distance, float radius, Falloff falloff, float* weight) {
    switch (falloff) {
        case Falloff::Linear:
            return attenuate_lanes<Falloff::Linear>(distance, radius, weight);
        case Falloff::Quadratic:
            return attenuate_lanes<Falloff::Quadratic>(distance, radius, weight);
        case Falloff::InverseSquare:
            return attenuate_lanes<Falloff::InverseSquare>(distance, radius, weight);
    }
}

// d = position - origin per lane, and its length.
void offsets_from(const Vec3Packet& position, glm::vec3 origin, Vec3Packet& d, float* distance) {
    for (int i = 0; i < kLanes; ++i) {
        d.x[i] = position.x[i] - origin.x;
        d.y[i] = position.y[i] - origin.y;
        d.z[i] = position.z[i] - origin.z;
        distance[i] = std::sqrt(d.x[i] * d.x[i] + d.y[i] * d.y[i] + d.z[i] * d.z[i]);
    }
}

// Unit vectors from each lane's position to the camera; the normal where the camera sits on the
// surface (no view direction: looking along the normal is the limit that keeps BRDFs finite).
void to_viewer(const SurfacePacket& s, glm::vec3 cameraPosition, Vec3Packet& v) {
    Vec3Packet toCamera;
    for (int i = 0; i < kLanes; ++i) {
        toCamera.x[i] = cameraPosition.x - s.position.x[i];
        toCamera.y[i] = cameraPosition.y - s.position.y[i];
        toCamera.z[i] = cameraPosition.z - s.position.z[i];
    }
    normalize_lanes(toCamera, s.normal, v);
}

// Half vectors normalize(-travel + v); the normal where they vanish (light straight at the viewer).
void half_vectors(const Vec3Packet& v, const Vec3Packet& travel, const Vec3Packet& n,
                  Vec3Packet& hn) {
    Vec3Packet h;
    for (int i = 0; i < kLanes; ++i) {
        h.x[i] = v.x[i] - travel.x[i];
        h.y[i] = v.y[i] - travel.y[i];
        h.z[i] = v.z[i] - travel.z[i];
    }
    normalize_lanes(h, n, hn);
}

// Calls f(IncidentPacket) for every light, in the order directional, point, spot.
template <typename F>
void for_each_light_packet(const FrameLights& lights, const Vec3Packet& position, F&& f) {
    IncidentPacket in;
    for (const FrameDirectional& l : lights.directional) {
        in.travel = broadcast(l.direction);
        for (int i = 0; i < kLanes; ++i) in.weight[i] = 1.0f;
        in.radiance = l.radiance;
        f(in);
    }
    // A surface point exactly at the light has no incident direction: treat it as lit head-on
    // (straight down, the up-facing default normal's opposite).
    const Vec3Packet down = broadcast({0.0f, -1.0f, 0.0f});
    Vec3Packet d;
    float distance[kLanes];
    for (const FramePoint& l : lights.point) {
        offsets_from(position, l.position, d, distance);
        attenuate(distance, l.radius, l.falloff, in.weight);
        normalize_lanes(d, down, in.travel);
        in.radiance = l.radiance;
        f(in);
    }
    for (const FrameSpot& l : lights.spot) {
        offsets_from(position, l.position, d, distance);
        attenuate(distance, l.range, l.falloff, in.weight);
        normalize_lanes(d, broadcast(l.direction), in.travel);
        for (int i = 0; i < kLanes; ++i)
            in.weight[i] *= spot_cone({in.travel.x[i], in.travel.y[i], in.travel.z[i]}, l.direction,
                                      l.cosInner, l.cosOuter);
        in.radiance = l.radiance;
        f(in);
    }
}

}  // namespace

STONE_PACKET_CLONES
void shade_blinn_phong_packet(const FrameLights& lights, const SurfacePacket& s,
                              glm::vec3 cameraPosition, Vec3Packet& diffuse, Vec3Packet& specular) {
    const Vec3Packet& n = s.normal;
    Vec3Packet v;
    to_viewer(s, cameraPosition, v);
    diffuse = broadcast(lights.ambient);
    specular = Vec3Packet{};
    const bool withSpecular = s.specularIntensity > 0.0f;
    const bool powered = s.specularPower > 0.0f;  // power <= 0: pow(x, 0) = 1
    const float power = std::fmin(s.specularPower, 1e30f);
    for_each_light_packet(lights, s.position, [&](const IncidentPacket& in) {
        float ratio[kLanes];
        for (int i = 0; i < kLanes; ++i) {
            const float r = saturate(
                -(in.travel.x[i] * n.x[i] + in.travel.y[i] * n.y[i] + in.travel.z[i] * n.z[i]));
            ratio[i] = (r > 0.0f) & (in.weight[i] > 0.0f) ? r : 0.0f;
            const float w = ratio[i] > 0.0f ? in.weight[i] * ratio[i] : 0.0f;
            diffuse.x[i] += in.radiance.x * w;
            diffuse.y[i] += in.radiance.y * w;
            diffuse.z[i] += in.radiance.z * w;
        }
        if (!withSpecular) return;
        Vec3Packet hn;
        half_vectors(v, in.travel, n, hn);
        float highlight[kLanes];
        if (powered && s.fastMath)
            for (int i = 0; i < kLanes; ++i)
                highlight[i] = pow01_fast(
                    saturate(n.x[i] * hn.x[i] + n.y[i] * hn.y[i] + n.z[i] * hn.z[i]), power);
        else if (powered)
            for (int i = 0; i < kLanes; ++i)
                highlight[i] =
                    pow01(saturate(n.x[i] * hn.x[i] + n.y[i] * hn.y[i] + n.z[i] * hn.z[i]), power);
        else
            for (int i = 0; i < kLanes; ++i) highlight[i] = 1.0f;
        for (int i = 0; i < kLanes; ++i) {
            const float w =
                ratio[i] > 0.0f ? in.weight[i] * (s.specularIntensity * highlight[i]) : 0.0f;
            specular.x[i] += in.radiance.x * w;
            specular.y[i] += in.radiance.y * w;
            specular.z[i] += in.radiance.z * w;
        }
    });
    for (int i = 0; i < kLanes; ++i) {
        diffuse.x[i] = saturate(diffuse.x[i]);
        diffuse.y[i] = saturate(diffuse.y[i]);
        diffuse.z[i] = saturate(diffuse.z[i]);
    }
}

STONE_PACKET_CLONES
void shade_pbr_packet(const FrameLights& lights, const SurfacePacket& s, glm::vec3 cameraPosition,
                      Vec3Packet& color, Vec3Packet& irradiance) {
    const Vec3Packet& n = s.normal;
    Vec3Packet v;
    to_viewer(s, cameraPosition, v);
    const float metallic = saturate(s.metallic);
    const float roughness = saturate(s.roughness);
    const float alpha = roughness * roughness;
    Vec3Packet diffuseColor, f0;
    float NoV[kLanes];
    for (int i = 0; i < kLanes; ++i) {
        const glm::vec3 base{s.baseColor.x[i], s.baseColor.y[i], s.baseColor.z[i]};
        const glm::vec3 dc = base * (1.0f - metallic);
        const glm::vec3 f = glm::vec3(0.04f) * (1.0f - metallic) + base * metallic;
        diffuseColor.x[i] = dc.x;
        diffuseColor.y[i] = dc.y;
        diffuseColor.z[i] = dc.z;
        f0.x[i] = f.x;
        f0.y[i] = f.y;
        f0.z[i] = f.z;
        NoV[i] = n.x[i] * v.x[i] + n.y[i] * v.y[i] + n.z[i] * v.z[i];
        color.x[i] = lights.ambient.x * (dc.x + f.x);
        color.y[i] = lights.ambient.y * (dc.y + f.y);
        color.z[i] = lights.ambient.z * (dc.z + f.z);
    }
    irradiance = broadcast(lights.ambient);
    for_each_light_packet(lights, s.position, [&](const IncidentPacket& in) {
        Vec3Packet hn;
        half_vectors(v, in.travel, n, hn);
        for (int i = 0; i < kLanes; ++i) {
            const float NoL = saturate(
                -(n.x[i] * in.travel.x[i] + n.y[i] * in.travel.y[i] + n.z[i] * in.travel.z[i]));
            const float NoH = saturate(n.x[i] * hn.x[i] + n.y[i] * hn.y[i] + n.z[i] * hn.z[i]);
            const float VoH = saturate(v.x[i] * hn.x[i] + v.y[i] * hn.y[i] + v.z[i] * hn.z[i]);
            const float specular = D_GGX(NoH, alpha) * V_SmithGGXCorrelated(NoV[i], NoL, alpha);
            const glm::vec3 fr = specular * F_Schlick({f0.x[i], f0.y[i], f0.z[i]}, VoH);
            const bool lit = (NoL > 0.0f) & (in.weight[i] > 0.0f);
            // Radiance is scaled by pi so intensity 1 on a white Lambert surface reflects 1.
            const float scale = lit ? kPi * NoL * in.weight[i] : 0.0f;
            color.x[i] += (diffuseColor.x[i] * Fd_Lambert() + fr.x) * scale * in.radiance.x;
            color.y[i] += (diffuseColor.y[i] * Fd_Lambert() + fr.y) * scale * in.radiance.y;
            color.z[i] += (diffuseColor.z[i] * Fd_Lambert() + fr.z) * scale * in.radiance.z;
            const float arriving = lit ? NoL * in.weight[i] : 0.0f;
            irradiance.x[i] += in.radiance.x * arriving;
            irradiance.y[i] += in.radiance.y * arriving;
            irradiance.z[i] += in.radiance.z * arriving;
        }
    });
}

// ---- Shading models, one surface point: a one-lane packet ----------------------------------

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
    p.specularPower = s.specularPower;
    p.metallic = s.metallic;
    p.roughness = s.roughness;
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
