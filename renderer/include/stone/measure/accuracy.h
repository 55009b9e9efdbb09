// One rung of the speed/accuracy ladder measured: its median frame time and its error against
// the reference renderer. Shared by `stonelab-cli accuracy` and the lab's accuracy panel.
#pragma once

#include <cstdint>
#include <vector>

#include "stone/measure/flip.h"
#include "stone/measure/image_metrics.h"
#include "stone/measure/reference_render.h"

namespace stone {

// The reference a setting is scored against: the scene's model in double precision (flat and
// Gouraud against per-sample Blinn-Phong, the model they approximate), with the setting's
// supersampling (1x or 4x4: a 2x2 rung is scored against 4x4, the closer to the true pixel).
Image8 reference_for(const Scene& scene, const RenderSettings& settings);

struct RungMeasurement {
    double medianMs = 0.0;  // of `frames` renders after one warm-up
    Image8 image;           // the rung's colour output
    ImageError error;       // against the reference
    FlipResult flip;        // against the reference
};

// Renders with the star field off (the reference draws none).
RungMeasurement measure_rung(Renderer& renderer, const Scene& scene, const RenderSettings& settings,
                             int frames, const Image8& reference);

// A rung of the ladder to time: the renderer that draws it (rungs may share one), its scene and
// settings.
struct TimedRung {
    Renderer* renderer = nullptr;
    Scene scene;
    RenderSettings settings;
};

// Untimed frames each rung draws before its timed ones in a round: for at least this long (and at
// least one). One frame of a 0.1 ms rung did not bring its data back into the caches and its
// pool's thread, asleep since the last round, back to speed.
inline constexpr double kRungWarmUpMs = 2.0;

// Each rung's figure per round: `rounds` rounds over all rungs in turn, each rung drawing untimed
// frames for kRungWarmUpMs then `frames` timed ones (a round's figure is their median). Rungs
// interleaved so that a slow spell of the host falls on every rung alike. [rung][round].
std::vector<std::vector<double>> time_interleaved(const std::vector<TimedRung>& rungs, int frames,
                                                  int rounds);

// A rung's speed-up on another (the base), from their figures of the same rounds: the base's over
// the rung's, round by round, then the median and the 25th and 75th percentile of those ratios.
// Two rungs of one round ran milliseconds apart, so the ratio holds through the host's slow
// spells that move each one's own median.
struct SpeedUp {
    double median = 0.0, p25 = 0.0, p75 = 0.0;
};
SpeedUp speed_up(const std::vector<double>& baseRounds, const std::vector<double>& rounds);

// What back-face culling saves on a scene: frames with it and without it, alternating (so drift
// in the host's speed falls on both alike), after one warm-up of each.
struct CullingGain {
    double onMs = 0.0;                 // median frame time with culling
    double offMs = 0.0;                // and without
    std::uint64_t culled = 0;          // triangles culled with it on
    std::uint64_t pixelsShadedOn = 0;  // pixels shaded with it on
    std::uint64_t pixelsShadedOff = 0;
};

CullingGain measure_culling_gain(Renderer& renderer, const Scene& scene,
                                 const RenderSettings& settings, int rounds);

}  // namespace stone
