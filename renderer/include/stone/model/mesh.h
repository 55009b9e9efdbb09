// The renderer's own mesh: indexed triangles as a structure of arrays, grouped by material.
// Loaders fill it; nothing else in the renderer sees a file format or a parser's types.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <string>
#include <vector>

#include "stone/model/texture.h"

namespace stone {

struct Material {
    std::string name = "default";
    glm::vec3 baseColor{1.0f};               // MTL Kd
    float specularIntensity = 0.5f;          // MTL Ks (mean of its channels)
    float specularPower = 32.0f;             // MTL Ns
    float metallic = 0.0f;                   // MTL Pm
    float roughness = 0.5f;                  // MTL Pr
    std::string texturePath;                 // resolved path of map_Kd, empty when none
    std::shared_ptr<const Texture> texture;  // null when none; the checker when missing
    bool textureMissing = false;
    // glTF's metallic-roughness texture: its green channel times roughness, its blue channel
    // times metallic (the physically based model only); null when none.
    std::shared_ptr<const Texture> metallicRoughnessTexture;
};

// Triangles [firstTriangle, firstTriangle + triangleCount) use materials[material].
struct MaterialGroup {
    std::uint32_t firstTriangle = 0;
    std::uint32_t triangleCount = 0;
    std::uint32_t material = 0;
};

struct Mesh {
    std::vector<glm::vec3> positions;    // object space
    std::vector<glm::vec3> normals;      // unit length, one per position
    std::vector<glm::vec2> uvs;          // one per position (zero when the file has none)
    std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise = front
    // Vertices drawn as points (a point cloud: a file with vertices and no faces), with
    // materials[0]; a point without a normal has a zero one.
    std::vector<std::uint32_t> points;
    std::vector<MaterialGroup> groups;  // cover every triangle, in order
    std::vector<Material> materials;    // at least one
    bool normalsFromFile = false;
    bool uvsFromFile = false;

    std::size_t triangle_count() const { return indices.size() / 3; }
};

struct Bounds {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
};

Bounds compute_bounds(const Mesh& mesh);

// The material index of every triangle, from the groups (into `out`, reusing its storage).
void triangle_materials(const Mesh& mesh, std::vector<std::uint32_t>& out);

// Checks the invariants above (sizes agree, indices in range, groups cover the triangles,
// everything finite); throws stone::Error naming the first violation.
void validate_mesh(const Mesh& mesh);

}  // namespace stone
