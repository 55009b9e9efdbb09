// Vertex stage: object -> world -> clip, world normal, UV; Gouraud lighting evaluated here in
// world space and carried to the pixels as the vertex's light colour.
#include <glm/geometric.hpp>

#include "pipeline.h"
#include "stone/math.h"

namespace stone {

namespace {

// Gouraud light for vertices [first, first + count) (count <= kLanes, one material), as one
// packet: eight vertices cost about what one does.
void light_vertices(const FrameUniforms& u, const FrameMaterial& m, ClipVertex* out, int count) {
    SurfacePacket s{};  // unused lanes stay zero
    for (int i = 0; i < count; ++i) {
        const float* a = out[i].attr.data();
        set_lane(s.position, i, {a[kAttrWorldPos], a[kAttrWorldPos + 1], a[kAttrWorldPos + 2]});
        set_lane(s.normal, i, {a[kAttrNormal], a[kAttrNormal + 1], a[kAttrNormal + 2]});
    }
    set_material(s, m, u.settings);
    Vec3Packet diffuse, specular;
    shade_blinn_phong_packet(u.lights, s, u.cameraPosition, diffuse, specular);
    for (int i = 0; i < count; ++i) {
        float* a = out[i].attr.data();
        a[kAttrDiffuse] = diffuse.x[i];
        a[kAttrDiffuse + 1] = diffuse.y[i];
        a[kAttrDiffuse + 2] = diffuse.z[i];
        a[kAttrSpecular] = specular.x[i];
        a[kAttrSpecular + 1] = specular.y[i];
        a[kAttrSpecular + 2] = specular.z[i];
    }
}

}  // namespace

void run_vertex_stage(const Mesh& mesh, const FrameUniforms& u,
                      const std::vector<std::uint32_t>& vertexMaterial, std::size_t first,
                      std::size_t last, ClipVertex* out) {
    const ClipPlanes planes = clip_planes_for(u);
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
        for (int c = 0; c < 3; ++c) v.attr[kAttrDiffuse + c] = v.attr[kAttrSpecular + c] = 0.0f;
        finish_clip_vertex(u, planes, v);
    }
    if (u.shading != ShadingModel::Gouraud) return;
    // Runs of up to kLanes consecutive vertices that share a material, one packet each.
    for (std::size_t i = first; i < last;) {
        const std::uint32_t material = vertexMaterial[i];
        std::size_t end = i + 1;
        while (end < last && end - i < std::size_t(kLanes) && vertexMaterial[end] == material)
            ++end;
        light_vertices(u, u.materials[material], out + (i - first), int(end - i));
        i = end;
    }
}

}  // namespace stone
