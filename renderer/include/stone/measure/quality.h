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
};

// fast:     Gouraud, nearest texels, 4 subpixel bits, 1 sample, half the pixels on each axis
//           (render scale 0.5), a quarter of the triangles. Not fast maths (its wider highlight
//           was most of the error on a glossy surface, and Gouraud lights vertices, so it saved
//           nothing there) nor affine interpolation (a quarter of the error on the built-in
//           circle's ground, at no measurable cost at this pixel count)
// balanced: Phong, bilinear, perspective-correct, 8 subpixel bits, 1 sample
// exact:    balanced with 4x4 supersampling
const std::vector<QualityPreset>& quality_presets();

// Null when `name` is not a preset.
const QualityPreset* find_quality_preset(const std::string& name);

// Sets the scene's shading model and the settings the preset fixes; leaves the rest (the mesh
// too: see meshShare).
void apply_quality_preset(const QualityPreset& preset, Scene& scene, RenderSettings& settings);

}  // namespace stone
