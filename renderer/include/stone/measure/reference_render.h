// The reference renderer, for measuring accuracy only (issue 7's ladder scores every rung
// against it). Slow on purpose: one thread, no tiles, no packets.
//
// It is the oracle, so it stays an independent implementation of the maths: it calls none of the
// pipeline's shading, interpolation or texture code (from the pipeline it takes only the coverage
// rule, the clip planes' guard band and the point sprites' geometry), and a bug in the fast path
// cannot hide in both. A change to a formula is made in each, and the accuracy tests compare them.
//
// It keeps what defines the picture's geometry as the fast renderer has it: 16.8 fixed-point
// snapping, the top-left rule, back-face culling by snapped winding, the near/far planes and the
// guard band. Everything else is done in double precision with exact functions: the camera
// matrices and transforms, clipping, perspective-correct interpolation at each sample, depth,
// bilinear texture reconstruction, and per-sample lighting. Flat and Gouraud scenes are lit
// per sample with Blinn-Phong, the model they approximate; PBR scenes with the same
// Cook-Torrance terms as shading.h (GGX, height-correlated Smith, Schlick), in double.
//
// A point cloud is drawn as the squares the renderer makes of it (point_sprites: shared
// geometry, rasterized and lit here independently). The star field is not drawn (accuracy scenes
// switch it off). RenderSettings' filter and perspectiveCorrect are ignored (always bilinear and
// perspective-correct); width, height, backfaceCulling, textures, wrap and timeSeconds are
// honoured.
#pragma once

#include "stone/pipeline/render.h"
#include "stone/pipeline/resolve.h"

namespace stone {

// `samplesPerAxis` 1 samples each pixel centre; 2 or 4 draws the frame that many times larger
// and averages each block in the colour buffer's space (display values for Blinn-Phong, linear
// light for PBR) before the resolve: the samples of RenderSettings::supersample. Throws
// stone::Error for another count or for settings render() would refuse.
Image8 render_reference(const Scene& scene, const RenderSettings& settings, int samplesPerAxis = 1);

}  // namespace stone
