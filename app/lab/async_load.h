// Loads a mesh or a scene file on its own thread with progress and cancel, so a big file never
// stalls the lab. A failed load hands back the loader's message and nothing else.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "stone/assets/scene_io.h"

namespace lab {

struct LoadOutcome {
    std::string path;
    bool isScene = false;  // .json: a whole scene; otherwise a mesh for the current scene
    std::optional<stone::LoadedScene> scene;
    std::optional<stone::LoadedMesh> mesh;
    std::string error;  // non-empty when nothing was loaded
};

// A scene's mesh path is relative to the scene file; the lab keeps it absolute (it saves scenes
// elsewhere and makes it relative to the saved file then).
void make_mesh_path_absolute(stone::Scene& scene, const std::string& scenePath);

// True for the extensions the lab opens: stone::mesh_extensions() and .json (scenes).
bool is_openable(const std::string& path);

class AsyncLoad {
  public:
    AsyncLoad() = default;
    ~AsyncLoad();
    AsyncLoad(const AsyncLoad&) = delete;
    AsyncLoad& operator=(const AsyncLoad&) = delete;

    // Starts loading; refused (returns false) while another load runs.
    bool start(const std::string& path);
    bool running() const { return thread_.joinable(); }
    float progress() const;
    const std::string& path() const { return path_; }
    void cancel();
    // The outcome once the load has finished (joins the thread); nothing while it runs.
    std::optional<LoadOutcome> poll();

  private:
    struct Shared;
    std::shared_ptr<Shared> shared_;
    std::string path_;
    std::thread thread_;
};

}  // namespace lab
