// Scene files (JSON): documented in docs/scene-format.md. The lab saves and loads the same format.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stone/assets/mesh_io.h"
#include "stone/model/render_settings.h"
#include "stone/model/scene.h"

namespace stone {

struct LoadedScene {
    Scene scene;
    // The file's "settings" section, its missing keys at their defaults; absent without one.
    // Size, threads and time are never in it: they belong to the output, the machine and the
    // moment.
    std::optional<RenderSettings> settings;
    std::vector<std::string> warnings;  // unknown keys, mesh loader warnings
};

// Reads the scene and the mesh it names (relative to the scene file). A wrong type or value
// throws stone::Error naming the key path (e.g. "lights.point[0].radius") and the problem.
LoadedScene load_scene(const std::string& path, LoadProgress* progress = nullptr);
// Same, from JSON text; `baseDir` resolves the mesh path.
LoadedScene parse_scene(const std::string& jsonText, const std::string& baseDir,
                        const std::string& nameForMessages, LoadProgress* progress = nullptr);

// Writes the scene (as write_file writes: complete or not at all), with a "settings" section when
// settings are given; the mesh path is stored as given in scene.meshPath.
std::string serialize_scene(const Scene& scene,
                            const std::optional<RenderSettings>& settings = std::nullopt);
void save_scene(const std::string& path, const Scene& scene,
                const std::optional<RenderSettings>& settings = std::nullopt);
// Copies the fields a settings section holds; size, threads and time stay `to`'s own.
void copy_scene_settings(const RenderSettings& from, RenderSettings& to);

// The folder of the built-in assets: as installed, beside the running binary
// (<prefix>/bin/../share/raster-surface-stone/assets), so an installed or moved tree runs from
// anywhere; else the source tree's assets/ (a build tree).
std::string asset_dir();

// The built-in Stone Circle scene (stone_circle.json in asset_dir()); throws stone::Error if it
// cannot be found.
std::string builtin_scene_path();

}  // namespace stone
