#include "accuracy_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "presets.h"
#include "stone/measure/accuracy.h"
#include "stone/measure/ladder_plot.h"
#include "stone/measure/quality.h"

namespace lab {

namespace {

constexpr int kRounds = 7;  // timing rounds, each one timed frame of every rung in turn

AccuracyResult measure(stone::Scene scene, stone::RenderSettings settings, float meshShare,
                       float timeSeconds, int w, int h) {
    AccuracyResult result;
    result.width = w;
    result.height = h;
    try {
        struct Rung {
            std::string name;
            stone::Scene scene;
            stone::RenderSettings settings;
        };
        std::vector<Rung> rungs{{"current", scene, settings}};
        rungs[0].scene.mesh = app::mesh_at_share(scene.mesh, meshShare);
        for (const stone::QualityPreset& p : stone::quality_presets()) {
            Rung r{p.name, scene, settings};
            app::apply_preset(p, r.scene, r.settings);
            rungs.push_back(std::move(r));
        }
        stone::Renderer renderer;
        std::vector<stone::LadderPoint> points;
        for (Rung& r : rungs) {
            r.settings.width = w;
            r.settings.height = h;
            r.settings.timeSeconds = timeSeconds;
            r.scene.stars.enabled = false;  // as measure_rung draws it (the reference has none)
            const stone::RungMeasurement m = stone::measure_rung(
                renderer, r.scene, r.settings, 1, stone::reference_for(r.scene, r.settings));
            result.rows.push_back({r.name, 0.0, 0.0, std::min(m.error.psnrDb, 999.0), m.flip.mean});
            if (points.empty()) result.heatmap = stone::flip_heatmap(m.flip);
            stone::LadderPoint& p = points.emplace_back();
            p.name = r.name;
            p.error = m.flip.mean;
        }
        // Interleaved, so a change in the host's speed touches every rung alike.
        std::vector<stone::TimedRung> timed;
        for (const Rung& r : rungs) timed.push_back({&renderer, r.scene, r.settings});
        const std::vector<std::vector<double>> ms = stone::time_interleaved(timed, 1, kRounds);
        std::size_t balanced = 0;
        for (std::size_t i = 0; i < rungs.size(); ++i)
            if (rungs[i].name == "balanced") balanced = i;
        for (std::size_t i = 0; i < rungs.size(); ++i) {
            stone::set_times(points[i], ms[i]);
            result.rows[i].ms = points[i].medianMs;
            result.rows[i].speedUp = stone::speed_up(ms[balanced], ms[i]).median;
        }
        stone::judge_ladder(points);
        result.plot = stone::ladder_plot(points, "mean FLIP against the reference");
    } catch (const std::exception& e) {
        result.error = e.what();
    }
    return result;
}

}  // namespace

void AccuracyJob::start(const stone::Scene& scene, const stone::RenderSettings& settings,
                        float meshShare, float timeSeconds, int viewWidth, int viewHeight) {
    if (running()) return;
    const int w = std::clamp(viewWidth, 1, 480);
    const int h = std::max(1, int(std::lround(double(w) * viewHeight / std::max(1, viewWidth))));
    future_ =
        std::async(std::launch::async, measure, scene, settings, meshShare, timeSeconds, w, h);
}

bool AccuracyJob::take(AccuracyResult& out) {
    if (!future_.valid() || future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return false;
    out = future_.get();
    return true;
}

}  // namespace lab
