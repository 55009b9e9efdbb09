// The ladder's judgement (dominated only beyond the timing noise) and its plot's layout: log axes
// and labels that cover nothing else.
#include "stone/measure/ladder_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace stone {
namespace {

LadderPoint point(const std::string& name, double ms, double p25, double p75, double error) {
    LadderPoint p;
    p.name = name;
    p.medianMs = ms;
    p.p25Ms = p25;
    p.p75Ms = p75;
    p.error = error;
    return p;
}

const LadderPoint& named(const std::vector<LadderPoint>& points, const std::string& name) {
    return *std::find_if(points.begin(), points.end(),
                         [&](const LadderPoint& p) { return p.name == name; });
}

TEST(JudgeLadder, AMoreAccurateRungFasterBeyondBothIntervalsDominates) {
    std::vector<LadderPoint> points = {point("slow-and-rough", 2.0, 1.8, 2.2, 0.02),
                                       point("quick-and-fine", 1.0, 0.9, 1.1, 0.01)};
    judge_ladder(points);
    EXPECT_FALSE(named(points, "slow-and-rough").pareto);
    EXPECT_EQ(named(points, "slow-and-rough").dominatedBy, "quick-and-fine");
    EXPECT_TRUE(named(points, "quick-and-fine").pareto);
    EXPECT_TRUE(named(points, "quick-and-fine").dominatedBy.empty());
}

TEST(JudgeLadder, IntervalsThatOverlapLeaveARungWithinNoise) {
    // The finer rung's median is lower, but its 75th percentile reaches past the other's 25th.
    std::vector<LadderPoint> points = {point("rough", 1.0, 0.8, 1.2, 0.02),
                                       point("fine", 0.9, 0.7, 1.1, 0.01)};
    judge_ladder(points);
    const LadderPoint& rough = named(points, "rough");
    EXPECT_TRUE(rough.pareto);
    EXPECT_TRUE(rough.dominatedBy.empty());
    EXPECT_EQ(rough.withinNoiseOf, "fine");
}

TEST(JudgeLadder, AFasterRungIsNotDominatedByAMoreAccurateSlowerOne) {
    std::vector<LadderPoint> points = {point("fast", 0.5, 0.45, 0.55, 0.03),
                                       point("exact", 20.0, 19.0, 21.0, 0.0001)};
    judge_ladder(points);
    EXPECT_TRUE(named(points, "fast").pareto);
    EXPECT_TRUE(named(points, "fast").withinNoiseOf.empty());
    EXPECT_TRUE(named(points, "exact").pareto);
}

TEST(JudgeLadder, RungsWithoutAComparableErrorAreLeftOut) {
    // pbr is scored against another model's reference: it neither joins nor dominates.
    std::vector<LadderPoint> points = {point("pbr", 0.1, 0.09, 0.11, -1.0),
                                       point("balanced", 1.0, 0.9, 1.1, 0.01)};
    judge_ladder(points);
    EXPECT_FALSE(named(points, "pbr").pareto);
    EXPECT_TRUE(named(points, "balanced").pareto);
    EXPECT_TRUE(named(points, "balanced").dominatedBy.empty());
}

TEST(LadderLayout, BothAxesAreLogarithmic) {
    std::vector<LadderPoint> points = {point("a", 1.0, 1.0, 1.0, 0.001),
                                       point("b", 10.0, 10.0, 10.0, 0.01),
                                       point("c", 100.0, 100.0, 100.0, 0.1)};
    judge_ladder(points);
    const LadderLayout layout = ladder_layout(points);
    ASSERT_EQ(layout.labels.size(), 3u);
    const LadderLabel &a = layout.labels[0], &b = layout.labels[1], &c = layout.labels[2];
    // Each tenfold step is the same distance on both axes; more error is higher up.
    EXPECT_GT(b.x - a.x, 50);
    EXPECT_NEAR(c.x - b.x, b.x - a.x, 1);
    EXPECT_GT(a.y - b.y, 50);
    EXPECT_NEAR(b.y - c.y, a.y - b.y, 1);
}

bool overlap(int ax0, int ay0, int ax1, int ay1, int bx0, int by0, int bx1, int by1) {
    return ax0 <= bx1 && bx0 <= ax1 && ay0 <= by1 && by0 <= ay1;
}

TEST(LadderLayout, LabelsInACrowdCoverNoOtherLabelMarkerOrBar) {
    // Like a scene's rungs: a few apart, and many within a few pixels of balanced, which the
    // places beside their markers cannot all hold.
    std::vector<LadderPoint> points = {
        point("fast", 0.5, 0.4, 0.6, 0.005),         point("scale-25%", 1.5, 1.4, 1.6, 0.0045),
        point("scale-50%", 1.55, 1.5, 1.9, 0.0032),  point("lod-25%", 1.7, 1.65, 1.8, 0.0008),
        point("balanced", 2.3, 2.2, 3.0, 0.00047),   point("affine", 2.25, 2.1, 2.4, 0.00049),
        point("trilinear", 2.2, 2.0, 2.5, 0.00048),  point("nearest", 2.8, 2.6, 3.0, 0.00048),
        point("subpixel-4", 2.35, 2.3, 2.6, 0.0007), point("gouraud", 2.5, 2.4, 2.7, 0.0012),
        point("flat", 3.4, 3.3, 3.6, 0.0035),        point("fast-math", 2.6, 2.4, 3.0, 0.037),
        point("ss-2x2", 6.1, 5.9, 6.5, 0.0002),      point("exact", 19.8, 19.4, 21.2, 0.000001)};
    judge_ladder(points);
    const LadderLayout layout = ladder_layout(points);
    ASSERT_EQ(layout.labels.size(), points.size());
    bool anyLeader = false;
    for (std::size_t i = 0; i < layout.labels.size(); ++i) {
        const LadderLabel& l = layout.labels[i];
        SCOPED_TRACE(l.name);
        anyLeader |= l.leader;
        EXPECT_GE(l.x0, layout.x0);
        EXPECT_LE(l.x1, layout.x1);
        EXPECT_GE(l.y0, layout.y0);
        EXPECT_LE(l.y1, layout.y1);
        // Near enough to be read as its marker's.
        EXPECT_LT(std::abs((l.x0 + l.x1) / 2 - l.x) + std::abs((l.y0 + l.y1) / 2 - l.y), 200);
        for (std::size_t j = 0; j < layout.labels.size(); ++j) {
            const LadderLabel& o = layout.labels[j];
            EXPECT_FALSE(overlap(l.x0, l.y0, l.x1, l.y1, o.x - 3, o.y - 3, o.x + 3, o.y + 3))
                << "covers the marker of " << o.name;
            EXPECT_FALSE(overlap(l.x0, l.y0, l.x1, l.y1, o.barX0, o.y - 1, o.barX1, o.y + 1))
                << "covers the bar of " << o.name;
            if (j != i) {
                EXPECT_FALSE(overlap(l.x0, l.y0, l.x1, l.y1, o.x0, o.y0, o.x1, o.y1))
                    << "covers the label of " << o.name;
            }
        }
    }
    EXPECT_TRUE(anyLeader);  // the crowd needed some placed further off
}

TEST(LadderPlot, DrawsEachMarkerInItsJudgementsColour) {
    std::vector<LadderPoint> points = {point("slow-and-rough", 2.0, 1.8, 2.2, 0.02),
                                       point("quick-and-fine", 1.0, 0.9, 1.1, 0.01)};
    judge_ladder(points);
    const Image8 plot = ladder_plot(points, "error");
    const LadderLayout layout = ladder_layout(points);
    ASSERT_EQ(plot.width, 720);
    ASSERT_EQ(plot.height, 440);
    const auto rgb = [&](int x, int y) {
        const std::uint8_t* p = &plot.rgba[4 * (std::size_t(y) * plot.width + x)];
        return std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2];
    };
    EXPECT_EQ(rgb(layout.labels[0].x, layout.labels[0].y), 0xF04040u);  // dominated: red
    EXPECT_EQ(rgb(layout.labels[1].x, layout.labels[1].y), 0x40F060u);  // the front: green
}

}  // namespace
}  // namespace stone
