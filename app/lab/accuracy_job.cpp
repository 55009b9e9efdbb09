#include "accuracy_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "stone/accuracy.h"
#include "stone/quality.h"

namespace lab {

namespace {

AccuracyResult measure(stone::Scene scene, stone::RenderSettings settings, float timeSeconds, int w,
                       int h) {
    AccuracyResult result;
    result.width = w;
    result.height = h;
    try {
        stone::Renderer renderer;
        const auto one = [&](const std::string& name, const stone::Scene& s,
                             stone::RenderSettings r, bool heatmap) {
            r.width = w;
            r.height = h;
            r.timeSeconds = timeSeconds;
            const stone::RungMeasurement m =
                stone::measure_rung(renderer, s, r, 3, stone::reference_for(s, r));
            result.rows.push_back({name, m.medianMs, std::min(m.error.psnrDb, 999.0), m.flip.mean});
            if (heatmap) result.heatmap = stone::flip_heatmap(m.flip);
        };
        one("current", scene, settings, true);
        for (const stone::QualityPreset& p : stone::quality_presets()) {
            stone::Scene s = scene;
            stone::RenderSettings r = settings;
            stone::apply_quality_preset(p, s, r);
            one(p.name, s, r, false);
        }
    } catch (const std::exception& e) {
        result.error = e.what();
    }
    return result;
}

}  // namespace

void AccuracyJob::start(const stone::Scene& scene, const stone::RenderSettings& settings,
                        float timeSeconds, int viewWidth, int viewHeight) {
    if (running()) return;
    const int w = std::clamp(viewWidth, 1, 480);
    const int h = std::max(1, int(std::lround(double(w) * viewHeight / std::max(1, viewWidth))));
    future_ = std::async(std::launch::async, measure, scene, settings, timeSeconds, w, h);
}

bool AccuracyJob::take(AccuracyResult& out) {
    if (!future_.valid() || future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return false;
    out = future_.get();
    return true;
}

}  // namespace lab
