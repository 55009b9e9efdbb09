// The quality presets as both binaries apply them: the settings and shading model
// (stone::apply_quality_preset) and the preset's share of the mesh's triangles, decimated by
// stone::decimate_mesh (assets' work, so the front ends join the two).
#pragma once

#include <map>
#include <memory>

#include "stone/assets/mesh_lod.h"
#include "stone/measure/quality.h"
#include "stone/model/scene.h"

namespace app {

// `mesh` with about `share` of its triangles (itself at 1, and a point cloud always).
inline std::shared_ptr<const stone::Mesh> mesh_at_share(std::shared_ptr<const stone::Mesh> mesh,
                                                        float share) {
    if (!(share < 1.0f) || !mesh || mesh->triangle_count() == 0) return mesh;
    return std::make_shared<const stone::Mesh>(stone::decimate_mesh(*mesh, share));
}

// The preset's share of `mesh` in an image of the settings' size (stone::preset_mesh_share).
inline float preset_share(const stone::QualityPreset& preset,
                          const std::shared_ptr<const stone::Mesh>& mesh,
                          const stone::RenderSettings& settings) {
    return stone::preset_mesh_share(preset, mesh ? mesh->triangle_count() : 0, settings.width,
                                    settings.height);
}

inline void apply_preset(const stone::QualityPreset& preset, stone::Scene& scene,
                         stone::RenderSettings& settings) {
    stone::apply_quality_preset(preset, scene, settings);
    scene.mesh = mesh_at_share(scene.mesh, preset_share(preset, scene.mesh, settings));
}

// Decimated copies of one mesh, kept while it is the one asked for (the lab draws them frame
// after frame; a new mesh drops them).
class MeshShares {
  public:
    std::shared_ptr<const stone::Mesh> get(const std::shared_ptr<const stone::Mesh>& mesh,
                                           float share) {
        if (!(share < 1.0f) || !mesh) return mesh;
        if (source_.lock() != mesh) {
            source_ = mesh;
            copies_.clear();
        }
        std::shared_ptr<const stone::Mesh>& copy = copies_[share];
        if (!copy) copy = mesh_at_share(mesh, share);
        return copy;
    }

  private:
    std::weak_ptr<const stone::Mesh> source_;
    std::map<float, std::shared_ptr<const stone::Mesh>> copies_;
};

}  // namespace app
