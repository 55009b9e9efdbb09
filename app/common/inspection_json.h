// The pixel inspector's account as JSON: `stonelab-cli inspect --json` prints it and the lab's
// screenshot state holds it, with the same keys (docs/lighting.md lists them).
#pragma once

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "stone/model/lights.h"
#include "stone/pipeline/inspect.h"

namespace app {

inline nlohmann::json to_json(glm::vec3 v) {
    return {v.x, v.y, v.z};
}

inline nlohmann::json inspection_json(const stone::PixelInspection& p) {
    nlohmann::json j = {{"x", p.x},
                        {"y", p.y},
                        {"inside", p.inside},
                        {"surface", p.surface},
                        {"model", stone::to_string(p.model)},
                        {"color", {p.color[0], p.color[1], p.color[2]}},
                        {"ambient", to_json(p.ambient)},
                        {"depth", p.depth},
                        {"uv", {p.uv.x, p.uv.y}}};
    nlohmann::json lights = nlohmann::json::array();
    if (p.surface) {
        j["position"] = to_json(p.position);
        j["normal"] = to_json(p.normal);
        j["face_normal"] = to_json(p.faceNormal);
        j["back_face"] = p.backFace;
        j["to_viewer"] = to_json(p.toViewer);
        j["textured"] = p.textured;
        if (p.textured) j["texel"] = to_json(p.texel);
        j["base_color"] = to_json(p.baseColor);
        j["diffuse_sum"] = to_json(p.diffuseSum);
        j["diffuse_clamped"] = to_json(p.diffuseClamped);
        j["specular_sum"] = to_json(p.specularSum);
        j["value"] = to_json(p.value);
        j["value_display"] = to_json(p.displayValue);
        j["fragment_color"] = {p.fragmentColor[0], p.fragmentColor[1], p.fragmentColor[2]};
        for (const stone::LightTerms& l : p.lights) {
            nlohmann::json light = {
                {"type", stone::to_string(l.kind)}, {"index", l.index},
                {"to_light", to_json(l.toLight)},   {"n_dot_l", l.nDotL},
                {"attenuation", l.attenuation},     {"cone", l.cone},
                {"half", to_json(l.half)},          {"n_dot_h", l.nDotH},
                {"highlight", l.highlight},         {"diffuse", to_json(l.diffuse)},
                {"specular", to_json(l.specular)}};
            if (l.kind != stone::LightKind::Directional)
                light["falloff"] = stone::to_string(l.falloff);
            lights.push_back(light);
        }
    }
    j["lights"] = lights;
    return j;
}

}  // namespace app
