#include "stone/model/mesh_shapes.h"

#include <algorithm>
#include <cmath>

namespace stone {

Mesh make_uv_sphere(std::size_t triangles, float radius) {
    // 2 * slices * (stacks - 1) triangles (the pole rows are fans of one triangle per slice);
    // slices ~ 2 * stacks keeps the quads roughly square.
    const std::size_t wanted = std::max<std::size_t>(triangles, 8);
    const int stacks = std::max(2, int(std::lround(std::sqrt(double(wanted) / 4.0))) + 1);
    const int slices = std::max(4, int(std::lround(double(wanted) / (2.0 * (stacks - 1)))));
    constexpr float kPi = 3.14159265358979f;
    Mesh m;
    for (int i = 0; i <= stacks; ++i) {
        const float v = float(i) / float(stacks);
        const float phi = v * kPi;  // from the south pole up
        for (int j = 0; j <= slices; ++j) {
            const float u = float(j) / float(slices);
            const float theta = u * 2.0f * kPi;
            const glm::vec3 n(std::sin(phi) * std::cos(theta), -std::cos(phi),
                              -std::sin(phi) * std::sin(theta));
            m.positions.push_back(n * radius);
            m.normals.push_back(n);
            m.uvs.push_back({u, v});
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const std::uint32_t a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1),
                                d = at(i + 1, j);
            if (i > 0) m.indices.insert(m.indices.end(), {a, b, c});  // not at the south pole
            if (i < stacks - 1) m.indices.insert(m.indices.end(), {a, c, d});  // nor the north
        }
    m.materials.push_back(Material{});
    m.groups.push_back({0, std::uint32_t(m.triangle_count()), 0});
    m.normalsFromFile = true;
    m.uvsFromFile = true;
    return m;
}

}  // namespace stone
