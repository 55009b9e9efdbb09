// Mesh loading: OBJ (+ MTL) and OFF through our own tolerant parsers, PLY and STL through
// OpenMesh, glTF 2.0 (.gltf, .glb) through tinygltf.
// Every result is validated (indices in range, values finite) before it is returned; what was
// skipped or repaired comes back as warnings with counts.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "stone/model/mesh.h"

namespace stone {

struct LoadedMesh {
    Mesh mesh;
    std::vector<std::string> warnings;
    std::vector<std::string> texturesMissing;  // map_Kd paths that could not be read
};

// Limits enforced before allocation, so a hostile file cannot make us allocate without bound.
constexpr std::size_t kMaxMeshFileBytes = std::size_t(1) << 30;  // 1 GiB
constexpr std::size_t kMaxMeshTriangles = 20'000'000;

// Crease angle for computed smooth normals: corners whose faces meet at more than this keep
// separate normals (hard edges stay hard).
constexpr float kDefaultCreaseDegrees = 60.0f;

// Progress of a load running on another thread: the loader updates `fraction` (0..1) and polls
// `cancel`, throwing stone::Error("... loading cancelled") when it is set.
struct LoadProgress {
    std::atomic<float> fraction{0.0f};
    std::atomic<bool> cancel{false};
};

// The extensions load_mesh reads, lower case with the dot: .obj .ply .off .stl .gltf .glb.
const std::vector<std::string>& mesh_extensions();

// Throws stone::Error naming the file and the problem when nothing usable can be read.
LoadedMesh load_mesh(const std::string& path, LoadProgress* progress = nullptr);

// The OBJ parser on text already in memory; `baseDir` resolves mtllib and map_Kd paths.
LoadedMesh parse_obj(const std::string& text, const std::string& baseDir,
                     const std::string& nameForMessages, LoadProgress* progress = nullptr);

// Fills normals from the triangles: area- and angle-weighted smooth normals, split where faces
// meet at more than creaseDegrees. Vertices are duplicated where needed; indices stay valid.
void compute_normals(Mesh& mesh, float creaseDegrees = kDefaultCreaseDegrees);

}  // namespace stone
