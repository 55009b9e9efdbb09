#include "stone/measure/ladder_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <tuple>
#include <utility>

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

// Calls f(x, y) for the pixels of the segment from (x0, y0) to (x1, y1), a pixel apart, until f
// returns true; returns whether it did.
template <typename F>
bool any_pixel_of(double x0, double y0, double x1, double y1, F&& f) {
    const int steps = int(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
    for (int i = 0; i <= steps; ++i) {
        const double t = double(i) / steps;
        if (f(int(std::lround(x0 + (x1 - x0) * t)), int(std::lround(y0 + (y1 - y0) * t))))
            return true;
    }
    return false;
}

void line(Image8& im, double x0, double y0, double x1, double y1, std::uint32_t rgb) {
    any_pixel_of(x0, y0, x1, y1, [&](int x, int y) {
        fill_rect(im, x, y, x, y, rgb);
        return false;
    });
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

namespace {

constexpr int kWidth = 720, kHeight = 440;
constexpr int kLeft = 56, kRight = 16, kTop = 24, kBottom = 44;
constexpr int kLabelHeight = 10;
constexpr double kLeastMs = 1e-3;
constexpr double kLeastError = 1e-6;  // the error axis' floor: an error of 0 is drawn there
constexpr const char* kLegend = "green: Pareto front, red: dominated";

struct Box {
    int x0, y0, x1, y1;
};

bool overlap(const Box& a, const Box& b) {
    return a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1;
}

// A segment of the front, in pixels.
struct Segment {
    double x0, y0, x1, y1;
};

// Whether the segment passes through the box (at the pixels line draws).
bool crosses(const Box& b, const Segment& s) {
    return any_pixel_of(s.x0, s.y0, s.x1, s.y1, [&](int x, int y) {
        return x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1;
    });
}

int text_width(const std::string& s) {
    std::string copy = s;
    return stb_easy_font_width(copy.data());
}

// log10 of [lo, hi] widened to whole quarters of a decade, at least `least` decades apart.
std::pair<double, double> log_range(double lo, double hi, double least) {
    const double a = std::floor(std::log10(lo) * 4.0) / 4.0;
    return {a, std::max(a + least, std::ceil(std::log10(hi) * 4.0) / 4.0)};
}

// The values m * 10^k (m in `mantissas`) in [10^lo, 10^hi].
std::vector<double> ticks(double lo, double hi, std::initializer_list<double> mantissas) {
    std::vector<double> out;
    for (int decade = int(std::floor(lo)); decade <= int(std::ceil(hi)); ++decade)
        for (double m : mantissas) {
            const double v = m * std::pow(10.0, decade);
            if (std::log10(v) >= lo - 1e-9 && std::log10(v) <= hi + 1e-9) out.push_back(v);
        }
    return out;
}

// A tick's value with the decimals its decade needs (0.0005, 0.02, 2).
std::string tick_label(double v) {
    return fixed(v, std::max(0, -int(std::floor(std::log10(v) + 1e-9))));
}

// The plot's axes, logarithmic in time and in error.
struct Axes {
    double timeLo = 0, timeHi = 1, errorLo = 0, errorHi = 1;  // log10
    double x(double ms) const {
        return kLeft + (std::log10(std::max(ms, kLeastMs)) - timeLo) / (timeHi - timeLo) *
                           (kWidth - kLeft - kRight);
    }
    double y(double error) const {
        return kHeight - kBottom -
               (std::log10(std::max(error, kLeastError)) - errorLo) / (errorHi - errorLo) *
                   (kHeight - kTop - kBottom);
    }
};

std::vector<const LadderPoint*> comparable_points(const std::vector<LadderPoint>& all) {
    std::vector<const LadderPoint*> rows;
    for (const LadderPoint& p : all)
        if (p.error >= 0) rows.push_back(&p);
    return rows;
}

Axes axes_for(const std::vector<const LadderPoint*>& rows) {
    double lo = 1e30, hi = kLeastMs, errorLo = 1e30, errorHi = kLeastError;
    for (const LadderPoint* r : rows) {
        lo = std::min(lo, std::max(r->p25Ms, kLeastMs));
        hi = std::max(hi, r->p75Ms);
        errorLo = std::min(errorLo, std::max(r->error, kLeastError));
        errorHi = std::max(errorHi, r->error);
    }
    Axes a;
    std::tie(a.timeLo, a.timeHi) = log_range(lo, hi, 0.25);
    // A little room above the largest error and below the least, so that no marker sits on the
    // frame.
    std::tie(a.errorLo, a.errorHi) = log_range(errorLo / 1.1, errorHi * 1.1, 0.5);
    return a;
}

// The front's segments, joining its points fastest first.
std::vector<Segment> front_of(const std::vector<const LadderPoint*>& rows, const Axes& axes) {
    std::vector<const LadderPoint*> front;
    for (const LadderPoint* r : rows)
        if (r->pareto) front.push_back(r);
    std::sort(front.begin(), front.end(),
              [](const LadderPoint* a, const LadderPoint* b) { return a->medianMs < b->medianMs; });
    std::vector<Segment> segments;
    for (std::size_t i = 1; i < front.size(); ++i)
        segments.push_back({axes.x(front[i - 1]->medianMs), axes.y(front[i - 1]->error),
                            axes.x(front[i]->medianMs), axes.y(front[i]->error)});
    return segments;
}

Box legend_box() {
    const int w = text_width(kLegend);
    return {kWidth - kRight - 6 - w, kTop + 4, kWidth - kRight - 6, kTop + 4 + kLabelHeight};
}

std::uint32_t color_of(const LadderPoint& r) {
    return r.pareto ? 0x40F060 : (r.dominatedBy.empty() ? 0xE0E0E0 : 0xF04040);
}

// What the layout and the plot are made from: the comparable points, their axes and the front.
struct Plotted {
    std::vector<const LadderPoint*> rows;
    Axes axes;
    std::vector<Segment> front;
};

Plotted plotted(const std::vector<LadderPoint>& all) {
    Plotted p;
    p.rows = comparable_points(all);
    if (p.rows.empty()) return p;
    p.axes = axes_for(p.rows);
    p.front = front_of(p.rows, p.axes);
    return p;
}

LadderLayout layout_of(const Plotted& plotted) {
    LadderLayout layout{kLeft, kTop, kWidth - kRight, kHeight - kBottom, {}};
    const Axes& axes = plotted.axes;
    for (const LadderPoint* r : plotted.rows) {
        LadderLabel l;
        l.name = r->name;
        l.x = int(std::lround(axes.x(r->medianMs)));
        l.y = int(std::lround(axes.y(r->error)));
        l.barX0 = int(std::lround(axes.x(r->p25Ms)));
        l.barX1 = int(std::lround(axes.x(r->p75Ms)));
        layout.labels.push_back(l);
    }
    // What a label must not cover: the markers, the bars, the front's lines, the legend and
    // the labels placed before it.
    std::vector<Box> taken = {legend_box()};
    for (const LadderLabel& l : layout.labels) {
        taken.push_back({l.x - 3, l.y - 3, l.x + 3, l.y + 3});
        taken.push_back({l.barX0, l.y - 1, l.barX1, l.y + 1});
    }
    const Box inside{layout.x0 + 2, layout.y0 + 2, layout.x1 - 2, layout.y1 - 2};
    const auto conflicts = [&](const Box& b) {
        int n = 0;
        if (b.x0 < inside.x0 || b.x1 > inside.x1 || b.y0 < inside.y0 || b.y1 > inside.y1)
            n += 1000;  // outside the frame: only where nothing else is
        for (const Box& o : taken) n += overlap(b, o);
        for (const Segment& s : plotted.front) n += crosses(b, s);
        return n;
    };
    for (LadderLabel& l : layout.labels) {
        const int w = text_width(l.name), h = kLabelHeight;
        // Beside the marker first (right, left, above, below, then the corners), then the same
        // places further off, with a leader line.
        Box best{};
        int fewest = -1;
        bool bestLeader = false;
        for (int d : {0, 10, 20, 30, 45, 60, 80, 110}) {
            const int right = l.x + 6 + d, left = l.x - 6 - w - d;
            const int above = l.y - 6 - h - d, below = l.y + 6 + d, level = l.y - h / 2;
            const int centre = l.x - w / 2;
            for (const auto& [bx, by] : {std::pair{right, level},
                                         {left, level},
                                         {centre, above},
                                         {centre, below},
                                         {right, above},
                                         {right, below},
                                         {left, above},
                                         {left, below}}) {
                const Box b{bx, by, bx + w, by + h};
                const int n = conflicts(b);
                if (fewest < 0 || n < fewest) {
                    best = b;
                    fewest = n;
                    bestLeader = d > 0;
                }
                if (n == 0) break;
            }
            if (fewest == 0) break;
        }
        l.x0 = best.x0;
        l.y0 = best.y0;
        l.x1 = best.x1;
        l.y1 = best.y1;
        l.leader = bestLeader;
        taken.push_back(best);
    }
    return layout;
}

}  // namespace

LadderLayout ladder_layout(const std::vector<LadderPoint>& all) {
    return layout_of(plotted(all));
}

Image8 ladder_plot(const std::vector<LadderPoint>& all, const std::string& errorAxis) {
    Image8 im{kWidth, kHeight, std::vector<std::uint8_t>(std::size_t(kWidth) * kHeight * 4, 0)};
    fill_rect(im, 0, 0, kWidth - 1, kHeight - 1, 0x101018);
    const Plotted p = plotted(all);
    if (p.rows.empty()) return im;
    const Axes& axes = p.axes;
    const std::vector<const LadderPoint*>& rows = p.rows;
    const LadderLayout layout = layout_of(p);
    for (double ms : ticks(axes.timeLo, axes.timeHi, {1.0, 2.0, 5.0})) {
        line(im, axes.x(ms), layout.y0, axes.x(ms), layout.y1, 0x262633);
        const std::string label = fixed(ms, ms < 1.0 ? 2 : 0);
        draw_text(im, float(axes.x(ms)) - float(text_width(label)) / 2, float(layout.y1 + 6), label,
                  0xA0A0A0);
    }
    // The error's grid at 1, 2 and 5 of each decade, or at every digit where that leaves fewer
    // than two lines.
    std::vector<double> errorTicks = ticks(axes.errorLo, axes.errorHi, {1.0, 2.0, 5.0});
    if (errorTicks.size() < 2)
        errorTicks =
            ticks(axes.errorLo, axes.errorHi, {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0});
    for (double e : errorTicks) {
        line(im, layout.x0, axes.y(e), layout.x1, axes.y(e), 0x262633);
        const std::string label = tick_label(e);
        draw_text(im, float(layout.x0 - 4 - text_width(label)), float(axes.y(e)) - 4, label,
                  0xA0A0A0);
    }
    line(im, layout.x0, layout.y1, layout.x1, layout.y1, 0xA0A0A0);
    line(im, layout.x0, layout.y0, layout.x0, layout.y1, 0xA0A0A0);
    draw_text(im, kWidth / 2 - 150, float(layout.y1 + 22),
              "median frame time, ms (log scale; bars: 25th-75th percentile of rounds)", 0xC0C0C0);
    draw_text(im, 4, 6, errorAxis + " (log scale)", 0xC0C0C0);
    const Box legend = legend_box();
    draw_text(im, float(legend.x0), float(legend.y0), kLegend, 0xC0C0C0);
    for (const Segment& s : p.front) line(im, s.x0, s.y0, s.x1, s.y1, 0x30C050);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const LadderLabel& l = layout.labels[i];
        if (!l.leader) continue;
        // To the nearest point of the label's box.
        const int tx = std::clamp(l.x, l.x0, l.x1), ty = std::clamp(l.y, l.y0, l.y1);
        line(im, l.x, l.y, tx, ty, 0x606070);
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const LadderLabel& l = layout.labels[i];
        const std::uint32_t c = color_of(*rows[i]);
        line(im, l.barX0, l.y, l.barX1, l.y, c);
        fill_rect(im, l.x - 3, l.y - 3, l.x + 3, l.y + 3, c);
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const LadderLabel& l = layout.labels[i];
        draw_text(im, float(l.x0), float(l.y0), l.name, color_of(*rows[i]));
    }
    return im;
}

}  // namespace stone
