// Mesh invariants and bounds.
#include "stone/model/mesh.h"

#include <algorithm>

#include <cmath>
#include <glm/common.hpp>

#include "stone/model/error.h"
#include "stone/model/math.h"

namespace stone {

void triangle_materials(const Mesh& mesh, std::vector<std::uint32_t>& out) {
    out.assign(mesh.triangle_count(), 0);
    for (const MaterialGroup& g : mesh.groups)
        std::fill_n(out.begin() + g.firstTriangle, g.triangleCount, g.material);
}

Bounds compute_bounds(const Mesh& mesh) {
    if (mesh.positions.empty()) return {};
    Bounds b{mesh.positions[0], mesh.positions[0]};
    for (const glm::vec3& p : mesh.positions) {
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
    }
    return b;
}

void validate_mesh(const Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    if (mesh.normals.size() != n || mesh.uvs.size() != n)
        throw Error("mesh attributes disagree: " + std::to_string(n) + " positions, " +
                    std::to_string(mesh.normals.size()) + " normals, " +
                    std::to_string(mesh.uvs.size()) + " uvs");
    if (mesh.indices.size() % 3 != 0) throw Error("mesh index count is not a multiple of 3");
    for (std::size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= n)
            throw Error("mesh index " + std::to_string(i) + " is out of range (" +
                        std::to_string(mesh.indices[i]) + " >= " + std::to_string(n) + ")");
    for (std::size_t i = 0; i < n; ++i)
        if (!is_finite(mesh.positions[i]) || !is_finite(mesh.normals[i]) ||
            !std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y))
            throw Error("mesh vertex " + std::to_string(i) + " is not finite");
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
        if (mesh.points[i] >= n)
            throw Error("mesh point " + std::to_string(i) + " is out of range (" +
                        std::to_string(mesh.points[i]) + " >= " + std::to_string(n) + ")");
    if (mesh.materials.empty()) throw Error("mesh has no material");
    std::uint32_t next = 0;
    for (const MaterialGroup& g : mesh.groups) {
        if (g.firstTriangle != next) throw Error("mesh material groups leave a gap");
        if (g.material >= mesh.materials.size()) throw Error("mesh material index out of range");
        next += g.triangleCount;
    }
    if (next != mesh.triangle_count())
        throw Error("mesh material groups do not cover the triangles");
}

}  // namespace stone
