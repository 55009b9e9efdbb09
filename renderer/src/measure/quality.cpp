#include "stone/measure/quality.h"

namespace stone {

const std::vector<QualityPreset>& quality_presets() {
    static const std::vector<QualityPreset> presets = {
        {"fast",
         "Gouraud, nearest texels, 4 subpixel bits, render scale 1/2, a quarter of the triangles",
         ShadingModel::Gouraud, TextureFilter::Nearest, true, 4, 1, false, 0.5f, 0.25f},
        {"balanced", "Phong, bilinear, perspective-correct, 8 subpixel bits", ShadingModel::Phong,
         TextureFilter::Bilinear, true, 8, 1, false, 1.0f, 1.0f},
        {"exact", "balanced with 4x4 supersampling", ShadingModel::Phong, TextureFilter::Bilinear,
         true, 8, 4, false, 1.0f, 1.0f},
    };
    return presets;
}

const QualityPreset* find_quality_preset(const std::string& name) {
    for (const QualityPreset& p : quality_presets())
        if (name == p.name) return &p;
    return nullptr;
}

void apply_quality_preset(const QualityPreset& preset, Scene& scene, RenderSettings& settings) {
    scene.shading = preset.shading;
    settings.filter = preset.filter;
    settings.perspectiveCorrect = preset.perspectiveCorrect;
    settings.subpixelBits = preset.subpixelBits;
    settings.supersample = preset.supersample;
    settings.fastMath = preset.fastMath;
    settings.renderScale = preset.renderScale;
}

}  // namespace stone
