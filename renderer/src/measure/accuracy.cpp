#include "stone/measure/accuracy.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "stone/measure/ladder_plot.h"

namespace stone {

Image8 reference_for(const Scene& scene, const RenderSettings& settings) {
    return render_reference(scene, settings, settings.supersample > 1 ? 4 : 1);
}

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::vector<std::vector<double>> time_interleaved(const std::vector<TimedRung>& rungs, int frames,
                                                  int rounds) {
    using Clock = std::chrono::steady_clock;
    std::vector<std::vector<double>> figures(rungs.size());
    Frame frame;
    for (int round = 0; round < rounds; ++round)
        for (std::size_t i = 0; i < rungs.size(); ++i) {
            const TimedRung& r = rungs[i];
            const Clock::time_point warm = Clock::now();
            do r.renderer->render(r.scene, r.settings, FrameRequest{}, frame);
            while (std::chrono::duration<double, std::milli>(Clock::now() - warm).count() <
                   kRungWarmUpMs);
            std::vector<double> ms;
            for (int f = 0; f < std::max(frames, 1); ++f)
                ms.push_back(
                    r.renderer->render(r.scene, r.settings, FrameRequest{}, frame).times.totalMs);
            figures[i].push_back(median(ms));
        }
    return figures;
}

SpeedUp speed_up(const std::vector<double>& baseRounds, const std::vector<double>& rounds) {
    std::vector<double> ratios;
    for (std::size_t k = 0; k < std::min(baseRounds.size(), rounds.size()); ++k)
        ratios.push_back(baseRounds[k] / rounds[k]);
    if (ratios.empty()) return {};
    return {quantile(ratios, 0.5), quantile(ratios, 0.25), quantile(ratios, 0.75)};
}

CullingGain measure_culling_gain(Renderer& renderer, const Scene& scene,
                                 const RenderSettings& settings, int rounds) {
    RenderSettings on = settings, off = settings;
    on.backfaceCulling = true;
    off.backfaceCulling = false;
    Frame frame;
    CullingGain gain;
    const RenderStats warmOn = renderer.render(scene, on, FrameRequest{}, frame);
    const RenderStats warmOff = renderer.render(scene, off, FrameRequest{}, frame);
    gain.culled = warmOn.trianglesCulled;
    gain.pixelsShadedOn = warmOn.pixelsShaded;
    gain.pixelsShadedOff = warmOff.pixelsShaded;
    std::vector<double> msOn, msOff;
    for (int i = 0; i < std::max(rounds, 1); ++i) {
        msOn.push_back(renderer.render(scene, on, FrameRequest{}, frame).times.totalMs);
        msOff.push_back(renderer.render(scene, off, FrameRequest{}, frame).times.totalMs);
    }
    gain.onMs = median(msOn);
    gain.offMs = median(msOff);
    return gain;
}

RungMeasurement measure_rung(Renderer& renderer, const Scene& scene, const RenderSettings& settings,
                             int frames, const Image8& reference) {
    Scene withoutStars = scene;  // the reference draws none
    withoutStars.stars.enabled = false;
    Frame frame;
    renderer.render(withoutStars, settings, FrameRequest{}, frame);  // warm-up
    std::vector<double> ms;
    for (int i = 0; i < std::max(frames, 1); ++i)
        ms.push_back(renderer.render(withoutStars, settings, FrameRequest{}, frame).times.totalMs);
    RungMeasurement m;
    m.medianMs = median(ms);
    m.image = std::move(frame.views[int(View::Color)]);
    m.error = compare_images(reference, m.image);
    m.flip = flip(reference, m.image);
    return m;
}

}  // namespace stone
