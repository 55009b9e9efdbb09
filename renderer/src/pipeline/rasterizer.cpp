// Rasterization, one screen tile at a time: integer edge functions on the 16.8 snapped vertices
// with the top-left rule, perspective-correct barycentrics and the early depth test into the
// tile's visibility buffer (pixel_stage.cpp then shades it).
#include <algorithm>
#include <cmath>

#include "pipeline.h"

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

// Edge values of a group's kLanes pixels are integers below 2^49 (see kGuardBandPixels). Where
// every value the scan meets is below 2^30 they run as 32-bit lanes, else as doubles, which hold
// them exactly too. Rounded to float they keep their sign, and w >= 1 still holds exactly when it
// held, so the inside test on the float values is the integer test; the barycentrics round as
// the integers would, whichever lanes carried them.
//
// A small triangle (RasterTriangle::small: corners at most s = kSmallTriangleSpan pixels apart
// per axis, 2^14 subpixels) always fits: an edge value is dx (py - ay) - dy (px - ax) with |dx|,
// |dy| <= s, and the points the scan meets are pixel centres of its bounds widened to whole
// groups, within s + 8 pixels of a corner in x and s in y: |value| <= s (s + 8) + s s, below
// 2^29.2 subpixels squared.
constexpr std::int64_t kNarrowEdgeLimit = std::int64_t(1) << 30;

// One triangle's scan of a tile: its edges, the fragments it keeps.
struct TriangleScan {
    const RasterTriangle& t;
    std::int32_t id;
    TileVisibility& tile;
    TileBuffers& out;
    Edge e0, e1, e2;
    float invArea;
    bool overdraw;
    LaneInts laneIndex;
    LaneInts narrowStep0, narrowStep1, narrowStep2;  // with narrow: lane i's offset, i * stepX

    // The fragments of row y of the group starting at column gx that are inside the triangle,
    // with the edge values f0..f2 there: kept when nearer than the group's depth.
    void merge(TileVisibility::Group& g, int gx, int y, LaneInts inside, Lanes f0, Lanes f1,
               Lanes f2) {
        if (overdraw) {
            std::uint16_t* count = &out.overdraw[tile.pixel(gx, y)];
            for (int i = 0; i < kLanes; ++i)
                if (inside[i]) ++count[i];
        }
        const Lanes l0 = f0 * invArea, l1 = f1 * invArea, l2 = f2 * invArea;
        const Lanes z = l0 * t.z[0] + l1 * t.z[1] + l2 * t.z[2];
        const Lanes nearest = g.depth;
        const LaneInts pass = inside & (z < nearest);
        if (!any_lane(pass)) return;
        // Perspective-correct: interpolate a/w and 1/w linearly, divide (in the pixel stage).
        // a = sum(l_k a_k / w_k) / sum(l_k / w_k): corner weights l_k / w_k / sum.
        g.depth = pass ? z : nearest;
        g.q0 = pass ? l0 * t.invW[0] : g.q0;
        g.q1 = pass ? l1 * t.invW[1] : g.q1;
        g.q2 = pass ? l2 * t.invW[2] : g.q2;
        g.triangle = pass ? id : g.triangle;
    }

    // Rows by0..by1 of the group starting at column gx, lanes outside `columns` masked off;
    // r0..r2 are the edge values at (gx, by0). A pixel is inside when every edge value plus its
    // bias is >= 0 (top-left rule).
    template <bool Narrow>
    void scan(int gx, int by0, int by1, LaneInts columns, std::int64_t r0, std::int64_t r1,
              std::int64_t r2) {
        TileVisibility::Group* g = &tile.groups[tile.group(gx, by0)];  // row by0; next row + stride
        const int stride = tile.groupsPerRow;
        if constexpr (Narrow) {
            LaneInts i0 = narrowStep0 + std::int32_t(r0), i1 = narrowStep1 + std::int32_t(r1),
                     i2 = narrowStep2 + std::int32_t(r2);
            const std::int32_t down0 = std::int32_t(e0.stepY), down1 = std::int32_t(e1.stepY),
                               down2 = std::int32_t(e2.stepY);
            for (int y = by0; y <= by1; ++y, i0 += down0, i1 += down1, i2 += down2, g += stride) {
                // Sign bits: negative when any biased value is.
                const LaneInts inside =
                    (((i0 + std::int32_t(e0.bias)) | (i1 + std::int32_t(e1.bias)) |
                      (i2 + std::int32_t(e2.bias))) >= 0) &
                    columns;
                if (!any_lane(inside)) continue;
                merge(*g, gx, y, inside, __builtin_convertvector(i0, Lanes),
                      __builtin_convertvector(i1, Lanes), __builtin_convertvector(i2, Lanes));
            }
        } else {
            const Doubles lane = __builtin_convertvector(laneIndex, Doubles);
            const Doubles step0 = lane * double(e0.stepX), step1 = lane * double(e1.stepX),
                          step2 = lane * double(e2.stepX);
            for (int y = by0; y <= by1;
                 ++y, r0 += e0.stepY, r1 += e1.stepY, r2 += e2.stepY, g += stride) {
                const Lanes f0 = __builtin_convertvector(double(r0) + step0, Lanes);
                const Lanes f1 = __builtin_convertvector(double(r1) + step1, Lanes);
                const Lanes f2 = __builtin_convertvector(double(r2) + step2, Lanes);
                const LaneInts inside = (f0 >= float(-e0.bias)) & (f1 >= float(-e1.bias)) &
                                        (f2 >= float(-e2.bias)) & columns;
                if (!any_lane(inside)) continue;
                merge(*g, gx, y, inside, f0, f1, f2);
            }
        }
    }
};

STONE_PACKET_CLONES
void rasterize_triangle(const RasterTriangle& t, std::int32_t id, int x0, int y0, int x1, int y1,
                        TileVisibility& tile, TileBuffers& out) {
    const Edge e0 = make_edge(t.x[1], t.y[1], t.x[2], t.y[2]);
    const Edge e1 = make_edge(t.x[2], t.y[2], t.x[0], t.y[0]);
    const Edge e2 = make_edge(t.x[0], t.y[0], t.x[1], t.y[1]);
    const std::int64_t px = std::int64_t(x0) * kSubpixelOne + kSubpixelOne / 2;
    const std::int64_t py = std::int64_t(y0) * kSubpixelOne + kSubpixelOne / 2;
    const std::int64_t row0 = edge_at(t.x[1], t.y[1], t.x[2], t.y[2], px, py);
    const std::int64_t row1 = edge_at(t.x[2], t.y[2], t.x[0], t.y[0], px, py);
    const std::int64_t row2 = edge_at(t.x[0], t.y[0], t.x[1], t.y[1], px, py);

    LaneInts laneIndex{};
    for (int i = 0; i < kLanes; ++i) laneIndex[i] = i;

    // The columns the groups cover, [firstGroup, lastColumn]; 32-bit lanes for a small triangle,
    // or when every edge value there (largest at a corner of the rectangle: the functions are
    // linear) is small enough.
    // (Both offsets are >= 0: masking rounds them down as dividing would, without its sign fix.)
    static_assert((kLanes & (kLanes - 1)) == 0);
    const int firstGroup = tile.x0 + ((x0 - tile.x0) & -kLanes);
    const int lastColumn = firstGroup + ((x1 - firstGroup) & -kLanes) + kLanes - 1;
    const auto fits = [&](std::int64_t r, const Edge& e) {
        const std::int64_t left = r + (firstGroup - x0) * e.stepX;
        const std::int64_t right = r + (lastColumn - x0) * e.stepX;
        const std::int64_t down = (y1 - y0) * e.stepY;
        return std::max({std::abs(left), std::abs(right), std::abs(left + down),
                         std::abs(right + down)}) < kNarrowEdgeLimit;
    };
    const bool narrow = t.small || (fits(row0, e0) && fits(row1, e1) && fits(row2, e2));
    TriangleScan triangle{t,
                          id,
                          tile,
                          out,
                          e0,
                          e1,
                          e2,
                          float(1.0 / double(t.area2)),
                          (out.buffers & kBufferOverdraw) != 0,
                          laneIndex,
                          laneIndex * std::int32_t(narrow ? e0.stepX : 0),
                          laneIndex * std::int32_t(narrow ? e1.stepX : 0),
                          laneIndex * std::int32_t(narrow ? e2.stepX : 0)};

    // Blocks of kLanes rows of one group. Hierarchical rejection: a block is skipped when one edge
    // is negative at all four of its corner pixels (edge functions are linear, so then it is
    // negative on the whole block). Bounds of one block row and at most two groups skip the test:
    // the scan finds the same pixels, and for bounds that small the test seldom rejects a block
    // and costs about what scanning the block does.
    auto outside = [](std::int64_t e00, const Edge& e, int w, int h) {
        const std::int64_t e10 = e00 + e.stepX * w, e01 = e00 + e.stepY * h;
        const std::int64_t e11 = e10 + e.stepY * h;
        return std::max(std::max(e00, e10), std::max(e01, e11)) + e.bias < 0;
    };
    constexpr int kBlock = kLanes;
    const bool fewBlocks = y1 - y0 < kBlock && x1 < firstGroup + 2 * kLanes;
    // Each lane width its own loop: the compiler hoists a path's set-up out of the loops, and
    // with one loop for both every triangle paid for the other path's too.
    const auto blocks = [&]<bool Narrow>() {
        for (int by = y0; by <= y1; by += kBlock) {
            const int by1 = std::min(by + kBlock - 1, y1);
            const std::int64_t dy = by - y0;
            for (int gx = firstGroup; gx <= x1; gx += kLanes) {
                const int bx0 = std::max(gx, x0), bx1 = std::min(gx + kLanes - 1, x1);
                const std::int64_t dx = gx - x0;
                const std::int64_t r0 = row0 + dx * e0.stepX + dy * e0.stepY;
                const std::int64_t r1 = row1 + dx * e1.stepX + dy * e1.stepY;
                const std::int64_t r2 = row2 + dx * e2.stepX + dy * e2.stepY;
                const int skip = bx0 - gx, w = bx1 - bx0, h = by1 - by;
                if (!fewBlocks && (outside(r0 + skip * e0.stepX, e0, w, h) ||
                                   outside(r1 + skip * e1.stepX, e1, w, h) ||
                                   outside(r2 + skip * e2.stepX, e2, w, h)))
                    continue;
                const LaneInts columns = (laneIndex >= skip) & (laneIndex <= bx1 - gx);
                triangle.template scan<Narrow>(gx, by, by1, columns, r0, r1, r2);
            }
        }
    };
    if (narrow)
        blocks.template operator()<true>();
    else
        blocks.template operator()<false>();
}

}  // namespace

void TileVisibility::reset(int tileX0, int tileY0, int tileX1, int tileY1) {
    x0 = tileX0;
    y0 = tileY0;
    x1 = tileX1;
    y1 = tileY1;
    groupsPerRow = (x1 - x0 + kLanes - 1) / kLanes;
    // Sized for a whole tile whatever this one's shape and never shrunk: every group is empty
    // whatever the tile's shape, and growing back after a smaller tile at the frame's edge would
    // construct (write) them all again.
    const std::size_t n = std::max(std::size_t(kTileSize / kLanes) * kTileSize,
                                   std::size_t(groupsPerRow) * std::size_t(y1 - y0));
    if (groups.size() < n) groups.resize(n);
    triangles.assign(1, nullptr);
    spanBegin.assign(std::size_t(y1 - y0), x1);
    spanEnd.assign(std::size_t(y1 - y0), x0);
}

void rasterize_into(const RasterTriangle* const* triangles, std::size_t count, TileVisibility& tile,
                    TileBuffers& out) {
    // The triangles come from whichever thread set up their chunk: when that was another core,
    // each of a dense mesh's triangles waits for its lines to cross over unless they are
    // asked for a few triangles ahead.
    constexpr std::size_t kAhead = 8;
    for (std::size_t i = 0; i < count; ++i) {
        if (i + kAhead < count) {
            const char* p = reinterpret_cast<const char*>(triangles[i + kAhead]);
            __builtin_prefetch(p);
            __builtin_prefetch(p + 64);
        }
        const RasterTriangle& t = *triangles[i];
        const int x0 = std::max(t.minX, tile.x0);
        const int y0 = std::max(t.minY, tile.y0);
        const int x1 = std::min(t.maxX, tile.x1 - 1);
        const int y1 = std::min(t.maxY, tile.y1 - 1);
        if (x0 > x1 || y0 > y1) continue;
        tile.triangles.push_back(&t);
        tile.cover(x0, y0, x1, y1);
        rasterize_triangle(t, std::int32_t(tile.triangles.size() - 1), x0, y0, x1, y1, tile, out);
    }
}

}  // namespace stone
