// Helpers shared by the mesh loaders and the mesh code beside them (internal to the renderer).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "stone/assets/mesh_io.h"

namespace stone {

// A hash map's key for some floats: equal exactly when their values are (+0.0 and -0.0 alike).
template <std::size_t N>
struct FloatsKey {
    std::array<std::uint32_t, N> bits;
    bool operator==(const FloatsKey&) const = default;
};

template <std::size_t N>
FloatsKey<N> floats_key(const std::array<float, N>& values) {
    FloatsKey<N> k;
    for (std::size_t i = 0; i < N; ++i) {
        const float v = values[i] == 0.0f ? 0.0f : values[i];
        std::memcpy(&k.bits[i], &v, sizeof v);
    }
    return k;
}

inline FloatsKey<3> floats_key(glm::vec3 v) {
    return floats_key<3>({v.x, v.y, v.z});
}

struct FloatsKeyHash {
    template <std::size_t N>
    std::size_t operator()(const FloatsKey<N>& k) const {
        std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the words
        for (std::uint32_t b : k.bits) h = (h ^ b) * 1099511628211ull;
        return std::size_t(h);
    }
};

// Reads a whole file; false when it cannot be opened. Throws stone::Error for a directory or a
// file above kMaxMeshFileBytes (checked before reading).
bool read_text_file(const std::string& path, std::string& out);

// Throws stone::Error for text the OBJ/MTL readers cannot take: UTF-16/32 (by BOM or by NUL bytes
// between ASCII characters) or other binary data.
void check_text_encoding(const std::string& text, const std::string& name);

// Every vertex and face takes at least a few bytes, whatever the encoding: throws stone::Error
// for header counts the file cannot hold (or above kMaxMeshTriangles faces), before any reader
// allocates for them.
void check_declared_counts(std::size_t vertices, std::size_t faces, std::size_t fileBytes,
                           const std::string& path);

// Triangulates a simple polygon (corners in order) by ear clipping in the plane of its Newell
// normal; returns corner-index triples. Convex and concave polygons alike; a polygon with no ear
// left (self-intersecting or degenerate) is finished as a fan. Ear clipping takes up to the cube
// of the corner count: a polygon of more than kEarClippingCorners corners is made a fan at once
// (linear; right for convex polygons) and `fanned` set, for the loader's warning.
constexpr std::size_t kEarClippingCorners = 256;
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<glm::vec3>& polygon,
                                                    bool& fanned);

// PLY and STL through OpenMesh's readers; `data` is the file's bytes (already read, used to
// check the header against the format and its counts against what the reader returned).
LoadedMesh load_with_openmesh(const std::string& path, const std::string& data);

// A file with vertices and no faces, as a point cloud: non-finite points dropped (counted in
// result.warnings), `normals` (empty, or one per position) made unit length where usable and
// zero elsewhere (such a point faces the camera); without normals they are estimated
// (estimate_point_normals). With result.mesh.materials[0] when the caller
// set one (else the default material). Throws stone::Error when no point is left or
// there are more than kMaxMeshTriangles / 2 (each is drawn as two triangles).
void build_point_cloud(const std::vector<glm::vec3>& positions,
                       const std::vector<glm::vec3>& normals, const std::string& path,
                       LoadedMesh& result);

// Normals of a point cloud's points from their 8 nearest neighbours (the plane they spread in),
// oriented away from the cloud's centroid (or, beside it, along the whole cloud's least-spread
// axis, so a flat cloud faces one way); a point with fewer than two neighbours keeps its
// zero normal.
void estimate_point_normals(Mesh& mesh);

// glTF 2.0 through tinygltf (mesh_gltf.cpp): `data` is the file's bytes, `binary` for .glb.
LoadedMesh load_gltf(const std::string& path, const std::string& data, bool binary);

// OFF, our own reader (mesh_off.cpp).
LoadedMesh parse_off(const std::string& data, const std::string& path);

// Polygons (index lists into `positions`) -> result.mesh: drops faces on non-finite vertices or
// with out-of-range indices, triangulates, drops zero-area triangles (each counted in
// result.warnings), computes normals. Throws stone::Error when nothing is drawable.
void build_mesh_from_polygons(const std::vector<glm::vec3>& positions,
                              const std::vector<std::vector<std::uint32_t>>& faces,
                              const std::string& path, LoadedMesh& result);

}  // namespace stone
