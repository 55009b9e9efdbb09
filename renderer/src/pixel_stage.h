// Pixel stage: turns interpolated attributes into a colour, per shading model. Materials turn
// parameters and textures into surface values; the shading models in shading.cpp turn surface
// values into light. Internal to the renderer.
#pragma once

#include "pipeline.h"
#include "stone/math.h"
#include "stone/texture.h"

namespace stone {

struct FragmentOut {
    glm::vec3 color;
    glm::vec3 normal;
    glm::vec3 lighting;  // light arriving at the surface, without the texture
};

inline glm::vec3 attr3(const float* a, int at) {
    return {a[at], a[at + 1], a[at + 2]};
}

template <ShadingModel M>
inline FragmentOut shade_fragment(const FrameUniforms& u, const FrameMaterial& m, const float* a) {
    constexpr bool pbr = M == ShadingModel::Pbr;
    glm::vec3 base = m.baseColor;
    if (m.texture)
        base *= sample(*m.texture, {a[kAttrUv], a[kAttrUv + 1]}, u.settings.filter, u.settings.wrap,
                       pbr);
    FragmentOut out;
    if constexpr (M == ShadingModel::Flat || M == ShadingModel::Gouraud) {
        const glm::vec3 diffuse = attr3(a, kAttrDiffuse);
        const glm::vec3 specular = attr3(a, kAttrSpecular);
        out.normal = safe_normalize(attr3(a, kAttrNormal));
        out.lighting = diffuse + specular;
        out.color = diffuse * base + specular;
    } else {
        const SurfaceSample s{attr3(a, kAttrWorldPos),
                              safe_normalize(attr3(a, kAttrNormal)),
                              base,
                              m.specularIntensity,
                              m.specularPower,
                              m.metallic,
                              m.roughness};
        out.normal = s.normal;
        if constexpr (pbr) {
            out.color = shade_pbr(u.lights, s, u.cameraPosition, &out.lighting);
        } else {
            const LightSample light = shade_blinn_phong(u.lights, s, u.cameraPosition);
            out.lighting = light.diffuse + light.specular;
            out.color = light.diffuse * base + light.specular;
        }
    }
    return out;
}

}  // namespace stone
