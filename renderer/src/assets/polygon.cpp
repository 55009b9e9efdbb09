// Polygon triangulation by ear clipping, shared by the mesh loaders.
#include <glm/common.hpp>

#include "mesh_loading.h"

namespace stone {

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<glm::vec3>& p, bool& fanned) {
    const int n = int(p.size());
    std::vector<std::array<int, 3>> out;
    fanned = p.size() > kEarClippingCorners;
    if (n == 3 || fanned) {
        out.reserve(p.size() - 2);
        for (int i = 1; i + 1 < n; ++i) out.push_back({0, i, i + 1});
        return out;
    }
    glm::vec3 normal(0.0f);
    for (int i = 0; i < n; ++i) {
        const glm::vec3& a = p[i];
        const glm::vec3& b = p[(i + 1) % n];
        normal += glm::vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x),
                            (a.x - b.x) * (a.y + b.y));
    }
    // Drop the dominant axis; 2D orientation follows the normal's sign on it.
    const glm::vec3 an = glm::abs(normal);
    const int drop = an.x > an.y ? (an.x > an.z ? 0 : 2) : (an.y > an.z ? 1 : 2);
    const int ax = (drop + 1) % 3;
    const int ay = (drop + 2) % 3;
    const float sign = normal[drop] >= 0.0f ? 1.0f : -1.0f;
    auto cross2 = [&](int a, int b, int c) {
        const float ux = p[b][ax] - p[a][ax], uy = p[b][ay] - p[a][ay];
        const float vx = p[c][ax] - p[a][ax], vy = p[c][ay] - p[a][ay];
        return (ux * vy - uy * vx) * sign;
    };
    std::vector<int> ring(n);
    for (int i = 0; i < n; ++i) ring[i] = i;
    while (ring.size() > 3) {
        const int m = int(ring.size());
        bool clipped = false;
        for (int i = 0; i < m && !clipped; ++i) {
            const int a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
            if (cross2(a, b, c) <= 0.0f) continue;  // reflex or flat corner: not an ear
            bool empty = true;
            for (int j = 0; j < m && empty; ++j) {
                const int q = ring[j];
                if (q == a || q == b || q == c) continue;
                empty = !(cross2(a, b, q) >= 0.0f && cross2(b, c, q) >= 0.0f &&
                          cross2(c, a, q) >= 0.0f);
            }
            if (!empty) continue;
            out.push_back({a, b, c});
            ring.erase(ring.begin() + i);
            clipped = true;
        }
        if (!clipped) {
            for (int i = 1; i + 1 < int(ring.size()); ++i)
                out.push_back({ring[0], ring[i], ring[i + 1]});
            return out;
        }
    }
    out.push_back({ring[0], ring[1], ring[2]});
    return out;
}

}  // namespace stone
