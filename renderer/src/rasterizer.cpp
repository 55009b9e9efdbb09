// Rasterization and output merge, one screen tile at a time: integer edge functions on the 16.8
// snapped vertices with the top-left rule, perspective-correct barycentrics and the early depth
// test into the tile's visibility buffer; then the pixel stage for each visible pixel, with the
// colour and debug-buffer writes.
#include <algorithm>
#include <cmath>

#include "pipeline.h"
#include "pixel_stage.h"

namespace stone {

namespace {

struct Edge {
    std::int64_t stepX;  // change per pixel to the right
    std::int64_t stepY;  // change per pixel down
    std::int64_t bias;   // 0 on a top or left edge, -1 otherwise: pixels exactly on it belong to
                         // the neighbour (top-left rule)
};

// edge(a, b, p) = (b.x - a.x)(p.y - a.y) - (b.y - a.y)(p.x - a.x), >= 0 inside a triangle with
// positive area2. On the y-down screen, a top edge runs horizontally to the right (dy = 0,
// dx > 0) and a left edge runs upwards (dy < 0).
Edge make_edge(std::int32_t ax, std::int32_t ay, std::int32_t bx, std::int32_t by) {
    const std::int64_t dx = std::int64_t(bx) - ax;
    const std::int64_t dy = std::int64_t(by) - ay;
    const bool topLeft = (dy == 0 && dx > 0) || dy < 0;
    return {-dy * kSubpixelOne, dx * kSubpixelOne, topLeft ? 0 : -1};
}

std::int64_t edge_at(std::int32_t ax, std::int32_t ay, std::int32_t bx, std::int32_t by,
                     std::int64_t px, std::int64_t py) {
    return (std::int64_t(bx) - ax) * (py - ay) - (std::int64_t(by) - ay) * (px - ax);
}

// Edge values of up to kLanes pixels of a row, as doubles: they are integers below 2^49 (see
// kGuardBandPixels), which doubles hold exactly. Rounded to float they keep their sign, and
// w >= 1 still holds exactly when it held, so the inside test on the float values is the integer
// test; the barycentrics round as the integers would.
using Doubles = double __attribute__((vector_size(kLanes * sizeof(double))));

STONE_PACKET_CLONES
void rasterize_triangle(const RasterTriangle& t, int x0, int y0, int x1, int y1,
                        TileVisibility& tile, Framebuffer& fb) {
    const Edge e0 = make_edge(t.x[1], t.y[1], t.x[2], t.y[2]);
    const Edge e1 = make_edge(t.x[2], t.y[2], t.x[0], t.y[0]);
    const Edge e2 = make_edge(t.x[0], t.y[0], t.x[1], t.y[1]);
    const std::int64_t px = std::int64_t(x0) * kSubpixelOne + kSubpixelOne / 2;
    const std::int64_t py = std::int64_t(y0) * kSubpixelOne + kSubpixelOne / 2;
    const std::int64_t row0 = edge_at(t.x[1], t.y[1], t.x[2], t.y[2], px, py);
    const std::int64_t row1 = edge_at(t.x[2], t.y[2], t.x[0], t.y[0], px, py);
    const std::int64_t row2 = edge_at(t.x[0], t.y[0], t.x[1], t.y[1], px, py);

    const float invArea = float(1.0 / double(t.area2));
    const bool overdraw = fb.buffers & kBufferOverdraw;
    const int width = fb.width;
    const int tileWidth = tile.x1 - tile.x0;
    Doubles lane{};
    for (int i = 0; i < kLanes; ++i) lane[i] = double(i);

    // Pixels of [bx0, bx1] x [by0, by1] (at most kLanes wide); r0..r2 are the edge values at
    // (bx0, by0). A pixel is inside when every edge value plus its bias is >= 0 (top-left rule).
    auto scan = [&](int bx0, int by0, int bx1, int by1, std::int64_t r0, std::int64_t r1,
                    std::int64_t r2) {
        const int n = bx1 - bx0 + 1;
        const LaneInts inRow = __builtin_convertvector(lane, Lanes) < float(n);
        const Doubles step0 = lane * double(e0.stepX), step1 = lane * double(e1.stepX),
                      step2 = lane * double(e2.stepX);
        for (int y = by0; y <= by1; ++y, r0 += e0.stepY, r1 += e1.stepY, r2 += e2.stepY) {
            const Lanes f0 = __builtin_convertvector(double(r0) + step0, Lanes);
            const Lanes f1 = __builtin_convertvector(double(r1) + step1, Lanes);
            const Lanes f2 = __builtin_convertvector(double(r2) + step2, Lanes);
            const LaneInts inside =
                (f0 >= float(-e0.bias)) & (f1 >= float(-e1.bias)) & (f2 >= float(-e2.bias)) & inRow;
            if (!any_lane(inside)) continue;
            const Lanes l0 = f0 * invArea, l1 = f1 * invArea, l2 = f2 * invArea;
            const Lanes z = l0 * t.z[0] + l1 * t.z[1] + l2 * t.z[2];
            // Perspective-correct: interpolate a/w and 1/w linearly, divide.
            // a = sum(l_k a_k / w_k) / sum(l_k / w_k): corner weights l_k / w_k / sum.
            const Lanes q0 = l0 * t.invW[0], q1 = l1 * t.invW[1], q2 = l2 * t.invW[2];
            const Lanes w = 1.0f / (q0 + q1 + q2);
            const Lanes b0 = q0 * w, b1 = q1 * w, b2 = q2 * w;
            const std::size_t first = std::size_t(y) * width + bx0;
            const std::size_t k = std::size_t(y - tile.y0) * tileWidth + std::size_t(bx0 - tile.x0);
            for (int i = 0; i < n; ++i) {
                if (!inside[i]) continue;
                if (overdraw) ++fb.overdraw[first + i];
                if (!(z[i] < fb.depth[first + i])) continue;
                fb.depth[first + i] = z[i];
                tile.triangle[k + i] = &t;
                tile.b0[k + i] = b0[i];
                tile.b1[k + i] = b1[i];
                tile.b2[k + i] = b2[i];
            }
        }
    };

    // Hierarchical rejection: an 8x8 block is skipped when one edge is negative at all four of
    // its corner pixels (edge functions are linear, so then it is negative on the whole block).
    auto outside = [](std::int64_t e00, const Edge& e, int w, int h) {
        const std::int64_t e10 = e00 + e.stepX * w, e01 = e00 + e.stepY * h;
        const std::int64_t e11 = e10 + e.stepY * h;
        return std::max(std::max(e00, e10), std::max(e01, e11)) + e.bias < 0;
    };
    constexpr int kBlock = kLanes;
    for (int by = y0; by <= y1; by += kBlock) {
        const int by1 = std::min(by + kBlock - 1, y1);
        const std::int64_t dy = by - y0;
        for (int bx = x0; bx <= x1; bx += kBlock) {
            const int bx1 = std::min(bx + kBlock - 1, x1);
            const std::int64_t dx = bx - x0;
            const std::int64_t r0 = row0 + dx * e0.stepX + dy * e0.stepY;
            const std::int64_t r1 = row1 + dx * e1.stepX + dy * e1.stepY;
            const std::int64_t r2 = row2 + dx * e2.stepX + dy * e2.stepY;
            if (outside(r0, e0, bx1 - bx, by1 - by) || outside(r1, e1, bx1 - bx, by1 - by) ||
                outside(r2, e2, bx1 - bx, by1 - by))
                continue;
            scan(bx, by, bx1, by1, r0, r1, r2);
        }
    }
}

}  // namespace

void TileVisibility::reset(int tileX0, int tileY0, int tileX1, int tileY1) {
    x0 = tileX0;
    y0 = tileY0;
    x1 = tileX1;
    y1 = tileY1;
    const std::size_t n = std::size_t(x1 - x0) * std::size_t(y1 - y0);
    triangle.assign(n, nullptr);
    b0.resize(n);
    b1.resize(n);
    b2.resize(n);
}

void rasterize_into(const RasterTriangle* const* triangles, std::size_t count, TileVisibility& tile,
                    Framebuffer& fb) {
    for (std::size_t i = 0; i < count; ++i) {
        const RasterTriangle& t = *triangles[i];
        const int x0 = std::max(t.minX, tile.x0);
        const int y0 = std::max(t.minY, tile.y0);
        const int x1 = std::min(t.maxX, tile.x1 - 1);
        const int y1 = std::min(t.maxY, tile.y1 - 1);
        if (x0 > x1 || y0 > y1) continue;
        rasterize_triangle(t, x0, y0, x1, y1, tile, fb);
    }
}

std::uint64_t shade_tile(const FrameUniforms& u, const TileVisibility& tile, Framebuffer& fb) {
    FragmentBatch batch;
    ShadeBatchFn shade = nullptr;
    std::uint32_t material = 0;
    std::uint64_t shaded = 0;
    const auto flush = [&] {
        for (int i = batch.count; i < kLanes; ++i) {
            batch.triangle[i] = batch.triangle[0];
            batch.b0[i] = batch.b0[0];
            batch.b1[i] = batch.b1[0];
            batch.b2[i] = batch.b2[0];
        }
        shade(u, batch, fb);
        shaded += std::uint64_t(batch.count);
        batch.count = 0;
    };
    const int tileWidth = tile.x1 - tile.x0;
    for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
            const std::size_t k = std::size_t(y - tile.y0) * tileWidth + std::size_t(x - tile.x0);
            const std::size_t p = std::size_t(y) * fb.width + x;
            // kLanes visible pixels of one material in a row, with no batch begun: they are the
            // batch, copied whole.
            if (batch.count == 0 && x + kLanes <= tile.x1 && tile.triangle[k]) {
                const RasterTriangle* const* run = &tile.triangle[k];
                bool whole = true;
                for (int i = 1; i < kLanes; ++i)
                    whole &= run[i] == run[0] || (run[i] && run[i]->material == run[0]->material);
                if (whole) {
                    material = run[0]->material;
                    shade = pixel_stage_for(u, u.materials[material]);
                    batch.count = kLanes;
                    for (int i = 0; i < kLanes; ++i) {
                        batch.pixel[i] = std::uint32_t(p + i);
                        batch.triangle[i] = run[i];
                    }
                    __builtin_memcpy(&batch.b0, &tile.b0[k], sizeof(Lanes));
                    __builtin_memcpy(&batch.b1, &tile.b1[k], sizeof(Lanes));
                    __builtin_memcpy(&batch.b2, &tile.b2[k], sizeof(Lanes));
                    flush();
                    x += kLanes - 1;
                    continue;
                }
            }
            const RasterTriangle* t = tile.triangle[k];
            if (!t) {
                fb.color[p] = u.background;
                continue;
            }
            if (batch.count > 0 && t->material != material) flush();
            if (batch.count == 0) {
                material = t->material;
                shade = pixel_stage_for(u, u.materials[material]);
            }
            const int lane = batch.count++;
            batch.pixel[lane] = std::uint32_t(p);
            batch.triangle[lane] = t;
            batch.b0[lane] = tile.b0[k];
            batch.b1[lane] = tile.b1[k];
            batch.b2[lane] = tile.b2[k];
            if (batch.count == kLanes) flush();
        }
    if (batch.count > 0) flush();
    return shaded;
}

}  // namespace stone
