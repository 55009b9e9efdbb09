// The speed/accuracy ladder's named presets: each fixes every setting that trades time for error
// (shading model, texture filter, interpolation, vertex snapping, supersampling, render scale).
// `stonelab-cli accuracy` measures what each costs and how wrong it is.
#pragma once

#include <string>
#include <vector>

#include "stone/model/scene.h"
#include "stone/pipeline/render.h"

namespace stone {

struct QualityPreset {
    const char* name;
    const char* summary;
    ShadingModel shading;
    TextureFilter filter;
    bool perspectiveCorrect;
    int subpixelBits;
    int supersample;
    bool fastMath;
    float renderScale;
    // The share of the mesh's triangles drawn: 1 all of them; less, the mesh decimated to that
    // share first (a level of detail). The front ends apply it (decimation is assets' work: see
    // app/common/presets.h); apply_quality_preset leaves the mesh.
    float meshShare;
    // With more than 0: fewer triangles (see preset_mesh_share) where meshShare would leave fewer
    // than this many drawn pixels a triangle.
    float pixelsPerTriangle;
};

// fast:     Gouraud, nearest texels, 4 subpixel bits, 1 sample, half the pixels on each axis
//           (render scale 0.5), a quarter of the triangles (an eighth or a sixteenth where a
//           quarter would leave under 4 drawn pixels a triangle). Not fast maths (its wider
//           highlight was most of the error on a glossy surface, and Gouraud lights vertices, so it
//           saved nothing there) nor affine interpolation (a quarter of the error on the built-in
//           circle's ground, at no measurable cost at this pixel count)
// balanced: Phong, bilinear, perspective-correct, 8 subpixel bits, 1 sample
// exact:    balanced with 4x4 supersampling
const std::vector<QualityPreset>& quality_presets();

// Null when `name` is not a preset.
const QualityPreset* find_quality_preset(const std::string& name);

// Sets the scene's shading model and the settings the preset fixes; leaves the rest (the mesh
// too: see meshShare).
void apply_quality_preset(const QualityPreset& preset, Scene& scene, RenderSettings& settings);

// The share of a mesh of `triangles` triangles that the preset draws in a width x height image:
// its meshShare, halved (at most twice) while that would leave fewer than pixelsPerTriangle of
// the pixels it draws (its render scale and supersampling applied) a triangle. Where triangles
// shrink to a few pixels each, a triangle's setup and scan cost more than its pixels, and a
// coarser mesh looks the same at that size. Whole halvings keep the share to three values, each
// decimated once (the lab keeps each).
float preset_mesh_share(const QualityPreset& preset, std::size_t triangles, int width, int height);

}  // namespace stone
