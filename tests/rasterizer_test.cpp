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

TEST(Rasterizer, IntegerTranslationShiftsCoverageExactly) {
    const int w = 40, h = 40;
    const std::vector<double> tri = {3.3, 4.1, 17.9, 6.2, 8.05, 19.7};
    auto draw = [&](int dx, int dy) {
        return covered(run_stages({at_pixel(tri[0] + dx, tri[1] + dy, w, h),
                                   at_pixel(tri[4] + dx, tri[5] + dy, w, h),
                                   at_pixel(tri[2] + dx, tri[3] + dy, w, h)},
                                  w, h)
                           .fb);
    };
    const auto base = draw(0, 0);
    ASSERT_GT(base.size(), 50u);
    for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 3}, std::pair{7, 5}}) {
        std::set<std::pair<int, int>> shifted;
        for (auto [x, y] : base) shifted.insert({x + dx, y + dy});
        EXPECT_EQ(draw(dx, dy), shifted) << dx << "," << dy;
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

}  // namespace
}  // namespace stone
