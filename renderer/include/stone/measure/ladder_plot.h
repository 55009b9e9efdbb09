// The speed/accuracy ladder judged and drawn: which rungs make the Pareto front, which are
// dominated beyond the timing noise, and the plot of time against error. Shared by
// `stonelab-cli accuracy` and the lab's accuracy panel, so both show the same judgement and plot.
#pragma once

#include <string>
#include <vector>

#include "stone/model/image.h"

namespace stone {

struct LadderPoint {
    std::string name;
    double medianMs = 0.0;  // of the timing rounds
    double p25Ms = 0.0;     // the rounds' 25th and 75th percentiles: the interval
    double p75Ms = 0.0;
    double error = -1.0;  // mean FLIP against the reference; < 0: not comparable, not judged
    // Set by judge_ladder.
    bool pareto = false;
    std::string dominatedBy;    // a more accurate rung, faster beyond both intervals
    std::string withinNoiseOf;  // a more accurate rung, no slower beyond the intervals
};

// The q-quantile (0..1) of `v` (not empty), linear between order statistics.
double quantile(std::vector<double> v, double q);

// The point's time from its timing rounds' figures (not empty): their median and their 25th to
// 75th percentile.
void set_times(LadderPoint& point, const std::vector<double>& roundMs);

// A point is dominated when another is more accurate and faster beyond both intervals (its 75th
// percentile below this one's 25th); a more accurate point with a lower median inside the
// intervals leaves it "within noise" of that one. The rest make the Pareto front.
void judge_ladder(std::vector<LadderPoint>& points);

// Where ladder_plot draws each comparable point (error >= 0) and its label, in pixels of the
// 720x440 image: the marker's centre, its interval bar's ends, and the label's box (inclusive
// corners), beside the marker, or further off with a leader line to it where every place beside
// it was taken.
struct LadderLabel {
    std::string name;
    int x = 0, y = 0;                    // the marker's centre
    int barX0 = 0, barX1 = 0;            // the interval bar, on row y
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the label
    bool leader = false;
};
struct LadderLayout {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the plot's frame; every marker and label lies inside
    std::vector<LadderLabel> labels;
};
LadderLayout ladder_layout(const std::vector<LadderPoint>& points);

// 720x440: time and error on logarithmic axes (grids at 1, 2 and 5 of each decade, labelled);
// each comparable point with its interval as a bar and its label placed to overlap no other
// label, marker, bar or line of the front where there is room (ladder_layout); the front joined
// in green, its points green, dominated ones red, the others white. `errorAxis` names the error
// axis.
Image8 ladder_plot(const std::vector<LadderPoint>& points, const std::string& errorAxis);

// Text in 8-pixel-high strokes, top-left at (x, y); and filled rectangles (inclusive corners,
// clipped), in 0xRRGGBB: what the plot is drawn with, for captions beside it.
void draw_text(Image8& image, float x, float y, const std::string& text, std::uint32_t rgb);
void fill_rect(Image8& image, int x0, int y0, int x1, int y1, std::uint32_t rgb);

}  // namespace stone
