// Geometry level of detail, the ladder's geometry rung: OpenMesh's decimater (quadric error
// metric, Garland & Heckbert 1997) collapses edges until the mesh has about the asked share of
// its triangles.
#pragma once

#include "stone/model/mesh.h"

namespace stone {

// A copy of `mesh` with about `keep` (0 < keep <= 1) of its triangles. The decimater works on
// the surface, its vertices merged by position, so UV and normal seams do not stop it: a vertex
// inside one patch of attributes collapses along any edge, a vertex on a seam only along the seam
// (each side's corners keeping that side's normal and UV), and vertices where seams meet (a
// flat-shaded box's corners) stay, as do open edges and triangles OpenMesh cannot hold (an edge
// of three faces) with their vertices. Surviving vertices keep their positions, normals and UVs;
// triangles keep their materials. Throws stone::Error for keep outside (0, 1].
Mesh decimate_mesh(const Mesh& mesh, float keep);

}  // namespace stone
