#include "stone/measure/accuracy.h"

#include <algorithm>
#include <vector>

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
