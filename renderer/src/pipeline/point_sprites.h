// Point clouds: each point of Mesh::points becomes a square facing the camera, RenderSettings::
// pointSize output pixels across at its depth, two triangles whose corners all carry the point's
// normal, so every shading model lights it as the surface the point samples. Shared by the
// renderer and the reference renderer as geometry (each then draws the squares its own way).
#pragma once

#include "stone/model/render_settings.h"
#include "stone/model/scene.h"

namespace stone {

// The scene's triangles (in world space) followed by one square per point in front of the near
// plane, in world space (worldFromObject is applied); a point without a normal (zero in the
// mesh) faces the camera. The squares use the point's material: materials[0].
Mesh point_sprites(const Scene& scene, const RenderSettings& settings);

// The scene with its points made squares (the mesh replaced, worldFromObject the identity);
// `storage` keeps the new mesh alive. The scene itself where the mesh has no points.
const Scene& with_point_sprites(const Scene& scene, const RenderSettings& settings, Scene& storage);

}  // namespace stone
