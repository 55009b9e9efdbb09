#include "render_worker.h"

#include "presets.h"
#include "stone/model/error.h"

namespace lab {

RenderWorker::RenderWorker() : thread_([this] { run(); }) {}

RenderWorker::~RenderWorker() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
}

void RenderWorker::submit(RenderJob job) {
    {
        std::lock_guard lock(mutex_);
        // A newer job replaces a pending one, but keeps the thumbnails that one asked for.
        if (hasPending_ && pending_.thumbnails && !job.thumbnails) {
            job.thumbnails = pending_.thumbnails;
            job.thumbnailWidth = pending_.thumbnailWidth;
            job.thumbnailHeight = pending_.thumbnailHeight;
        }
        pending_ = std::move(job);
        hasPending_ = true;
    }
    wake_.notify_one();
}

bool RenderWorker::take(RenderedFrame& out) {
    std::lock_guard lock(mutex_);
    if (!hasFinished_) return false;
    out = std::move(finished_);
    hasFinished_ = false;
    return true;
}

bool RenderWorker::busy() const {
    std::lock_guard lock(mutex_);
    return hasPending_ || drawing_;
}

void RenderWorker::run() {
    stone::Renderer renderer;
    stone::Frame drawn, compared;
    app::MeshShares shares;
    for (;;) {
        RenderJob job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return stop_ || hasPending_; });
            if (stop_) return;
            job = std::move(pending_);
            hasPending_ = false;
            drawing_ = true;
        }
        RenderedFrame frame;
        frame.version = job.version;
        frame.camera = job.scene.camera;
        frame.width = job.settings.width;
        frame.height = job.settings.height;
        frame.renderScale = job.settings.renderScale;
        frame.supersample = job.settings.supersample;
        try {
            job.scene.mesh = shares.get(job.scene.mesh, job.meshShare);
            frame.stats = renderer.render(job.scene, job.settings,
                                          {.views = job.views,
                                           .thumbnails = job.thumbnails,
                                           .thumbnailWidth = job.thumbnailWidth,
                                           .thumbnailHeight = job.thumbnailHeight,
                                           .inspect = job.inspect},
                                          drawn);
            frame.inspection = drawn.inspection;
            frame.views = std::move(drawn.views);
            frame.thumbnails = std::move(drawn.thumbnails);
            if (job.thumbnails) frame.thumbnailsVersion = job.version;
            if (job.compare) {
                job.compare->scene.mesh =
                    shares.get(job.compare->scene.mesh, job.compare->meshShare);
                const stone::RenderStats b =
                    renderer.render(job.compare->scene, job.compare->settings, {}, compared);
                frame.compared = true;
                frame.compareView = std::move(compared.views[int(stone::View::Color)]);
                const stone::Image8& a = frame.views[int(stone::View::Color)];
                frame.difference = stone::error_heatmap(a, frame.compareView);
                frame.compareError = stone::compare_images(a, frame.compareView);
                frame.compareMs = b.times.totalMs;
            }
        } catch (const std::exception& e) {
            frame.error = e.what();
        }
        {
            std::lock_guard lock(mutex_);
            // Replacing a frame the UI has not taken: keep its thumbnails if this one has none.
            if (hasFinished_ && !frame.thumbnailsVersion && finished_.thumbnailsVersion) {
                frame.thumbnails = std::move(finished_.thumbnails);
                frame.thumbnailsVersion = finished_.thumbnailsVersion;
            }
            finished_ = std::move(frame);
            hasFinished_ = true;
            drawing_ = false;
        }
    }
}

}  // namespace lab
