// Clipping: near plane always, guard band for x/y; nothing behind the eye survives.
#include <gtest/gtest.h>

#include "stage_harness.h"

namespace stone {
namespace {

using test::run_stages;

constexpr int kW = 64, kH = 64;
constexpr float kNear = 0.01f;  // run_stages' near plane

// Every triangle that reaches the rasterizer has positive 1/w from vertices at w >= near and
// snapped coordinates inside the guard band.
void expect_well_formed(const test::StageResult& r) {
    for (const RasterTriangle& t : r.triangles)
        for (int k = 0; k < 3; ++k) {
            EXPECT_GT(t.invW[k], 0.0f);
            EXPECT_LE(t.invW[k], 1.0f / kNear * 1.0001f);
            EXPECT_LE(std::abs(t.x[k]), (kW + kGuardBandPixels) * kSubpixelOne);
            EXPECT_LE(std::abs(t.y[k]), (kH + kGuardBandPixels) * kSubpixelOne);
            EXPECT_GE(t.z[k], 0.0f);
            EXPECT_LE(t.z[k], 1.0f);
        }
}

TEST(PrimitiveSetup, AllVerticesBehindTheEyeIsDropped) {
    const auto r = run_stages(
        {{-0.5f, -0.5f, 0.0f, -1.0f}, {0.5f, -0.5f, 0.0f, -1.0f}, {0.0f, 0.5f, 0.0f, -2.0f}}, kW,
        kH);
    EXPECT_TRUE(r.triangles.empty());
    EXPECT_EQ(r.counts.dropped, 1u);
    for (std::uint16_t c : r.fb.overdraw) ASSERT_EQ(c, 0);
}

TEST(PrimitiveSetup, OneVertexBehindIsClippedToAQuad) {
    // Two vertices in front (w = 1), one behind (w = -1): the near plane cuts off a corner and
    // leaves a quad, drawn as two triangles.
    const auto r = run_stages(
        {{-0.5f, -0.5f, 0.0f, 1.0f}, {0.5f, -0.5f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f, -1.0f}}, kW, kH);
    EXPECT_EQ(r.counts.clipped, 1u);
    EXPECT_EQ(r.counts.drawn, 1u);
    EXPECT_EQ(r.triangles.size(), 2u);
    expect_well_formed(r);
}

TEST(PrimitiveSetup, TwoVerticesBehindIsClippedToATriangle) {
    const auto r = run_stages(
        {{-0.5f, -0.5f, 0.0f, 1.0f}, {0.5f, -0.5f, 0.0f, -1.0f}, {0.0f, 0.5f, 0.0f, -1.0f}}, kW,
        kH);
    EXPECT_EQ(r.counts.clipped, 1u);
    EXPECT_EQ(r.triangles.size(), 1u);
    expect_well_formed(r);
}

TEST(PrimitiveSetup, ThreeInFrontIsNotClipped) {
    const auto r = run_stages(
        {{-0.5f, -0.5f, 0.0f, 1.0f}, {0.5f, -0.5f, 0.0f, 1.0f}, {0.0f, 0.5f, 0.0f, 1.0f}}, kW, kH);
    EXPECT_EQ(r.counts.clipped, 0u);
    EXPECT_EQ(r.triangles.size(), 1u);
}

TEST(PrimitiveSetup, HugeTrianglesAreClippedToTheGuardBand) {
    // Vertices at 1e5 to 1e12 NDC units: far beyond what 16.8 fixed point can hold. (Clipping
    // runs in double precision; beyond ~1e15 the clipped positions lose all precision.)
    for (float extent : {1e5f, 1e7f, 1e12f}) {
        const auto r = run_stages({{-extent, -extent, 0.0f, 1.0f},
                                   {extent, -extent, 0.0f, 1.0f},
                                   {0.0f, extent, 0.0f, 1.0f}},
                                  kW, kH);
        EXPECT_EQ(r.counts.clipped, 1u) << extent;
        EXPECT_FALSE(r.triangles.empty()) << extent;
        expect_well_formed(r);
        // The triangle contains the whole viewport: every pixel covered exactly once.
        for (std::uint16_t c : r.fb.overdraw) ASSERT_EQ(c, 1) << extent;
    }
}

// The 4-subpixel-bit rung snaps to every 16th point of the 16.8 grid (the nearest one); 8 bits
// to the nearest 1/256 pixel.
TEST(PrimitiveSetup, SubpixelBitsSetTheSnappingGrid) {
    const double px[3][2] = {{10.03, 5.3}, {40.71, 6.1}, {20.2, 50.93}};
    std::vector<glm::vec4> corners;
    for (const auto& p : px) corners.push_back(test::at_pixel(p[0], p[1], kW, kH));
    for (int bits : {8, 4}) {
        const auto r = run_stages(corners, kW, kH, false, nullptr, 0.01f, bits);
        ASSERT_EQ(r.triangles.size(), 1u);
        const RasterTriangle& t = r.triangles[0];
        const int step = kSubpixelOne >> bits;
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(t.x[k] % step, 0) << bits;
            EXPECT_EQ(t.y[k] % step, 0) << bits;
            // Every corner lies within half a grid step of one of the exact positions.
            double best = 1e9;
            for (const auto& p : px)
                best = std::min(
                    best, std::hypot(t.x[k] - p[0] * kSubpixelOne, t.y[k] - p[1] * kSubpixelOne));
            EXPECT_LE(best, step * 0.5 * std::sqrt(2.0) + 0.01) << bits;
        }
    }
}

TEST(PrimitiveSetup, NonFiniteTrianglesAreDropped) {
    const auto r = run_stages({{NAN, 0.0f, 0.0f, 1.0f},
                               {0.5f, -0.5f, 0.0f, 1.0f},
                               {0.0f, 0.5f, 0.0f, 1.0f},
                               {INFINITY, 0.0f, 0.0f, 1.0f},
                               {0.5f, -0.5f, 0.0f, 1.0f},
                               {0.0f, 0.5f, 0.0f, 1.0f}},
                              kW, kH);
    EXPECT_TRUE(r.triangles.empty());
    EXPECT_EQ(r.counts.dropped, 2u);
}

TEST(PrimitiveSetup, BackFacesAreCulledOnlyWhenAsked) {
    // Clockwise in NDC = back-facing.
    const std::vector<glm::vec4> cw = {
        {-0.5f, -0.5f, 0.0f, 1.0f}, {0.0f, 0.5f, 0.0f, 1.0f}, {0.5f, -0.5f, 0.0f, 1.0f}};
    EXPECT_EQ(run_stages(cw, kW, kH, true).counts.culled, 1u);
    EXPECT_EQ(run_stages(cw, kW, kH, false).counts.drawn, 1u);
    const std::vector<glm::vec4> ccw = {cw[0], cw[2], cw[1]};
    EXPECT_EQ(run_stages(ccw, kW, kH, true).counts.drawn, 1u);
}

// Found by fuzzing: clip-space vertices 1e22 and 1e26 away beside one at w = 3, cut by the far
// plane. Interpolating from the far vertex lost the intersection to rounding (w cancelled to 0,
// 1/w = inf, NaN colours); every vertex must still land in front of the near plane.
TEST(PrimitiveSetup, FarPlaneCutNextToAHugeVertexKeepsWPositive) {
    const auto r = run_stages({{2.20433e12f, -7.99842e7f, 6.97785e22f, 6.97087e22f},
                               {8.07567e-36f, 219.907f, 2.90285f, 2.9999f},
                               {1.33366e-19f, -1.52511e38f, 1.43653e26f, 1.43509e26f}},
                              kW, kH);
    expect_well_formed(r);
}

// Found by fuzzing: edges between points at 1e30 cut by the guard band land 1e14 off the plane
// even in double, and the snapped coordinates overflowed int32 (undefined behaviour: the
// UBSan build of this test aborts without the fix; the release build then culls or drops the
// garbage triangle silently). The fuzzer's triangle and camera, exact floats: clipped vertices
// must stay in the band.
TEST(PrimitiveSetup, GuardBandCutsBetweenHugeVerticesStayInTheBand) {
    Camera camera;
    camera.eye = {0.0f, 0.0f, 3.0f};
    camera.target = {0.0f, 0.0f, 0.0f};
    const glm::mat4 clipFromWorld = clip_from_view(camera, 48.0f / 32.0f) * view_from_world(camera);
    const std::vector<glm::vec4> world = {{-0x1.9e84bcp-92f, -0x1.93e466p+99f, 0.5f, 1.0f},
                                          {100000.0f, 3.0f, -0x1.93e594p+99f, 1.0f},
                                          {0.0f, 0x1.93e594p+99f, -1.0f, 1.0f}};
    for (bool cull : {true, false}) {
        const auto r = run_stages(world, 48, 32, cull, &clipFromWorld, camera.nearPlane);
        for (const RasterTriangle& t : r.triangles)
            for (int k = 0; k < 3; ++k) {
                EXPECT_LE(std::abs(t.x[k]), (48 + kGuardBandPixels) * kSubpixelOne);
                EXPECT_LE(std::abs(t.y[k]), (32 + kGuardBandPixels) * kSubpixelOne);
            }
    }
}

}  // namespace
}  // namespace stone
