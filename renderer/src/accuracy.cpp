#include "stone/accuracy.h"

#include <algorithm>
#include <vector>

namespace stone {

Image8 reference_for(const Scene& scene, const RenderSettings& settings) {
    return render_reference(scene, settings, settings.supersample > 1 ? 4 : 1);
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
    std::sort(ms.begin(), ms.end());
    RungMeasurement m;
    const std::size_t n = ms.size();
    m.medianMs = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
    m.image = std::move(frame.views[int(View::Color)]);
    m.error = compare_images(reference, m.image);
    m.flip = flip(reference, m.image);
    return m;
}

}  // namespace stone
