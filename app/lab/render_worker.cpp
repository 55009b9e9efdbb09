#include "render_worker.h"

#include <chrono>

#include "stone/error.h"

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
    stone::Framebuffer framebuffer;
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
        try {
            for (int v = 0; v < kViewCount; ++v)
                if ((job.views | job.thumbnails) & (1u << v))
                    job.settings.debugBuffers |= stone::buffer_for_view(stone::View(v));
            frame.stats = renderer.render(job.scene, job.settings, framebuffer);
            const auto start = std::chrono::steady_clock::now();
            for (int v = 0; v < kViewCount; ++v) {
                if (job.views & (1u << v))
                    frame.views[v] = stone::resolve(framebuffer, stone::View(v));
                if (job.thumbnails & (1u << v))
                    frame.thumbnails[v] = stone::resolve(framebuffer, stone::View(v),
                                                         job.thumbnailWidth, job.thumbnailHeight);
            }
            if (job.thumbnails) frame.thumbnailsVersion = job.version;
            frame.resolveMs =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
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
