#include "stone/measure/ladder_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

// stb_easy_font labels the plot; its unused helpers are static.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace stone {

namespace {

std::string fixed(double v, int decimals) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    return buffer;
}

void line(Image8& im, double x0, double y0, double x1, double y1, std::uint32_t rgb) {
    const int steps = int(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
    for (int i = 0; i <= steps; ++i) {
        const double t = double(i) / steps;
        const int x = int(std::lround(x0 + (x1 - x0) * t)),
                  y = int(std::lround(y0 + (y1 - y0) * t));
        fill_rect(im, x, y, x, y, rgb);
    }
}

}  // namespace

double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double at = q * double(v.size() - 1);
    const std::size_t i = std::size_t(at);
    return i + 1 < v.size() ? v[i] + (v[i + 1] - v[i]) * (at - double(i)) : v[i];
}

void set_times(LadderPoint& point, const std::vector<double>& roundMs) {
    point.medianMs = quantile(roundMs, 0.5);
    point.p25Ms = quantile(roundMs, 0.25);
    point.p75Ms = quantile(roundMs, 0.75);
}

void judge_ladder(std::vector<LadderPoint>& points) {
    constexpr double kSameError = 1e-6;
    for (LadderPoint& a : points) {
        if (a.error < 0) continue;
        a.pareto = true;
        for (const LadderPoint& b : points) {
            if (&a == &b || b.error < 0) continue;
            if (!(b.error < a.error - kSameError)) continue;
            if (b.p75Ms < a.p25Ms) {
                a.pareto = false;
                if (a.dominatedBy.empty()) a.dominatedBy = b.name;
            } else if (b.medianMs <= a.medianMs && a.withinNoiseOf.empty()) {
                a.withinNoiseOf = b.name;
            }
        }
    }
}

void fill_rect(Image8& im, int x0, int y0, int x1, int y1, std::uint32_t rgb) {
    for (int y = std::max(0, y0); y <= std::min(im.height - 1, y1); ++y)
        for (int x = std::max(0, x0); x <= std::min(im.width - 1, x1); ++x) {
            std::uint8_t* p = &im.rgba[4 * (std::size_t(y) * im.width + x)];
            p[0] = std::uint8_t(rgb >> 16);
            p[1] = std::uint8_t(rgb >> 8);
            p[2] = std::uint8_t(rgb);
            p[3] = 255;
        }
}

void draw_text(Image8& im, float x, float y, const std::string& s, std::uint32_t rgb) {
    std::vector<char> buffer(64 * 1024);
    std::string copy = s;
    const int quads =
        stb_easy_font_print(x, y, copy.data(), nullptr, buffer.data(), int(buffer.size()));
    for (int q = 0; q < quads; ++q) {
        const float* v = reinterpret_cast<const float*>(buffer.data() + q * 64);  // 4 vertices
        const float x0 = v[0], y0 = v[1], x1 = v[8], y1 = v[9];                   // corners 0 and 2
        fill_rect(im, int(std::lround(x0)), int(std::lround(y0)), int(std::lround(x1)) - 1,
                  int(std::lround(y1)) - 1, rgb);
    }
}

Image8 ladder_plot(const std::vector<LadderPoint>& all, const std::string& errorAxis) {
    constexpr int W = 720, H = 440, left = 44, right = 24, top = 24, bottom = 44;
    Image8 im{W, H, std::vector<std::uint8_t>(std::size_t(W) * H * 4, 0)};
    fill_rect(im, 0, 0, W - 1, H - 1, 0x101018);
    std::vector<const LadderPoint*> rows;
    for (const LadderPoint& p : all)
        if (p.error >= 0) rows.push_back(&p);
    if (rows.empty()) return im;
    double lo = 1e30, hi = 1e-30, maxError = 1e-9;
    for (const LadderPoint* r : rows) {
        lo = std::min(lo, std::max(r->p25Ms, 1e-3));
        hi = std::max(hi, r->p75Ms);
        maxError = std::max(maxError, r->error);
    }
    const double logLo = std::floor(std::log10(lo) * 4.0) / 4.0;
    const double logHi = std::max(logLo + 0.25, std::ceil(std::log10(hi) * 4.0) / 4.0);
    maxError *= 1.1;
    const auto px = [&](double ms) {
        return left +
               (std::log10(std::max(ms, 1e-3)) - logLo) / (logHi - logLo) * (W - left - right);
    };
    const auto py = [&](double e) { return H - bottom - e / maxError * (H - top - bottom); };
    for (int decade = int(std::floor(logLo)); decade <= int(std::ceil(logHi)); ++decade)
        for (double m : {1.0, 2.0, 5.0}) {
            const double ms = m * std::pow(10.0, decade);
            if (std::log10(ms) < logLo - 1e-9 || std::log10(ms) > logHi + 1e-9) continue;
            line(im, px(ms), top, px(ms), H - bottom, 0x262633);
            draw_text(im, float(px(ms)) - 8, H - bottom + 6, fixed(ms, ms < 1.0 ? 2 : 0), 0xA0A0A0);
        }
    for (int i = 1; i <= 10; ++i)
        line(im, left, py(maxError * i / 10), W - right, py(maxError * i / 10), 0x262633);
    line(im, left, H - bottom, W - right, H - bottom, 0xA0A0A0);
    line(im, left, top, left, H - bottom, 0xA0A0A0);
    draw_text(im, W / 2 - 150, H - bottom + 22,
              "median frame time, ms (log scale; bars: 25th-75th percentile of rounds)", 0xC0C0C0);
    draw_text(im, 4, 6, errorAxis + " (top of the axis: " + fixed(maxError, 4) + ")", 0xC0C0C0);
    draw_text(im, W - 230, top + 6, "green: Pareto front, red: dominated", 0xC0C0C0);
    std::vector<const LadderPoint*> front;
    for (const LadderPoint* r : rows)
        if (r->pareto) front.push_back(r);
    std::sort(front.begin(), front.end(),
              [](const LadderPoint* a, const LadderPoint* b) { return a->medianMs < b->medianMs; });
    for (std::size_t i = 1; i < front.size(); ++i)
        line(im, px(front[i - 1]->medianMs), py(front[i - 1]->error), px(front[i]->medianMs),
             py(front[i]->error), 0x30C050);
    struct Box {
        int x0, y0, x1, y1;
    };
    std::vector<Box> placed;
    const auto free = [&](const Box& b) {
        for (const Box& o : placed)
            if (b.x0 <= o.x1 && o.x0 <= b.x1 && b.y0 <= o.y1 && o.y0 <= b.y1) return false;
        return b.x0 >= 0 && b.x1 < W && b.y0 >= 0 && b.y1 < H;
    };
    const auto color_of = [](const LadderPoint* r) -> std::uint32_t {
        return r->pareto ? 0x40F060 : (r->dominatedBy.empty() ? 0xE0E0E0 : 0xF04040);
    };
    const auto point_of = [&](const LadderPoint* r) {
        return std::pair{int(std::lround(px(r->medianMs))), int(std::lround(py(r->error)))};
    };
    for (const LadderPoint* r : rows) {
        const std::uint32_t c = color_of(r);
        const auto [x, y] = point_of(r);
        line(im, px(r->p25Ms), y, px(r->p75Ms), y, c);
        fill_rect(im, x - 3, y - 3, x + 3, y + 3, c);
        placed.push_back({x - 3, y - 3, x + 3, y + 3});
    }
    for (const LadderPoint* r : rows) {
        const auto [x, y] = point_of(r);
        const int w = stb_easy_font_width(const_cast<char*>(r->name.c_str()));
        Box label{x + 6, y - 4, x + 6 + w, y + 5};
        for (int step = 0; step < 24 && !free(label); ++step) {
            const int dy = (step / 2 + 1) * 10 * (step % 2 ? -1 : 1);
            label = step < 12 ? Box{x + 6, y - 4 + dy, x + 6 + w, y + 5 + dy}
                              : Box{x - 6 - w, y - 4 + dy / 2, x - 6, y + 5 + dy / 2};
        }
        placed.push_back(label);
        draw_text(im, float(label.x0), float(label.y0), r->name, color_of(r));
    }
    return im;
}

}  // namespace stone
