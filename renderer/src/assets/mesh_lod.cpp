#include "stone/assets/mesh_lod.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <cmath>

#include "stone/model/error.h"

namespace stone {

namespace {

using LodMesh = OpenMesh::TriMesh_ArrayKernelT<>;

}  // namespace

Mesh decimate_mesh(const Mesh& mesh, float keep) {
    if (!(keep > 0.0f && keep <= 1.0f))
        throw Error("level of detail must keep a share in (0, 1] of the triangles (got " +
                    std::to_string(keep) + ")");
    if (keep == 1.0f) return mesh;
    if (!mesh.points.empty())
        throw Error("level of detail decimates triangles; a point cloud has none to decimate");

    LodMesh om;
    om.request_vertex_status();
    om.request_edge_status();
    om.request_face_status();
    OpenMesh::VPropHandleT<int> source;  // index of the vertex in `mesh`
    OpenMesh::FPropHandleT<int> material;
    om.add_property(source);
    om.add_property(material);
    std::vector<LodMesh::VertexHandle> handles(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        handles[i] = om.add_vertex(LodMesh::Point(p.x, p.y, p.z));
        om.property(source, handles[i]) = int(i);
    }
    std::vector<std::uint32_t> triangleMaterial;
    triangle_materials(mesh, triangleMaterial);
    std::vector<std::size_t> refused;  // non-manifold for OpenMesh: kept as they are
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        const LodMesh::FaceHandle f =
            om.add_face(handles[mesh.indices[3 * t]], handles[mesh.indices[3 * t + 1]],
                        handles[mesh.indices[3 * t + 2]]);
        if (f.is_valid())
            om.property(material, f) = int(triangleMaterial[t]);
        else
            refused.push_back(t);
    }
    for (const auto vh : om.vertices())
        if (om.is_boundary(vh)) om.status(vh).set_locked(true);

    OpenMesh::Decimater::DecimaterT<LodMesh> decimater(om);
    OpenMesh::Decimater::ModQuadricT<LodMesh>::Handle quadric;
    decimater.add(quadric);
    decimater.initialize();
    const std::size_t target =
        std::max<std::size_t>(1, std::size_t(std::lround(double(om.n_faces()) * keep)));
    decimater.decimate_to_faces(0, target);
    om.garbage_collection();

    // Back to the renderer's mesh, triangles grouped by material in their original order and
    // vertices in the order those triangles first use them: OpenMesh's order interleaves the
    // materials, which split the vertex stage's Gouraud packets (one material each) into runs of
    // a few vertices.
    Mesh out;
    out.materials = mesh.materials;
    out.normalsFromFile = mesh.normalsFromFile;
    out.uvsFromFile = mesh.uvsFromFile;
    const auto add_vertex = [&](std::uint32_t i) {
        out.positions.push_back(mesh.positions[i]);
        out.normals.push_back(mesh.normals[i]);
        out.uvs.push_back(mesh.uvs[i]);
        return std::uint32_t(out.positions.size() - 1);
    };
    std::vector<std::vector<std::uint32_t>> byMaterial(mesh.materials.size());
    for (const auto fh : om.faces()) {
        auto& list = byMaterial[std::size_t(om.property(material, fh))];
        for (const auto vh : om.fv_range(fh)) list.push_back(std::uint32_t(vh.idx()));
    }
    constexpr std::uint32_t kUnused = ~0u;
    std::vector<std::uint32_t> renumbered(om.n_vertices(), kUnused);
    for (auto& list : byMaterial)
        for (std::uint32_t& v : list) {
            if (renumbered[v] == kUnused)
                renumbered[v] =
                    add_vertex(std::uint32_t(om.property(source, OpenMesh::VertexHandle(int(v)))));
            v = renumbered[v];
        }
    for (std::size_t t : refused)
        for (int k = 0; k < 3; ++k)
            byMaterial[triangleMaterial[t]].push_back(add_vertex(mesh.indices[3 * t + k]));
    for (std::size_t m = 0; m < byMaterial.size(); ++m) {
        if (byMaterial[m].empty()) continue;
        out.groups.push_back({std::uint32_t(out.indices.size() / 3),
                              std::uint32_t(byMaterial[m].size() / 3), std::uint32_t(m)});
        out.indices.insert(out.indices.end(), byMaterial[m].begin(), byMaterial[m].end());
    }
    return out;
}

}  // namespace stone
