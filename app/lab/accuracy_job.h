// The lab's accuracy measurement, off the UI thread: the current settings and each preset against
// the reference renderer, at a reduced size (the reference is slow on purpose), timed in
// interleaved rounds and judged and plotted as `stonelab-cli accuracy` does.
#pragma once

#include <future>
#include <string>
#include <vector>

#include "stone/model/scene.h"
#include "stone/pipeline/render.h"
#include "stone/pipeline/resolve.h"

namespace lab {

struct AccuracyRow {
    std::string name;
    double ms;       // the median of the timing rounds
    double speedUp;  // on the balanced preset, round by round (stone::speed_up)
    double psnrDb, flipMean;
};

struct AccuracyResult {
    int width = 0, height = 0;
    std::vector<AccuracyRow> rows;  // "current", then each preset
    stone::Image8 heatmap;          // FLIP of the current settings
    stone::Image8 plot;             // time against FLIP, judged (stone::ladder_plot)
    std::string error;              // set when the measurement failed
};

class AccuracyJob {
  public:
    // Starts measuring copies of `scene` (its mesh drawn at meshShare of its triangles) and
    // `settings` at up to 480 pixels wide, keeping the aspect of viewWidth x viewHeight; the
    // presets draw their own share of the whole mesh. Ignored while a measurement runs.
    void start(const stone::Scene& scene, const stone::RenderSettings& settings, float meshShare,
               float timeSeconds, int viewWidth, int viewHeight);
    bool running() const { return future_.valid(); }
    // The finished measurement, once (false while running or when none was started).
    bool take(AccuracyResult& out);

  private:
    std::future<AccuracyResult> future_;
};

}  // namespace lab
