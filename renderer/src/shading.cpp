// Lighting terms and the Blinn-Phong and Cook-Torrance shading models (formulas in DESIGN.md).
#include "stone/shading.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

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

float distance_attenuation(float distance, float radius, Falloff falloff) {
    if (!positive_finite(radius)) return 0.0f;
    const float x = saturate(distance / radius);
    switch (falloff) {
        case Falloff::Linear:
            return 1.0f - x;
        case Falloff::Quadratic:
            return (1.0f - x) * (1.0f - x);
        case Falloff::InverseSquare: {
            const float x2 = x * x;
            const float window = saturate(1.0f - x2 * x2);
            const float d = std::fmax(distance, 0.01f);
            return window * window / (d * d);
        }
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
    return std::pow(nh, std::fmin(power, 1e30f));
}

// ---- Physically based terms ------------------------------------------------------------------

float D_GGX(float NoH, float alpha) {
    const float a = std::fmax(alpha, 0.002f);
    const float a2 = a * a;
    const float nh = saturate(NoH);
    const float f = (nh * a2 - nh) * nh + 1.0f;  // (NoH^2 (a^2 - 1) + 1), >= a^2 > 0
    return a2 / (kPi * f * f);
}

float V_SmithGGXCorrelated(float NoV, float NoL, float alpha) {
    const float nv = std::fmax(saturate(NoV), 1e-4f);
    const float nl = std::fmax(saturate(NoL), 1e-4f);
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

// ---- Shading models --------------------------------------------------------------------------

namespace {

// Direction the light travels at `position`, and the radiance arriving (attenuated, before N.L).
struct Incident {
    glm::vec3 travel;
    glm::vec3 radiance;
};

template <typename F>
void for_each_light(const FrameLights& lights, glm::vec3 position, F&& f) {
    for (const FrameDirectional& l : lights.directional) f(Incident{l.direction, l.radiance});
    for (const FramePoint& l : lights.point) {
        const glm::vec3 d = position - l.position;
        const float distance = glm::length(d);
        const float attenuation = distance_attenuation(distance, l.radius, l.falloff);
        if (attenuation <= 0.0f) continue;
        // A surface point exactly at the light has no incident direction: treat it as lit head-on
        // (the fallback makes -travel equal the normal's usual up-facing default).
        f(Incident{safe_normalize(d, glm::vec3(0.0f, -1.0f, 0.0f)), l.radiance * attenuation});
    }
    for (const FrameSpot& l : lights.spot) {
        const glm::vec3 d = position - l.position;
        const float distance = glm::length(d);
        const float attenuation = distance_attenuation(distance, l.range, l.falloff);
        if (attenuation <= 0.0f) continue;
        const glm::vec3 travel = safe_normalize(d, l.direction);
        const float cone = spot_cone(travel, l.direction, l.cosInner, l.cosOuter);
        if (cone <= 0.0f) continue;
        f(Incident{travel, l.radiance * (attenuation * cone)});
    }
}

}  // namespace

LightSample shade_blinn_phong(const FrameLights& lights, const SurfaceSample& s,
                              glm::vec3 cameraPosition) {
    const glm::vec3 toViewer = safe_normalize(cameraPosition - s.position, s.normal);
    glm::vec3 diffuse = lights.ambient;
    glm::vec3 specular(0.0f);
    for_each_light(lights, s.position, [&](const Incident& in) {
        const float ratio = lambert_ratio(in.travel, s.normal);
        if (ratio <= 0.0f) return;
        diffuse += in.radiance * ratio;
        if (s.specularIntensity > 0.0f)
            specular += in.radiance *
                        (s.specularIntensity *
                         blinn_phong_specular(s.normal, in.travel, toViewer, s.specularPower));
    });
    return {saturate(diffuse), specular};
}

glm::vec3 shade_pbr(const FrameLights& lights, const SurfaceSample& s, glm::vec3 cameraPosition,
                    glm::vec3* irradiance) {
    const glm::vec3 n = s.normal;
    // Camera on the surface: no view direction; looking along the normal is the limit that keeps
    // the BRDF finite.
    const glm::vec3 v = safe_normalize(cameraPosition - s.position, n);
    const float metallic = saturate(s.metallic);
    const float roughness = saturate(s.roughness);
    const float alpha = roughness * roughness;
    const glm::vec3 base = s.baseColor;
    const glm::vec3 diffuseColor = base * (1.0f - metallic);
    const glm::vec3 f0 = glm::vec3(0.04f) * (1.0f - metallic) + base * metallic;
    const float NoV = glm::dot(n, v);

    glm::vec3 result = lights.ambient * (diffuseColor + f0);
    glm::vec3 arriving = lights.ambient;
    for_each_light(lights, s.position, [&](const Incident& in) {
        const glm::vec3 l = -in.travel;
        const float NoL = saturate(glm::dot(n, l));
        if (NoL <= 0.0f) return;
        const glm::vec3 h = safe_normalize(l + v, n);
        const float NoH = saturate(glm::dot(n, h));
        const float VoH = saturate(glm::dot(v, h));
        const glm::vec3 fr =
            D_GGX(NoH, alpha) * V_SmithGGXCorrelated(NoV, NoL, alpha) * F_Schlick(f0, VoH);
        const glm::vec3 fd = diffuseColor * Fd_Lambert();
        // Radiance is scaled by pi so intensity 1 on a white Lambert surface reflects 1.
        result += (fd + fr) * (kPi * NoL) * in.radiance;
        arriving += in.radiance * NoL;
    });
    if (irradiance) *irradiance = arriving;
    return result;
}

}  // namespace stone
