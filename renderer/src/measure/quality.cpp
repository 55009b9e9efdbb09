#include "stone/measure/quality.h"

#include <algorithm>

namespace stone {

const std::vector<QualityPreset>& quality_presets() {
    static const std::vector<QualityPreset> presets = {
        {"fast",
         "Gouraud, nearest texels, 4 subpixel bits, render scale 1/2, a quarter of the triangles "
         "(fewer where that leaves under 4 pixels a triangle)",
         ShadingModel::Gouraud, TextureFilter::Nearest, true, 4, 1, false, 0.5f, 0.25f, 4.0f},
        {"balanced", "Phong, bilinear, perspective-correct, 8 subpixel bits", ShadingModel::Phong,
         TextureFilter::Bilinear, true, 8, 1, false, 1.0f, 1.0f, 0.0f},
        {"exact", "balanced with 4x4 supersampling", ShadingModel::Phong, TextureFilter::Bilinear,
         true, 8, 4, false, 1.0f, 1.0f, 0.0f},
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

float preset_mesh_share(const QualityPreset& preset, std::size_t triangles, int width, int height) {
    constexpr int kMostHalvings = 2;
    const double samples = double(preset.renderScale) * preset.supersample;
    const double pixels = double(std::max(width, 0)) * std::max(height, 0) * samples * samples;
    float share = preset.meshShare;
    for (int i = 0; i < kMostHalvings && preset.pixelsPerTriangle > 0.0f &&
                    double(share) * double(triangles) * preset.pixelsPerTriangle > pixels;
         ++i)
        share *= 0.5f;
    return share;
}

}  // namespace stone
