#include "async_load.h"

#include <algorithm>
#include <atomic>
#include <filesystem>

namespace lab {

struct AsyncLoad::Shared {
    stone::LoadProgress progress;
    std::atomic<bool> done{false};
    LoadOutcome outcome;
};

namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

}  // namespace

void make_mesh_path_absolute(stone::Scene& scene, const std::string& scenePath) {
    if (scene.meshPath.empty() || scene.meshPath[0] == '/') return;
    std::error_code ec;
    scene.meshPath = (std::filesystem::absolute(scenePath, ec).parent_path() / scene.meshPath)
                         .lexically_normal()
                         .string();
}

bool is_openable(const std::string& path) {
    const std::string ext = lower_extension(path);
    const std::vector<std::string>& meshes = stone::mesh_extensions();
    return ext == ".json" || std::find(meshes.begin(), meshes.end(), ext) != meshes.end();
}

AsyncLoad::~AsyncLoad() {
    if (thread_.joinable()) {
        shared_->progress.cancel = true;
        thread_.join();
    }
}

bool AsyncLoad::start(const std::string& path) {
    if (thread_.joinable()) return false;
    shared_ = std::make_shared<Shared>();
    path_ = path;
    thread_ = std::thread([shared = shared_, path] {
        LoadOutcome& out = shared->outcome;
        out.path = path;
        out.isScene = lower_extension(path) == ".json";
        try {
            if (out.isScene) {
                out.scene = stone::load_scene(path, &shared->progress);
                make_mesh_path_absolute(out.scene->scene, path);
            } else
                out.mesh = stone::load_mesh(path, &shared->progress);
        } catch (const std::exception& e) {
            out.error = e.what();
            out.scene.reset();
            out.mesh.reset();
        }
        shared->done = true;
    });
    return true;
}

float AsyncLoad::progress() const {
    return shared_ ? shared_->progress.fraction.load() : 0.0f;
}

void AsyncLoad::cancel() {
    if (shared_) shared_->progress.cancel = true;
}

std::optional<LoadOutcome> AsyncLoad::poll() {
    if (!thread_.joinable() || !shared_->done) return std::nullopt;
    thread_.join();
    LoadOutcome out = std::move(shared_->outcome);
    shared_.reset();
    return out;
}

}  // namespace lab
