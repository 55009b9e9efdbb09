#include "point_sprites.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <memory>

namespace stone {

Mesh point_sprites(const Scene& scene, const RenderSettings& settings) {
    const Mesh& mesh = *scene.mesh;
    const glm::mat4& world = scene.worldFromObject;
    const glm::mat3 normalFromObject = glm::transpose(glm::inverse(glm::mat3(world)));
    Mesh out;
    out.materials = mesh.materials;
    out.normalsFromFile = mesh.normalsFromFile;
    out.uvsFromFile = mesh.uvsFromFile;
    // The triangles as they are, moved to world space.
    out.positions.reserve(mesh.positions.size() + 4 * mesh.points.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        out.positions.push_back(glm::vec3(world * glm::vec4(mesh.positions[i], 1.0f)));
        const glm::vec3 n = normalFromObject * mesh.normals[i];
        const float len = glm::length(n);
        out.normals.push_back(len > 0.0f ? n / len : glm::vec3(0.0f));
        out.uvs.push_back(mesh.uvs[i]);
    }
    out.indices = mesh.indices;
    out.groups = mesh.groups;

    // The camera's axes, and the world size of one output pixel per unit of depth.
    const glm::mat4 view = view_from_world(scene.camera);
    const glm::vec3 right(view[0][0], view[1][0], view[2][0]);
    const glm::vec3 up(view[0][1], view[1][1], view[2][1]);
    const glm::vec3 back(view[0][2], view[1][2], view[2][2]);
    const float pixelPerDepth =
        2.0f * std::tan(glm::radians(scene.camera.fovYDegrees) * 0.5f) / float(settings.height);
    const float half = 0.5f * settings.pointSize * pixelPerDepth;
    const std::uint32_t firstTriangle = std::uint32_t(out.triangle_count());
    for (const std::uint32_t p : mesh.points) {
        const glm::vec3 centre = out.positions[p];
        const float depth = glm::dot(scene.camera.eye - centre, back);
        if (!(depth > scene.camera.nearPlane)) continue;
        const glm::vec3 n = out.normals[p];
        const glm::vec3 normal = n == glm::vec3(0.0f) ? back : n;
        const glm::vec3 r = right * (half * depth), u = up * (half * depth);
        const std::uint32_t base = std::uint32_t(out.positions.size());
        // Counter-clockwise as seen from the camera.
        for (const glm::vec3& corner :
             {centre - r - u, centre + r - u, centre + r + u, centre - r + u}) {
            out.positions.push_back(corner);
            out.normals.push_back(normal);
            out.uvs.push_back(mesh.uvs[p]);
        }
        out.indices.insert(out.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    const std::uint32_t squares = std::uint32_t(out.triangle_count()) - firstTriangle;
    if (squares > 0) out.groups.push_back({firstTriangle, squares, 0});
    return out;
}

const Scene& with_point_sprites(const Scene& scene, const RenderSettings& settings,
                                Scene& storage) {
    if (!scene.mesh || scene.mesh->points.empty()) return scene;
    storage = scene;
    storage.mesh = std::make_shared<const Mesh>(point_sprites(scene, settings));
    storage.worldFromObject = glm::mat4(1.0f);
    return storage;
}

}  // namespace stone
