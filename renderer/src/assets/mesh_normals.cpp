// Smooth vertex normals with a crease angle. Corners at the same position (whatever their UVs)
// share a normal when their faces meet at less than the crease angle; each face's contribution
// is weighted by the corner angle (Thürmer & Wüthrich, "Computing vertex normals from polygonal
// facets", JGT 1998), so the result does not depend on how a surface is tessellated.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <map>
#include <unordered_map>

#include "mesh_loading.h"
#include "stone/assets/mesh_io.h"
#include "stone/model/math.h"

namespace stone {

namespace {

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
    std::unordered_map<FloatsKey<3>, std::vector<std::uint32_t>, FloatsKeyHash> cornersAt;
    for (std::size_t c = 0; c < 3 * triangles; ++c)
        cornersAt[floats_key(mesh.positions[mesh.indices[c]])].push_back(std::uint32_t(c));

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
        std::unordered_map<FloatsKey<3>, std::uint32_t, FloatsKeyHash> indexOf;
        for (std::uint32_t c : corners) {
            const glm::vec3 n = faceNormal[c / 3];
            const auto [it, added] = indexOf.emplace(floats_key(n), std::uint32_t(distinct.size()));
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

// ---- Point clouds -------------------------------------------------------------------------------
// Each point's normal is the direction in which its nearest neighbours spread least: the
// eigenvector of the smallest eigenvalue of their covariance (Hoppe et al., "Surface
// reconstruction from unorganized points", SIGGRAPH 1992), oriented away from the cloud's
// centroid, or where that is unclear (a flat cloud) along the whole cloud's least-spread axis.
// Neighbours come from a uniform grid of about cbrt(n) cells a side.

namespace {

constexpr int kNeighbours = 8;

// The unit eigenvector of the smallest eigenvalue of a symmetric 3x3 matrix (zero when the
// points do not span a plane): eigenvalues by the trigonometric solution of the characteristic
// cubic, the vector as the longest cross product of two rows of (A - lambda I).
glm::dvec3 least_spread(const glm::dmat3& a) {
    const double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    const double p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) +
                      (a[2][2] - q) * (a[2][2] - q) + 2.0 * p1;
    const double p = std::sqrt(p2 / 6.0);
    if (!(p > 0.0)) return glm::dvec3(0.0);
    const glm::dmat3 b = (a - q * glm::dmat3(1.0)) * (1.0 / p);
    const double r = std::clamp(glm::determinant(b) / 2.0, -1.0, 1.0);
    const double phi = std::acos(r) / 3.0;
    const double smallest = q + 2.0 * p * std::cos(phi + 2.0 * 3.14159265358979323846 / 3.0);
    const glm::dmat3 m = a - smallest * glm::dmat3(1.0);
    const glm::dvec3 r0(m[0][0], m[1][0], m[2][0]), r1(m[0][1], m[1][1], m[2][1]),
        r2(m[0][2], m[1][2], m[2][2]);
    glm::dvec3 best = glm::cross(r0, r1);
    for (const glm::dvec3& c : {glm::cross(r0, r2), glm::cross(r1, r2)})
        if (glm::dot(c, c) > glm::dot(best, best)) best = c;
    const double len = glm::length(best);
    return len > 0.0 ? best / len : glm::dvec3(0.0);
}

}  // namespace

void estimate_point_normals(Mesh& mesh) {
    const std::vector<glm::vec3>& pos = mesh.positions;
    const std::size_t n = mesh.points.size();
    if (n < 3) return;
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    glm::dvec3 centroid(0.0);
    for (std::uint32_t p : mesh.points) {
        lo = glm::min(lo, pos[p]);
        hi = glm::max(hi, pos[p]);
        centroid += glm::dvec3(pos[p]);
    }
    centroid /= double(n);
    // The whole cloud's own least-spread axis: the orientation where "away from the centre" says
    // nothing (a point beside the centre of a flat cloud).
    glm::dmat3 spread(0.0);
    for (std::uint32_t p : mesh.points) {
        const glm::dvec3 d = glm::dvec3(pos[p]) - centroid;
        spread += glm::outerProduct(d, d);
    }
    const glm::dvec3 cloudAxis = least_spread(spread);
    const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-30f});
    const int side = std::clamp(int(std::cbrt(double(n))), 1, 1024);
    const float cell = extent / float(side);
    auto cell_of = [&](const glm::vec3& v, int axis) {
        return std::clamp(int((v[axis] - lo[axis]) / cell), 0, side - 1);
    };
    auto key = [&](int x, int y, int z) {
        return (std::uint64_t(x) * std::uint64_t(side) + std::uint64_t(y)) * std::uint64_t(side) +
               std::uint64_t(z);
    };
    // Points sorted by cell; a cell's points are one range of `order`.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
    order.reserve(n);
    for (std::uint32_t p : mesh.points)
        order.push_back({key(cell_of(pos[p], 0), cell_of(pos[p], 1), cell_of(pos[p], 2)), p});
    std::sort(order.begin(), order.end());
    std::vector<std::pair<float, std::uint32_t>> near;
    for (std::uint32_t p : mesh.points) {
        const glm::vec3 v = pos[p];
        const int cx = cell_of(v, 0), cy = cell_of(v, 1), cz = cell_of(v, 2);
        for (int reach = 1; reach <= 2; ++reach) {  // a wider search where the cloud is sparse
            near.clear();
            for (int x = std::max(cx - reach, 0); x <= std::min(cx + reach, side - 1); ++x)
                for (int y = std::max(cy - reach, 0); y <= std::min(cy + reach, side - 1); ++y)
                    for (int z = std::max(cz - reach, 0); z <= std::min(cz + reach, side - 1);
                         ++z) {
                        const std::uint64_t k = key(x, y, z);
                        auto it = std::lower_bound(order.begin(), order.end(),
                                                   std::pair<std::uint64_t, std::uint32_t>{k, 0});
                        for (; it != order.end() && it->first == k; ++it) {
                            const glm::vec3 d = pos[it->second] - v;
                            near.push_back({glm::dot(d, d), it->second});
                        }
                    }
            if (near.size() > kNeighbours) break;
        }
        const std::size_t k = std::min<std::size_t>(near.size(), kNeighbours + 1);  // itself too
        std::partial_sort(near.begin(), near.begin() + std::ptrdiff_t(k), near.end());
        if (k < 3) continue;
        glm::dvec3 mean(0.0);
        for (std::size_t i = 0; i < k; ++i) mean += glm::dvec3(pos[near[i].second]);
        mean /= double(k);
        glm::dmat3 covariance(0.0);
        for (std::size_t i = 0; i < k; ++i) {
            const glm::dvec3 d = glm::dvec3(pos[near[i].second]) - mean;
            covariance += glm::outerProduct(d, d);
        }
        glm::dvec3 normal = least_spread(covariance);
        const glm::dvec3 out = glm::dvec3(v) - centroid;
        const double along = glm::dot(normal, out);
        const bool clear = std::fabs(along) > 0.3 * glm::length(out);
        if ((clear ? along : glm::dot(normal, cloudAxis)) < 0.0) normal = -normal;
        mesh.normals[p] = glm::vec3(normal);
    }
}

}  // namespace stone
