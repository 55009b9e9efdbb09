// Polygons (index lists into a position array) -> the renderer's Mesh, shared by the PLY/STL and
// OFF readers: faces on non-finite vertices are dropped, polygons are triangulated by ear
// clipping, zero-area triangles are dropped, normals are computed; every drop is counted.
#include <cmath>

#include "mesh_loading.h"
#include "stone/model/error.h"

namespace stone {

void build_mesh_from_polygons(const std::vector<glm::vec3>& positions,
                              const std::vector<std::vector<std::uint32_t>>& faces,
                              const std::string& path, LoadedMesh& result) {
    Mesh& mesh = result.mesh;
    std::vector<bool> finite(positions.size());
    std::size_t nonFinite = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const glm::vec3 p = positions[i];
        finite[i] = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        nonFinite += !finite[i];
    }
    std::size_t skipped = 0, degenerate = 0, fannedFaces = 0;
    std::vector<std::uint32_t> vertexOf(positions.size(), UINT32_MAX);
    std::vector<glm::vec3> polygon;
    for (const std::vector<std::uint32_t>& ids : faces) {
        bool usable = ids.size() >= 3;
        for (std::uint32_t id : ids) usable = usable && id < positions.size() && finite[id];
        if (!usable) {
            ++skipped;
            continue;
        }
        polygon.clear();
        for (std::uint32_t id : ids) polygon.push_back(positions[id]);
        bool fanned = false;
        const std::vector<std::array<int, 3>> tris = triangulate_polygon(polygon, fanned);
        fannedFaces += fanned;
        for (const auto& tri : tris) {
            const glm::vec3 e1 = polygon[tri[1]] - polygon[tri[0]];
            const glm::vec3 e2 = polygon[tri[2]] - polygon[tri[0]];
            const glm::vec3 n(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z,
                              e1.x * e2.y - e1.y * e2.x);
            if (!(n.x * n.x + n.y * n.y + n.z * n.z > 0.0f)) {
                ++degenerate;
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t id = ids[tri[k]];
                if (vertexOf[id] == UINT32_MAX) {
                    vertexOf[id] = std::uint32_t(mesh.positions.size());
                    mesh.positions.push_back(positions[id]);
                }
                mesh.indices.push_back(vertexOf[id]);
            }
        }
    }
    if (nonFinite)
        result.warnings.push_back(path + ": " + std::to_string(nonFinite) +
                                  " vertices with non-finite coordinates dropped, with the faces "
                                  "using them");
    if (skipped)
        result.warnings.push_back(path + ": " + std::to_string(skipped) +
                                  " faces skipped (fewer than 3 corners, an index out of range or "
                                  "a non-finite vertex)");
    if (degenerate)
        result.warnings.push_back(path + ": " + std::to_string(degenerate) +
                                  " degenerate triangles dropped (zero area)");
    if (fannedFaces)
        result.warnings.push_back(path + ": " + std::to_string(fannedFaces) +
                                  " faces of more than " + std::to_string(kEarClippingCorners) +
                                  " corners triangulated as fans (right for convex faces only)");
    if (mesh.indices.empty()) throw Error(path + ": no drawable faces");
    if (mesh.triangle_count() > kMaxMeshTriangles)
        throw Error(path + ": more than " + std::to_string(kMaxMeshTriangles) + " triangles");
    mesh.uvs.assign(mesh.positions.size(), glm::vec2(0.0f));
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f));
    mesh.materials.push_back(Material{});
    mesh.groups.push_back({0, std::uint32_t(mesh.triangle_count()), 0});
    compute_normals(mesh);
    validate_mesh(mesh);
}

void build_point_cloud(const std::vector<glm::vec3>& positions,
                       const std::vector<glm::vec3>& normals, const std::string& path,
                       LoadedMesh& result) {
    Mesh& mesh = result.mesh;
    const bool withNormals = normals.size() == positions.size();
    std::size_t nonFinite = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const glm::vec3 p = positions[i];
        if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
            ++nonFinite;
            continue;
        }
        glm::vec3 n(0.0f);
        if (withNormals) {
            const glm::vec3 m = normals[i];
            const float len = std::sqrt(m.x * m.x + m.y * m.y + m.z * m.z);
            if (std::isfinite(len) && len > 1e-20f) n = m / len;
        }
        mesh.points.push_back(std::uint32_t(mesh.positions.size()));
        mesh.positions.push_back(p);
        mesh.normals.push_back(n);
    }
    if (nonFinite)
        result.warnings.push_back(path + ": " + std::to_string(nonFinite) +
                                  " points with non-finite coordinates dropped");
    if (mesh.points.empty()) throw Error(path + ": no drawable faces or points");
    if (mesh.points.size() > kMaxMeshTriangles / 2)
        throw Error(path + ": more than " + std::to_string(kMaxMeshTriangles / 2) + " points");
    mesh.normalsFromFile = withNormals;
    if (!withNormals) estimate_point_normals(mesh);
    mesh.uvs.assign(mesh.positions.size(), glm::vec2(0.0f));
    if (mesh.materials.empty()) mesh.materials.push_back(Material{});
    validate_mesh(mesh);
}

}  // namespace stone
