// Vertex stage: object -> world -> clip, world normal, UV; Gouraud lighting evaluated here in
// world space and carried to the pixels as the vertex's light colour.
#include <glm/geometric.hpp>

#include "pipeline.h"
#include "stone/math.h"

namespace stone {

void run_vertex_stage(const Mesh& mesh, const FrameUniforms& u,
                      const std::vector<std::uint32_t>& vertexMaterial, std::size_t first,
                      std::size_t last, ClipVertex* out) {
    const bool gouraud = u.shading == ShadingModel::Gouraud;
    for (std::size_t i = first; i < last; ++i) {
        const glm::vec3 worldPos =
            glm::vec3(u.worldFromObject * glm::vec4(mesh.positions[i], 1.0f));
        const glm::vec3 worldNormal = safe_normalize(u.worldNormalFromObject * mesh.normals[i]);
        ClipVertex& v = out[i - first];
        v.clip = u.clipFromWorld * glm::vec4(worldPos, 1.0f);
        v.attr[kAttrWorldPos + 0] = worldPos.x;
        v.attr[kAttrWorldPos + 1] = worldPos.y;
        v.attr[kAttrWorldPos + 2] = worldPos.z;
        v.attr[kAttrNormal + 0] = worldNormal.x;
        v.attr[kAttrNormal + 1] = worldNormal.y;
        v.attr[kAttrNormal + 2] = worldNormal.z;
        v.attr[kAttrUv + 0] = mesh.uvs[i].x;
        v.attr[kAttrUv + 1] = mesh.uvs[i].y;
        LightSample light;
        if (gouraud) {
            const FrameMaterial& m = u.materials[vertexMaterial[i]];
            light = shade_blinn_phong(u.lights,
                                      {worldPos, worldNormal, m.baseColor, m.specularIntensity,
                                       m.specularPower, m.metallic, m.roughness},
                                      u.cameraPosition);
        }
        for (int c = 0; c < 3; ++c) {
            v.attr[kAttrDiffuse + c] = light.diffuse[c];
            v.attr[kAttrSpecular + c] = light.specular[c];
        }
    }
}

}  // namespace stone
