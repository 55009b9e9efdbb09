// Geometry level of detail, the ladder's geometry rung: OpenMesh's decimater (quadric error
// metric, Garland & Heckbert 1997) collapses edges until the mesh has about the asked share of
// its triangles.
#pragma once

#include "stone/model/mesh.h"

namespace stone {

// A copy of `mesh` with about `keep` (0 < keep <= 1) of its triangles. Corners split by UV or
// normal seams are mesh boundaries here; they are locked, so seams and open edges stay exactly
// where they are and only the interior is simplified (a mesh made only of seams, such as flat-
// shaded boxes, keeps every triangle). Surviving vertices keep their normals and UVs; triangles
// keep their materials. Throws stone::Error for keep outside (0, 1].
Mesh decimate_mesh(const Mesh& mesh, float keep);

}  // namespace stone
