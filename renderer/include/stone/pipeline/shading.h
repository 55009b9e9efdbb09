// Lighting: the original lab's formulas (Lambert, point and spot attenuation, ambient, Blinn-Phong)
// and a physically based Cook-Torrance model. One function per physical term; the shading models
// combine them over plain light and surface structs. Every function is finite for every finite
// input; the comment on each says what it returns at its singular points.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "stone/model/lights.h"

namespace stone {

// ---- Lights resolved for one frame: enabled only, directions normalised, pulse applied -------

struct FrameDirectional {
    glm::vec3 direction;  // unit, the way the light travels
    glm::vec3 radiance;   // color * intensity
};

struct FramePoint {
    glm::vec3 position;
    glm::vec3 radiance;
    float radius;
    Falloff falloff;
};

struct FrameSpot {
    glm::vec3 position;
    glm::vec3 direction;  // unit
    glm::vec3 radiance;
    float cosInner;  // cos of the inner cone angle
    float cosOuter;  // cos of the outer cone angle (<= cosInner)
    float range;
    Falloff falloff;
};

struct FrameLights {
    std::vector<FrameDirectional> directional;
    std::vector<FramePoint> point;
    std::vector<FrameSpot> spot;
    glm::vec3 ambient{0.0f};  // color * strength
};

// Radius of a point light at `timeSeconds` (the pulse, when enabled; period <= 0 holds minRadius).
float point_radius_at(const PointLight& light, float timeSeconds);

FrameLights resolve_lights(const LightSet& lights, float timeSeconds);

// ---- The original lab's terms ----------------------------------------------------------------

// saturate(dot(-L, N)) for a light travelling along L.
float lambert_ratio(glm::vec3 lightTravel, glm::vec3 normal);

// See Falloff. Returns a value in [0, 1] for Linear and Quadratic, >= 0 for InverseSquare.
float distance_attenuation(float distance, float radius, Falloff falloff);

// Cone factor for a surface seen from the light along unit `toSurface`:
// surfaceRatio = saturate(dot(toSurface, coneDir)); hard cut (surfaceRatio >= cosOuter ? 1 : 0)
// when the cone edges coincide, else 1 - saturate((cosInner - surfaceRatio) / (cosInner -
// cosOuter)).
float spot_cone(glm::vec3 toSurface, glm::vec3 coneDirection, float cosInner, float cosOuter);

// Blinn-Phong: saturate(dot(N, H))^power with H = normalize(-L + V). H is undefined when the light
// travels straight at the viewer (-L = -V); safe_normalize then yields N, so the highlight is
// full (1) there, as its limit from either side. power <= 0 gives 1 (pow(x, 0)), huge powers give 0
// except for an exact match. The shading models' own half vector and power, run on one lane.
float blinn_phong_specular(glm::vec3 normal, glm::vec3 lightTravel, glm::vec3 toViewer,
                           float power);

// ---- Physically based terms (Karis 2013; Heitz 2014; Lagarde & de Rousiers 2014) -------------

// GGX / Trowbridge-Reitz normal distribution, alpha = roughness^2 (Walter et al. 2007, eq. 33).
// alpha is clamped to >= 0.002 so roughness 0 is a very sharp but finite lobe.
float D_GGX(float NoH, float alpha);
// Height-correlated Smith visibility G2 / (4 NoL NoV) (Heitz 2014, eq. 99; Lagarde 2014). NoV and
// NoL are clamped to >= 1e-4 so grazing view and light stay finite.
float V_SmithGGXCorrelated(float NoV, float NoL, float alpha);
// Schlick's Fresnel approximation (Schlick 1994).
glm::vec3 F_Schlick(glm::vec3 f0, float VoH);
// Lambertian diffuse BRDF, 1 / pi (multiplied by the diffuse colour by the caller).
float Fd_Lambert();

// ---- Surfaces and the shading models ---------------------------------------------------------

struct SurfaceSample {
    glm::vec3 position;   // world space
    glm::vec3 normal;     // world space, unit
    glm::vec3 baseColor;  // display values for Blinn-Phong, linear for PBR
    float specularIntensity;
    float specularPower;
    float metallic;
    float roughness;
};

// Light reaching a Blinn-Phong surface: the result colour is diffuse * baseColor + specular.
// diffuse = saturate(ambient + sum of ratio * attenuation * radiance) per channel (the original
// lab's saturate(ratio + ambient) generalised to several coloured lights); specular is added
// only where the light is in front of the surface.
struct LightSample {
    glm::vec3 diffuse{0.0f};
    glm::vec3 specular{0.0f};
};

LightSample shade_blinn_phong(const FrameLights& lights, const SurfaceSample& surface,
                              glm::vec3 cameraPosition);

// Cook-Torrance (GGX, height-correlated Smith, Schlick) plus Lambert diffuse, metallic/roughness,
// all in linear light. Light "radiance" is scaled so a white Lambert surface facing a light of
// intensity 1 reflects 1, as in the Blinn-Phong models. Returns outgoing linear radiance;
// `irradiance` (may be null) receives the light arriving at the surface (the lighting view).
glm::vec3 shade_pbr(const FrameLights& lights, const SurfaceSample& surface,
                    glm::vec3 cameraPosition, glm::vec3* irradiance = nullptr);

}  // namespace stone
