// PLY and STL through OpenMesh's readers (the only file that sees OpenMesh's IO). OpenMesh can
// return success on a partial read, throw out of read_mesh, and hang or crash on input it does
// not expect, so: a PLY's structure is checked first (ply_check.h), declared counts against the
// file size before reading, exceptions are caught, and the result is checked against the
// declared counts after. (OFF has its own reader, mesh_off.cpp: OpenMesh's hangs on
// malformed bodies.)
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cmath>
#include <cstring>
#include <vector>

#include "mesh_loading.h"
#include "ply_check.h"
#include "stone/model/error.h"

namespace stone {

namespace {

using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

struct DeclaredCounts {
    std::size_t vertices = 0;
    std::size_t faces = 0;
    bool known = false;
};

// The counts a PLY header declares (after check_ply), or a binary STL's triangle count.
DeclaredCounts declared_counts(const std::string& ext, const std::string& data,
                               const std::string& path) {
    DeclaredCounts d;
    if (ext == "ply") {
        const PlyCounts c = check_ply(data, path);
        d = {c.vertices, c.faces, true};
    } else if (ext == "stl" && data.size() >= 84 && data.compare(0, 5, "solid") != 0) {
        std::uint32_t n = 0;
        std::memcpy(&n, data.data() + 80, 4);
        if (84 + std::uint64_t(n) * 50 > data.size())
            throw Error(path + ": binary STL declares " + std::to_string(n) +
                        " triangles but holds only " + std::to_string((data.size() - 84) / 50));
        d = {0, n, true};
        check_declared_counts(d.vertices, d.faces, data.size(), path);
    }
    return d;
}

}  // namespace

LoadedMesh load_with_openmesh(const std::string& path, const std::string& data) {
    const std::string ext = path.substr(path.find_last_of('.') + 1);
    std::string lower = ext;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    const DeclaredCounts declared = declared_counts(lower, data, path);

    OmMesh om;
    // Normals are read for point clouds (a mesh's are computed from its faces).
    om.request_vertex_normals();
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexNormal;
    omerr().disable();
    omlog().disable();
    bool ok = false;
    try {
        ok = OpenMesh::IO::read_mesh(om, path, options);
    } catch (const std::exception& e) {
        throw Error(path + ": the " + lower + " reader failed (" + e.what() + ")");
    }
    if (!ok) throw Error(path + ": not a readable " + lower + " file");

    LoadedMesh result;
    if (declared.known && declared.vertices > 0 && om.n_vertices() < declared.vertices)
        throw Error(path + ": header declares " + std::to_string(declared.vertices) +
                    " vertices but only " + std::to_string(om.n_vertices()) +
                    " could be read (truncated or malformed file)");
    if (declared.known && om.n_faces() < declared.faces)
        result.warnings.push_back(path + ": " + std::to_string(declared.faces - om.n_faces()) +
                                  " of " + std::to_string(declared.faces) +
                                  " declared faces could not be read (malformed or non-manifold)");

    std::vector<glm::vec3> positions(om.n_vertices());
    for (const auto vh : om.vertices()) {
        const auto p = om.point(vh);
        positions[vh.idx()] = glm::vec3(p[0], p[1], p[2]);
    }
    if (om.n_faces() == 0 && !positions.empty() && (!declared.known || declared.faces == 0)) {
        std::vector<glm::vec3> normals;
        if (options.check(OpenMesh::IO::Options::VertexNormal)) {
            normals.resize(positions.size());
            for (const auto vh : om.vertices()) {
                const auto n = om.normal(vh);
                normals[vh.idx()] = glm::vec3(n[0], n[1], n[2]);
            }
        }
        build_point_cloud(positions, normals, path, result);
        return result;
    }
    std::vector<std::vector<std::uint32_t>> faces;
    faces.reserve(om.n_faces());
    for (const auto fh : om.faces()) {
        std::vector<std::uint32_t>& ids = faces.emplace_back();
        for (const auto vh : om.fv_range(fh)) ids.push_back(std::uint32_t(vh.idx()));
    }
    build_mesh_from_polygons(positions, faces, path, result);
    return result;
}

}  // namespace stone
