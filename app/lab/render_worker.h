// The lab's rasterizer thread. The UI submits the latest scene + settings (a newer job replaces a
// pending one) and picks up the last finished frame; it never waits for a render.
#pragma once

#include <array>
#include <condition_variable>
#include <cstdint>
#include <glm/vec2.hpp>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "stone/measure/image_metrics.h"
#include "stone/pipeline/render.h"
#include "stone/pipeline/resolve.h"

namespace lab {

using stone::kViewCount;

// The second side of a comparison: the same scene drawn another way, its colour view only.
struct CompareJob {
    stone::Scene scene;
    stone::RenderSettings settings;
    float meshShare = 1.0f;  // as RenderJob's
};

struct RenderJob {
    stone::Scene scene;
    stone::RenderSettings settings;
    std::uint32_t views = 0;       // stone::view_bit of every view to resolve at full size
    std::uint32_t thumbnails = 0;  // the same, for views resolved at thumbnail size
    int thumbnailWidth = 0;
    int thumbnailHeight = 0;
    std::optional<glm::ivec2> inspect;  // the pixel the inspector explains
    std::optional<CompareJob> compare;  // drawn after the job, with the same threads
    // The share of the scene's mesh drawn (level of detail): the worker decimates it, on its own
    // thread, and keeps the copy while the mesh and share stay.
    float meshShare = 1.0f;
    std::uint64_t version = 0;
};

struct RenderedFrame {
    std::uint64_t version = 0;  // of the job that made it; 0 = no frame yet
    stone::RenderStats stats;
    std::array<stone::Image8, kViewCount> views;       // empty where not asked for
    std::array<stone::Image8, kViewCount> thumbnails;  // the same, at thumbnail size
    // Version of the job whose thumbnails these are (an older one when this job asked for none
    // and replaced an untaken frame that had them); 0 = none.
    std::uint64_t thumbnailsVersion = 0;
    stone::Camera camera;  // as drawn, for gizmos and the wireframe overlay
    int width = 0;
    int height = 0;
    float renderScale = 1.0f;  // the job's settings, which the frame budget may have lowered
    int supersample = 1;
    stone::PixelInspection inspection;  // of the job's inspected pixel; else not inside
    // With a comparison: its colour view, the difference heatmap against this frame's colour
    // view, the error between them and its time (stats.times.totalMs does not include it).
    bool compared = false;
    stone::Image8 compareView;
    stone::Image8 difference;
    stone::ImageError compareError;
    double compareMs = 0.0;
    std::string error;  // set when the frame could not be drawn (e.g. an invalid camera)
};

class RenderWorker {
  public:
    RenderWorker();
    ~RenderWorker();
    RenderWorker(const RenderWorker&) = delete;
    RenderWorker& operator=(const RenderWorker&) = delete;

    void submit(RenderJob job);
    // Moves the newest finished frame into `out` if there is one the caller has not taken yet.
    bool take(RenderedFrame& out);
    // True while a job is pending or being drawn.
    bool busy() const;

  private:
    void run();

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    RenderJob pending_;
    bool hasPending_ = false;
    bool drawing_ = false;
    RenderedFrame finished_;
    bool hasFinished_ = false;
    bool stop_ = false;
    std::thread thread_;
};

}  // namespace lab
