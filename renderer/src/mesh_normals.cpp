// Smooth vertex normals with a crease angle. Corners at the same position (whatever their UVs)
// share a normal when their faces meet at less than the crease angle; each face's contribution
// is weighted by the corner angle (Thürmer & Wüthrich, "Computing vertex normals from polygonal
// facets", JGT 1998), so the result does not depend on how a surface is tessellated.
#include <array>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <map>
#include <unordered_map>

#include "stone/math.h"
#include "stone/mesh_io.h"

namespace stone {

namespace {

struct PositionKey {
    std::uint32_t bits[3];
    bool operator==(const PositionKey& o) const {
        return std::memcmp(bits, o.bits, sizeof bits) == 0;
    }
};

struct PositionHash {
    std::size_t operator()(const PositionKey& k) const {
        return (std::size_t(k.bits[0]) * 73856093u) ^ (std::size_t(k.bits[1]) * 19349663u) ^
               (std::size_t(k.bits[2]) * 83492791u);
    }
};

PositionKey key_of(glm::vec3 p) {
    PositionKey k;
    // +0.0 and -0.0 are the same point.
    for (int i = 0; i < 3; ++i) {
        const float v = p[i] == 0.0f ? 0.0f : p[i];
        std::memcpy(&k.bits[i], &v, 4);
    }
    return k;
}

float corner_angle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 u = safe_normalize(b - a, glm::vec3(0.0f));
    const glm::vec3 v = safe_normalize(c - a, glm::vec3(0.0f));
    return std::acos(std::fmax(-1.0f, std::fmin(1.0f, glm::dot(u, v))));
}

}  // namespace

void compute_normals(Mesh& mesh, float creaseDegrees) {
    const std::size_t triangles = mesh.triangle_count();
    std::vector<glm::vec3> faceNormal(triangles);
    std::vector<float> angle(3 * triangles);
    for (std::size_t t = 0; t < triangles; ++t) {
        const glm::vec3 p0 = mesh.positions[mesh.indices[3 * t]];
        const glm::vec3 p1 = mesh.positions[mesh.indices[3 * t + 1]];
        const glm::vec3 p2 = mesh.positions[mesh.indices[3 * t + 2]];
        faceNormal[t] = safe_normalize(glm::cross(p1 - p0, p2 - p0));
        angle[3 * t] = corner_angle(p0, p1, p2);
        angle[3 * t + 1] = corner_angle(p1, p2, p0);
        angle[3 * t + 2] = corner_angle(p2, p0, p1);
    }
    // Corners grouped by position.
    std::unordered_map<PositionKey, std::vector<std::uint32_t>, PositionHash> cornersAt;
    for (std::size_t c = 0; c < 3 * triangles; ++c)
        cornersAt[key_of(mesh.positions[mesh.indices[c]])].push_back(std::uint32_t(c));

    const float cosCrease = std::cos(creaseDegrees * 3.14159265f / 180.0f);
    std::vector<glm::vec3> cornerNormal(3 * triangles);
    // Per position, the corners' face normals merged by value (a flat fan's are all one), each
    // with its summed angle weight; each distinct normal then sums the ones within the crease.
    // That is quadratic in the distinct normals: past kMaxDistinct at one position (the centre of
    // a huge fan of a curved face, say) the crease is not applied there and every corner takes the
    // weighted sum of all.
    constexpr std::size_t kMaxDistinct = 256;
    std::vector<glm::vec3> distinct, weighted;
    std::vector<std::uint32_t> distinctOf;
    for (const auto& [key, corners] : cornersAt) {
        distinct.clear();
        weighted.clear();
        distinctOf.clear();
        std::unordered_map<PositionKey, std::uint32_t, PositionHash> indexOf;
        for (std::uint32_t c : corners) {
            const glm::vec3 n = faceNormal[c / 3];
            const auto [it, added] = indexOf.emplace(key_of(n), std::uint32_t(distinct.size()));
            if (added) {
                distinct.push_back(n);
                weighted.push_back(glm::vec3(0.0f));
            }
            weighted[it->second] += n * angle[c];
            distinctOf.push_back(it->second);
        }
        if (distinct.size() > kMaxDistinct) {
            glm::vec3 all(0.0f);
            for (const glm::vec3& w : weighted) all += w;
            for (std::uint32_t c : corners)
                cornerNormal[c] = safe_normalize(all, faceNormal[c / 3]);
            continue;
        }
        std::vector<glm::vec3> sum(distinct.size(), glm::vec3(0.0f));
        for (std::size_t i = 0; i < distinct.size(); ++i)
            for (std::size_t j = 0; j < distinct.size(); ++j)
                if (glm::dot(distinct[j], distinct[i]) >= cosCrease) sum[i] += weighted[j];
        for (std::size_t k = 0; k < corners.size(); ++k)
            cornerNormal[corners[k]] = safe_normalize(sum[distinctOf[k]], distinct[distinctOf[k]]);
    }

    // A vertex keeps one normal; corners of the same vertex with different normals get copies.
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::map<std::pair<std::uint32_t, std::array<std::uint32_t, 3>>, std::uint32_t> vertexOf;
    for (std::size_t c = 0; c < 3 * triangles; ++c) {
        const std::uint32_t v = mesh.indices[c];
        std::array<std::uint32_t, 3> bits;
        std::memcpy(bits.data(), &cornerNormal[c], sizeof bits);
        auto [it, inserted] =
            vertexOf.emplace(std::make_pair(v, bits), std::uint32_t(positions.size()));
        if (inserted) {
            positions.push_back(mesh.positions[v]);
            uvs.push_back(mesh.uvs[v]);
            normals.push_back(cornerNormal[c]);
        }
        mesh.indices[c] = it->second;
    }
    mesh.positions = std::move(positions);
    mesh.normals = std::move(normals);
    mesh.uvs = std::move(uvs);
}

}  // namespace stone
