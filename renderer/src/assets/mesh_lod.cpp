#include "stone/assets/mesh_lod.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <optional>
#include <unordered_map>

#include "mesh_loading.h"
#include "stone/model/error.h"

namespace stone {

namespace {

using LodMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// One corner of a face: the welded vertex it sits on (OpenMesh's vertex index) and the vertex
// of the source mesh that gives it its normal and UV (its attributes, deduplicated by value).
struct Corner {
    int welded;
    std::uint32_t attributes;
};
using FaceCorners = std::array<Corner, 3>;
constexpr const char* kCornersProperty = "stone:corners";

// ---------------------------------------------------------------------------------------------
// Welding
// ---------------------------------------------------------------------------------------------

// The source mesh's vertices merged by position (within `tolerance`, so that a seam whose two
// sides were computed separately still closes), and by all their values (exactly: the corners
// that carry the same normal and UV).
struct Welding {
    std::vector<int> welded;                // per source vertex
    std::vector<std::uint32_t> attributes;  // per source vertex: the first with its values
    std::vector<glm::vec3> positions;       // per welded vertex
};

Welding weld(const Mesh& mesh) {
    const Bounds b = compute_bounds(mesh);
    // In double: the diagonal of a mesh spanning most of float's range overflows in float.
    const double tolerance =
        std::max(1e-6 * glm::length(glm::dvec3(b.max) - glm::dvec3(b.min)), 1e-30);
    using Cell = std::array<std::int64_t, 3>;
    const auto cell_of = [&](const glm::vec3& p) {
        Cell c;
        for (int k = 0; k < 3; ++k)
            c[std::size_t(k)] =
                std::int64_t(std::floor((double(p[k]) - double(b.min[k])) / tolerance));
        return c;
    };
    const auto key = [](const Cell& c, int dx, int dy, int dz) {
        return std::uint64_t(c[0] + dx) * 0x9E3779B97F4A7C15ull ^
               std::uint64_t(c[1] + dy) * 0xC2B2AE3D27D4EB4Full ^
               std::uint64_t(c[2] + dz) * 0x165667B19E3779F9ull;
    };
    Welding w;
    w.welded.resize(mesh.positions.size());
    w.attributes.resize(mesh.positions.size());
    std::unordered_multimap<std::uint64_t, int> cells;  // welded vertices by their cell
    std::unordered_map<FloatsKey<8>, std::uint32_t, FloatsKeyHash> values;  // the first of each
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        const Cell c = cell_of(p);
        int found = -1;
        for (int dz = -1; dz <= 1 && found < 0; ++dz)
            for (int dy = -1; dy <= 1 && found < 0; ++dy)
                for (int dx = -1; dx <= 1 && found < 0; ++dx) {
                    const auto [first, last] = cells.equal_range(key(c, dx, dy, dz));
                    for (auto it = first; it != last; ++it) {
                        const glm::dvec3 d = glm::abs(
                            glm::dvec3(w.positions[std::size_t(it->second)]) - glm::dvec3(p));
                        if (std::max({d.x, d.y, d.z}) <= tolerance) {
                            found = it->second;
                            break;
                        }
                    }
                }
        if (found < 0) {
            found = int(w.positions.size());
            w.positions.push_back(p);
            cells.emplace(key(c, 0, 0, 0), found);
        }
        w.welded[i] = found;

        const glm::vec3& n = mesh.normals[i];
        const glm::vec2& uv = mesh.uvs[i];
        const auto added = values.emplace(floats_key<8>({p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y}),
                                          std::uint32_t(i));
        w.attributes[i] = added.first->second;
    }
    return w;
}

// ---------------------------------------------------------------------------------------------
// The seam module
// ---------------------------------------------------------------------------------------------

// Decides which collapses keep every corner's normal and UV meaningful, and carries them over.
// The mesh is welded, so a UV or normal seam is a chain of edges across which the corners of one
// vertex differ. Collapsing v0 into v1 gives v0's faces corners at v1, each needing v1's
// attributes on its own side of any seam:
// - v0 inside one patch (its corners all alike): any edge, if v1 has one set of attributes on
//   both faces of the edge; every corner takes it;
// - v0 on a seam that runs through it (two patches): only along the seam, each side's corners
//   taking v1's on that side (the seam then runs on from v1);
// - anything else (where seams meet, the mesh's open edges): v0 stays.
template <class MeshT>
class ModSeamsT : public OpenMesh::Decimater::ModBaseT<MeshT> {
  public:
    DECIMATING_MODULE(ModSeamsT, MeshT, Seams);

    explicit ModSeamsT(MeshT& mesh) : Base(mesh, true) {
        if (!mesh.get_property_handle(corners_, kCornersProperty))
            throw Error("level of detail: the mesh has no corners to keep");
    }

    // Open edges stay, and so do vertices where seams meet, whatever their neighbours do (their
    // collapses keep its corners' patches); locked, the decimater does not test their collapses
    // at all, so plan() sees only interior vertices of at most two patches.
    void initialize() override {
        MeshT& m = Base::mesh();
        for (const auto vh : m.vertices())
            if (m.is_boundary(vh) || seams_at(vh) > 2) m.status(vh).set_locked(true);
    }

    float collapse_priority(const CollapseInfo& ci) override {
        return plan(ci) ? float(Base::LEGAL_COLLAPSE) : float(Base::ILLEGAL_COLLAPSE);
    }

    void preprocess_collapse(const CollapseInfo& ci) override {
        // The decimater ranks a collapse again whenever a collapse next to it changes its
        // corners, and checks only the topology before it collapses.
        const auto p = plan(ci);
        if (!p) throw Error("level of detail: a collapse across a seam was ranked legal");
        for (const auto fh : Base::mesh().vf_range(ci.v0)) {
            if (fh == ci.fl || fh == ci.fr) continue;
            Corner& c = corner(fh, ci.v0);
            c.attributes = c.attributes == p->sideL ? p->newL : p->newR;
            c.welded = ci.v1.idx();
        }
    }

  private:
    struct Plan {
        std::uint32_t sideL, newL, newR;  // v0's corners like fl's take newL, the others newR
    };

    Corner& corner(typename MeshT::FaceHandle fh, typename MeshT::VertexHandle vh) {
        FaceCorners& cs = Base::mesh().property(corners_, fh);
        for (Corner& c : cs)
            if (c.welded == vh.idx()) return c;
        throw Error("level of detail: a face lost track of its corners");
    }

    // The seam edges at an interior vertex: the places where the corners of neighbouring faces
    // around it differ.
    int seams_at(typename MeshT::VertexHandle vh) {
        int seams = 0;
        std::optional<std::uint32_t> first, previous;
        for (const auto fh : Base::mesh().vf_range(vh)) {
            const std::uint32_t a = corner(fh, vh).attributes;
            if (!first) first = a;
            if (previous && a != *previous) ++seams;
            previous = a;
        }
        return seams + (previous != first ? 1 : 0);
    }

    // For an interior v0 (see initialize), so both faces of the edge exist.
    std::optional<Plan> plan(const CollapseInfo& ci) {
        const int seams = seams_at(ci.v0);
        const std::uint32_t v0L = corner(ci.fl, ci.v0).attributes;
        const std::uint32_t v0R = corner(ci.fr, ci.v0).attributes;
        const std::uint32_t v1L = corner(ci.fl, ci.v1).attributes;
        const std::uint32_t v1R = corner(ci.fr, ci.v1).attributes;
        if (seams == 0 && v1L == v1R) return Plan{v0L, v1L, v1L};
        if (seams == 2 && v0L != v0R && v1L != v1R) return Plan{v0L, v1L, v1R};
        return std::nullopt;
    }

    OpenMesh::FPropHandleT<FaceCorners> corners_;
};

}  // namespace

Mesh decimate_mesh(const Mesh& mesh, float keep) {
    if (!(keep > 0.0f && keep <= 1.0f))
        throw Error("level of detail must keep a share in (0, 1] of the triangles (got " +
                    std::to_string(keep) + ")");
    if (keep == 1.0f) return mesh;
    if (!mesh.points.empty())
        throw Error("level of detail decimates triangles; a point cloud has none to decimate");

    const Welding w = weld(mesh);
    omerr().disable();  // its complaint of each refused face (below)
    LodMesh om;
    om.request_vertex_status();
    om.request_edge_status();
    om.request_face_status();
    OpenMesh::FPropHandleT<FaceCorners> corners;
    OpenMesh::FPropHandleT<int> material;
    om.add_property(corners, kCornersProperty);
    om.add_property(material);
    for (const glm::vec3& p : w.positions) om.add_vertex(LodMesh::Point(p.x, p.y, p.z));

    std::vector<std::uint32_t> triangleMaterial;
    triangle_materials(mesh, triangleMaterial);
    // Triangles OpenMesh refuses (two corners on one welded vertex, or an edge shared by more
    // than two faces) are kept as they are, and so are their vertices, so that nothing moves
    // away from them.
    std::vector<std::size_t> refused;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        FaceCorners cs;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
            cs[std::size_t(k)] = {w.welded[i], w.attributes[i]};
        }
        LodMesh::FaceHandle f;
        if (cs[0].welded != cs[1].welded && cs[1].welded != cs[2].welded &&
            cs[2].welded != cs[0].welded)
            f = om.add_face(LodMesh::VertexHandle(cs[0].welded),
                            LodMesh::VertexHandle(cs[1].welded),
                            LodMesh::VertexHandle(cs[2].welded));
        if (f.is_valid()) {
            om.property(corners, f) = cs;
            om.property(material, f) = int(triangleMaterial[t]);
        } else {
            refused.push_back(t);
            for (const Corner& c : cs) om.status(LodMesh::VertexHandle(c.welded)).set_locked(true);
        }
    }

    OpenMesh::Decimater::DecimaterT<LodMesh> decimater(om);
    OpenMesh::Decimater::ModQuadricT<LodMesh>::Handle quadric;
    decimater.add(quadric);
    ModSeamsT<LodMesh>::Handle seams;
    decimater.add(seams);
    decimater.initialize();
    const std::size_t target =
        std::max<std::size_t>(1, std::size_t(std::lround(double(om.n_faces()) * keep)));
    decimater.decimate_to_faces(0, target);

    // Back to the renderer's mesh, triangles grouped by material in their original order and
    // vertices in the order those triangles first use them: OpenMesh's order interleaves the
    // materials, which split the vertex stage's Gouraud packets (one material each) into runs of
    // a few vertices.
    std::vector<std::vector<std::uint32_t>> byMaterial(mesh.materials.size());
    for (const auto fh : om.faces()) {
        auto& list = byMaterial[std::size_t(om.property(material, fh))];
        for (const Corner& c : om.property(corners, fh)) list.push_back(c.attributes);
    }
    for (std::size_t t : refused)
        for (int k = 0; k < 3; ++k)
            byMaterial[triangleMaterial[t]].push_back(
                w.attributes[mesh.indices[3 * t + std::size_t(k)]]);
    Mesh out;
    out.materials = mesh.materials;
    out.normalsFromFile = mesh.normalsFromFile;
    out.uvsFromFile = mesh.uvsFromFile;
    constexpr std::uint32_t kUnused = ~0u;
    std::vector<std::uint32_t> renumbered(mesh.positions.size(), kUnused);
    for (std::size_t m = 0; m < byMaterial.size(); ++m) {
        if (byMaterial[m].empty()) continue;
        out.groups.push_back({std::uint32_t(out.indices.size() / 3),
                              std::uint32_t(byMaterial[m].size() / 3), std::uint32_t(m)});
        for (std::uint32_t v : byMaterial[m]) {
            if (renumbered[v] == kUnused) {
                renumbered[v] = std::uint32_t(out.positions.size());
                out.positions.push_back(mesh.positions[v]);
                out.normals.push_back(mesh.normals[v]);
                out.uvs.push_back(mesh.uvs[v]);
            }
            out.indices.push_back(renumbered[v]);
        }
    }
    return out;
}

}  // namespace stone
