// Coverage: 16.8 snapping, integer edge functions and the top-left rule make shared edges
// watertight: every pixel centre is covered by exactly one of the triangles that share an edge.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "stage_harness.h"

namespace stone {
namespace {

using test::at_pixel;
using test::run_stages;

std::set<std::pair<int, int>> covered(const Framebuffer& fb) {
    std::set<std::pair<int, int>> s;
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x)
            if (fb.overdraw[std::size_t(y) * fb.width + x]) s.insert({x, y});
    return s;
}

TEST(Rasterizer, TwoTrianglesSharingADiagonalCoverTheSquareOnce) {
    // A 5x5 pixel square from (2, 2) to (7, 7): centres (2.5 .. 6.5) -> 25 pixels.
    const int w = 10, h = 10;
    const auto a = at_pixel(2, 2, w, h), b = at_pixel(7, 2, w, h), c = at_pixel(7, 7, w, h),
               d = at_pixel(2, 7, w, h);
    const auto r = run_stages({a, d, c, a, c, b}, w, h);
    int total = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int n = r.fb.overdraw[std::size_t(y) * w + x];
            const bool inside = x >= 2 && x < 7 && y >= 2 && y < 7;
            EXPECT_EQ(n, inside ? 1 : 0) << x << "," << y;
            total += n;
        }
    EXPECT_EQ(total, 25);
}

TEST(Rasterizer, TopLeftRuleOnPixelCentres) {
    // A right triangle whose edges pass exactly through pixel centres: (1.5, 1.5), (5.5, 1.5),
    // (1.5, 5.5). Its top edge (y = 1.5) and left edge (x = 1.5) own their centres; the
    // hypotenuse (x + y = 7) does not.
    const int w = 8, h = 8;
    const auto r = run_stages(
        {at_pixel(1.5, 1.5, w, h), at_pixel(1.5, 5.5, w, h), at_pixel(5.5, 1.5, w, h)}, w, h);
    std::set<std::pair<int, int>> expected;
    for (int y = 1; y <= 5; ++y)
        for (int x = 1; x <= 5; ++x)
            if ((x + 0.5) + (y + 0.5) < 7.0) expected.insert({x, y});
    EXPECT_EQ(covered(r.fb), expected);
}

TEST(Rasterizer, FanOfSliversCoversEveryInteriorPixelOnce) {
    // 200 thin triangles around one centre vertex, closing a polygon of radius 20 px.
    const int w = 48, h = 48;
    const double cx = 24.3, cy = 23.7, radius = 20.0;
    const int n = 200;
    std::vector<glm::vec4> corners;
    for (int i = 0; i < n; ++i) {
        const double a0 = 2.0 * M_PI * i / n, a1 = 2.0 * M_PI * (i + 1) / n;
        corners.push_back(at_pixel(cx, cy, w, h));
        corners.push_back(at_pixel(cx + radius * std::cos(a1), cy + radius * std::sin(a1), w, h));
        corners.push_back(at_pixel(cx + radius * std::cos(a0), cy + radius * std::sin(a0), w, h));
    }
    const auto r = run_stages(corners, w, h);
    int interior = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
            // Well inside the polygon (its edges are chords: stay clear of them).
            if (std::sqrt(dx * dx + dy * dy) < radius * std::cos(M_PI / n) - 0.5) {
                ASSERT_EQ(r.fb.overdraw[std::size_t(y) * w + x], 1) << x << "," << y;
                ++interior;
            }
            ASSERT_LE(r.fb.overdraw[std::size_t(y) * w + x], 1);
        }
    EXPECT_GT(interior, 1000);
}

TEST(Rasterizer, JitteredQuadGridIsWatertight) {
    // A 12x12 grid of quads over a 60x60 target; interior grid points jittered by up to 2 px.
    const int w = 60, h = 60, cells = 12;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-2.0, 2.0);
    std::vector<std::vector<glm::dvec2>> p(cells + 1, std::vector<glm::dvec2>(cells + 1));
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i) {
            const bool border = i == 0 || j == 0 || i == cells || j == cells;
            p[j][i] = {i * 5.0 + (border ? 0.0 : jitter(rng)),
                       j * 5.0 + (border ? 0.0 : jitter(rng))};
        }
    std::vector<glm::vec4> corners;
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            auto v = [&](int a, int b) { return at_pixel(p[b][a].x, p[b][a].y, w, h); };
            // Counter-clockwise on screen-y-up means (i,j) -> (i,j+1) -> (i+1,j+1) in y-down.
            corners.insert(corners.end(), {v(i, j), v(i, j + 1), v(i + 1, j + 1)});
            corners.insert(corners.end(), {v(i, j), v(i + 1, j + 1), v(i + 1, j)});
        }
    const auto r = run_stages(corners, w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            ASSERT_EQ(r.fb.overdraw[std::size_t(y) * w + x], 1) << x << "," << y;
}

// One triangle of the translation tests, in a 40x40 target, corners (x, y) in pixels, drawn
// shifted by (dx, dy) pixels.
constexpr int kShiftW = 40, kShiftH = 40;
const std::vector<double> kShiftTriangle = {3.3, 4.1, 17.9, 6.2, 8.05, 19.7};
std::set<std::pair<int, int>> draw_shifted(double dx, double dy) {
    const std::vector<double>& t = kShiftTriangle;
    return covered(run_stages({at_pixel(t[0] + dx, t[1] + dy, kShiftW, kShiftH),
                               at_pixel(t[4] + dx, t[5] + dy, kShiftW, kShiftH),
                               at_pixel(t[2] + dx, t[3] + dy, kShiftW, kShiftH)},
                              kShiftW, kShiftH)
                       .fb);
}

TEST(Rasterizer, IntegerTranslationShiftsCoverageExactly) {
    const auto base = draw_shifted(0, 0);
    ASSERT_GT(base.size(), 50u);
    for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 3}, std::pair{7, 5}}) {
        std::set<std::pair<int, int>> shifted;
        for (auto [x, y] : base) shifted.insert({x + dx, y + dy});
        EXPECT_EQ(draw_shifted(dx, dy), shifted) << dx << "," << dy;
    }
}

TEST(Rasterizer, ZeroAreaAfterSnappingIsDropped) {
    const int w = 16, h = 16;
    // Three collinear points, and a triangle thinner than 1/256 px.
    const auto r =
        run_stages({at_pixel(1, 1, w, h), at_pixel(5, 5, w, h), at_pixel(9, 9, w, h),
                    at_pixel(1, 1, w, h), at_pixel(9, 1.001, w, h), at_pixel(9, 1, w, h)},
                   w, h);
    EXPECT_TRUE(r.triangles.empty());
    for (std::uint16_t c : r.fb.overdraw) ASSERT_EQ(c, 0);
}

// A grid of quads rotated by 17 degrees about the target's centre, drawn additively (the overdraw
// count): inside the grid no pixel is covered twice and none is missed.
TEST(Rasterizer, RotatedQuadGridIsWatertight) {
    const int w = 80, h = 80, cells = 10;
    const double angle = 17.0 * 3.14159265358979 / 180.0, c = std::cos(angle), sn = std::sin(angle);
    const auto at = [&](int i, int j) {
        const double x = (i - cells / 2) * 9.0, y = (j - cells / 2) * 9.0;
        return at_pixel(40.0 + c * x - sn * y, 40.0 + sn * x + c * y, w, h);
    };
    std::vector<glm::vec4> corners;
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            corners.insert(corners.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
            corners.insert(corners.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
        }
    const auto r = run_stages(corners, w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int n = r.fb.overdraw[std::size_t(y) * w + x];
            ASSERT_LE(n, 1) << x << "," << y;
            // The pixel centre in the grid's own frame: clearly inside the 90 x 90 grid -> covered,
            // clearly outside -> not (within 0.01 px of its border either may hold).
            const double px = x + 0.5 - 40.0, py = y + 0.5 - 40.0;
            const double gx = c * px + sn * py, gy = -sn * px + c * py;
            const double inside = 45.0 - std::max(std::fabs(gx), std::fabs(gy));
            if (inside > 0.01) {
                ASSERT_EQ(n, 1) << x << "," << y;
            }
            if (inside < -0.01) {
                ASSERT_EQ(n, 0) << x << "," << y;
            }
        }
}

// Sub-pixel translations move coverage only where the 16.8 grid says: a shift smaller than half a
// subpixel leaves every snapped vertex (and so the coverage) unchanged; a shift of whole
// subpixels changes it exactly as the shifted integer edge functions predict.
TEST(Rasterizer, SubpixelTranslationMovesCoverageOnlyOnTheGrid) {
    const int w = kShiftW, h = kShiftH;
    const std::vector<double>& tri = kShiftTriangle;
    // Coverage by the rule itself, on the snapped vertices shifted by whole subpixels.
    auto rule = [&](int sx, int sy) {
        std::int64_t X[3], Y[3];
        const int order[3][2] = {{0, 1}, {4, 5}, {2, 3}};
        for (int k = 0; k < 3; ++k) {
            X[k] = std::llrint(tri[order[k][0]] * 256.0) + sx;
            Y[k] = std::llrint(tri[order[k][1]] * 256.0) + sy;
        }
        std::set<std::pair<int, int>> s;
        const auto edge = [&](int a, int b, std::int64_t px, std::int64_t py) {
            return (X[b] - X[a]) * (py - Y[a]) - (Y[b] - Y[a]) * (px - X[a]);
        };
        const std::int64_t area = edge(0, 1, X[2], Y[2]);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::int64_t px = x * 256 + 128, py = y * 256 + 128;
                const std::int64_t e[3] = {edge(1, 2, px, py), edge(2, 0, px, py),
                                           edge(0, 1, px, py)};
                bool in = true;
                for (int k = 0; k < 3; ++k) {
                    const int a = (k + 1) % 3, b = (k + 2) % 3;
                    const std::int64_t v = area < 0 ? -e[k] : e[k];
                    // Top-left rule in the rasterizer's orientation (positive area).
                    std::int64_t dx = X[b] - X[a], dy = Y[b] - Y[a];
                    if (area < 0) dx = -dx, dy = -dy;
                    const bool topLeft = (dy == 0 && dx > 0) || dy < 0;
                    in = in && (v > 0 || (v == 0 && topLeft));
                }
                if (in) s.insert({x, y});
            }
        return s;
    };
    const auto base = draw_shifted(0, 0);
    ASSERT_GT(base.size(), 50u);
    EXPECT_EQ(base, rule(0, 0));
    EXPECT_EQ(draw_shifted(0.4 / 256.0, -0.3 / 256.0), base);
    for (int step : {1, 5, 37, 128})
        EXPECT_EQ(draw_shifted(step / 256.0, 0.0), rule(step, 0)) << step;
}

// Needles and near-zero w: a 4000 x 0.001 pixel needle snaps to (almost) nothing and never covers
// a pixel twice; a corner at w = 1e-30 or with x = 30000 w is clipped to something well formed.
TEST(Rasterizer, NeedlesAndExtremeWStayWellFormed) {
    const int w = 4096, h = 16;
    const auto needle = run_stages(
        {at_pixel(20.0, 8.3, w, h), at_pixel(4020.0, 8.3005, w, h), at_pixel(20.0, 8.301, w, h)}, w,
        h);
    int total = 0;
    for (std::uint16_t n : needle.fb.overdraw) {
        ASSERT_LE(n, 1);
        total += n;
    }
    EXPECT_LE(total, 4000);
    for (const glm::vec4 corner :
         {glm::vec4(0.2f, 0.3f, 0.0f, 1e-30f), glm::vec4(30000.0f * 2.0f, 0.5f, 0.0f, 2.0f),
          glm::vec4(-30000.0f, -30000.0f, 0.0f, 1.0f)}) {
        const auto r = run_stages(
            {glm::vec4(-0.5f, -0.5f, 0.0f, 1.0f), glm::vec4(0.5f, -0.5f, 0.0f, 1.0f), corner}, 64,
            64);
        for (const RasterTriangle& t : r.triangles)
            for (int k = 0; k < 3; ++k) {
                EXPECT_TRUE(std::isfinite(t.invW[k]) && t.invW[k] > 0.0f);
                EXPECT_LE(std::abs(t.x[k]), (64 + kGuardBandPixels) * kSubpixelOne);
            }
        for (std::uint16_t n : r.fb.overdraw) ASSERT_LE(n, 1);
    }
}

}  // namespace
}  // namespace stone
