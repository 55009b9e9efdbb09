// Procedural meshes for benchmarks and tests.
#pragma once

#include <cstddef>

#include "stone/model/mesh.h"

namespace stone {

// A UV sphere of the given radius centred on the origin with about `triangles` triangles (at
// least 8): analytic normals, UVs (u around, v up), one default material.
Mesh make_uv_sphere(std::size_t triangles, float radius = 1.0f);

}  // namespace stone
