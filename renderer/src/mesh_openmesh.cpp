// PLY, OFF and STL through OpenMesh's readers (the only file that sees OpenMesh's IO). OpenMesh
// can return success on a partial read and can throw out of read_mesh, so: exceptions are caught,
// the header's declared counts are checked against the file size before reading and against the
// result after, and non-finite vertices are dropped with the faces that use them.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cmath>
#include <cstring>
#include <sstream>

#include "mesh_loading.h"
#include "stone/error.h"

namespace stone {

namespace {

using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

struct DeclaredCounts {
    std::size_t vertices = 0;
    std::size_t faces = 0;
    bool known = false;
};

// Reads the element counts a PLY or OFF header declares, or a binary STL's triangle count.
DeclaredCounts declared_counts(const std::string& ext, const std::string& data,
                               const std::string& path) {
    DeclaredCounts d;
    if (ext == "ply") {
        std::istringstream in(data.substr(0, std::min<std::size_t>(data.size(), 65536)));
        std::string line;
        bool sawEnd = false;
        while (std::getline(in, line)) {
            std::istringstream words(line);
            std::string a, b;
            long long n = -1;
            words >> a >> b >> n;
            if (a == "element" && b == "vertex") d.vertices = std::size_t(std::max(n, 0LL));
            if (a == "element" && b == "face") d.faces = std::size_t(std::max(n, 0LL));
            if (a.rfind("end_header", 0) == 0) {
                sawEnd = true;
                break;
            }
        }
        if (!sawEnd) throw Error(path + ": PLY header has no end_header line");
        d.known = true;
    } else if (ext == "off") {
        std::istringstream in(data.substr(0, std::min<std::size_t>(data.size(), 65536)));
        std::string word;
        in >> word;  // OFF, COFF, NOFF, ...
        if (word.find("OFF") == std::string::npos)
            throw Error(path + ": OFF file does not start with OFF");
        long long nv = -1, nf = -1;
        in >> nv >> nf;
        if (!in || nv < 0 || nf < 0)
            throw Error(path + ": OFF header has no vertex and face counts");
        d.vertices = std::size_t(nv);
        d.faces = std::size_t(nf);
        d.known = true;
    } else if (ext == "stl" && data.size() >= 84 && data.compare(0, 5, "solid") != 0) {
        std::uint32_t n = 0;
        std::memcpy(&n, data.data() + 80, 4);
        d.faces = n;
        d.known = true;
        if (84 + std::uint64_t(n) * 50 > data.size())
            throw Error(path + ": binary STL declares " + std::to_string(n) +
                        " triangles but holds only " + std::to_string((data.size() - 84) / 50));
    }
    // Every vertex and face takes at least a few bytes, whatever the encoding: refuse counts the
    // file cannot hold before any reader allocates for them.
    if (d.known && (d.vertices > data.size() / 2 || d.faces > data.size() / 2 + 1 ||
                    d.faces > kMaxMeshTriangles))
        throw Error(path + ": header declares " + std::to_string(d.vertices) + " vertices and " +
                    std::to_string(d.faces) + " faces, more than a " + std::to_string(data.size()) +
                    "-byte file can hold");
    return d;
}

}  // namespace

LoadedMesh load_with_openmesh(const std::string& path, const std::string& data) {
    const std::string ext = path.substr(path.find_last_of('.') + 1);
    std::string lower = ext;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    const DeclaredCounts declared = declared_counts(lower, data, path);

    OmMesh om;
    OpenMesh::IO::Options options;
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

    Mesh& mesh = result.mesh;
    std::vector<glm::vec3> positions(om.n_vertices());
    std::vector<bool> finite(om.n_vertices());
    std::size_t nonFinite = 0;
    for (const auto vh : om.vertices()) {
        const auto p = om.point(vh);
        positions[vh.idx()] = glm::vec3(p[0], p[1], p[2]);
        finite[vh.idx()] = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
        nonFinite += !finite[vh.idx()];
    }
    std::size_t skipped = 0, degenerate = 0;
    std::vector<std::uint32_t> vertexOf(om.n_vertices(), UINT32_MAX);
    for (const auto fh : om.faces()) {
        std::vector<int> ids;
        bool usable = true;
        for (const auto vh : om.fv_range(fh)) {
            ids.push_back(vh.idx());
            usable = usable && finite[vh.idx()];
        }
        if (!usable || ids.size() < 3) {
            ++skipped;
            continue;
        }
        std::vector<glm::vec3> polygon;
        for (int id : ids) polygon.push_back(positions[id]);
        for (const auto& tri : triangulate_polygon(polygon)) {
            const glm::vec3 e1 = polygon[tri[1]] - polygon[tri[0]];
            const glm::vec3 e2 = polygon[tri[2]] - polygon[tri[0]];
            const glm::vec3 n(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z,
                              e1.x * e2.y - e1.y * e2.x);
            if (!(n.x * n.x + n.y * n.y + n.z * n.z > 0.0f)) {
                ++degenerate;
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                const int id = ids[tri[k]];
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
                                  " vertices with non-finite coordinates dropped, with " +
                                  std::to_string(skipped) + " faces using them");
    if (degenerate)
        result.warnings.push_back(path + ": " + std::to_string(degenerate) +
                                  " degenerate triangles dropped (zero area)");
    if (mesh.indices.empty()) throw Error(path + ": no drawable faces");
    mesh.uvs.assign(mesh.positions.size(), glm::vec2(0.0f));
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f));
    mesh.materials.push_back(Material{});
    mesh.groups.push_back({0, std::uint32_t(mesh.triangle_count()), 0});
    compute_normals(mesh);
    validate_mesh(mesh);
    return result;
}

}  // namespace stone
