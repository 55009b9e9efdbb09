#include "accuracy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

// stb_easy_font labels the plot; its unused helpers are static.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

#include "arguments.h"
#include "format.h"
#include "stone/accuracy.h"
#include "stone/error.h"
#include "stone/file_io.h"
#include "stone/flip.h"
#include "stone/image_io.h"
#include "stone/image_metrics.h"
#include "stone/mesh_io.h"
#include "stone/mesh_lod.h"
#include "stone/mesh_shapes.h"
#include "stone/quality.h"
#include "stone/reference_render.h"
#include "stone/scene_io.h"

namespace {

using nlohmann::json;
using stone::Error;

struct NamedScene {
    std::string name;
    stone::Scene scene;
};

// The built-in circle, without its star field (the reference draws none).
NamedScene circle_scene() {
    stone::Scene s = stone::load_scene(stone::builtin_scene_path()).scene;
    s.stars.enabled = false;
    return {"stone-circle", s};
}

// A smooth 80k-triangle sphere with a glossy material and a point light just off its surface:
// the case where per-vertex lighting and snapping show.
NamedScene sphere_scene() {
    stone::Scene s;
    s.mesh = std::make_shared<const stone::Mesh>(stone::make_uv_sphere(80000));
    s.camera.eye = {0.0f, 0.0f, 3.05f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.fovYDegrees = 45.0f;
    s.camera.nearPlane = 0.5f;
    s.camera.farPlane = 10.0f;
    s.lights.point.push_back({true,
                              {0.55f, 0.45f, 1.25f},
                              {1.0f, 0.95f, 0.85f},
                              1.2f,
                              1.4f,
                              stone::Falloff::Quadratic,
                              {}});
    s.lights.directional.push_back({true, {0.6f, -0.3f, -0.75f}, {0.3f, 0.4f, 0.6f}, 1.0f});
    s.lights.ambient = {{1.0f, 1.0f, 1.0f}, 0.06f};
    s.materialOverride.baseColor = glm::vec3(0.75f, 0.32f, 0.22f);
    s.materialOverride.specularIntensity = 0.8f;
    s.materialOverride.specularPower = 90.0f;
    s.materialOverride.roughness = 0.3f;
    s.stars.enabled = false;
    return {"sphere-close-light", s};
}

// A textured real model, framed, lit by the circle's directional light and a point light above.
NamedScene model_scene(const std::string& path, float aspect) {
    stone::LoadedMesh loaded = stone::load_mesh(path);
    stone::Scene s;
    const stone::Bounds b = stone::compute_bounds(loaded.mesh);
    s.camera = stone::frame_bounds(b, 45.0f, aspect);
    const glm::vec3 centre = (b.min + b.max) * 0.5f;
    const float extent = glm::length(b.max - b.min);
    s.mesh = std::make_shared<const stone::Mesh>(std::move(loaded.mesh));
    s.lights.directional.push_back({true, {-0.577f, -0.577f, 0.577f}, {0.75f, 0.75f, 0.94f}, 1.0f});
    s.lights.point.push_back({true,
                              centre + glm::vec3(0.0f, 0.4f, 0.3f) * extent,
                              {1.0f, 1.0f, 0.6f},
                              1.0f,
                              0.9f * extent,
                              stone::Falloff::Quadratic,
                              {}});
    s.lights.ambient = {{1.0f, 1.0f, 1.0f}, 0.12f};
    s.stars.enabled = false;
    return {"textured-model", s};
}

struct Rung {
    std::string name;
    std::function<void(stone::Scene&, stone::RenderSettings&)> apply;
};

// The presets, then the balanced preset with one setting moved.
std::vector<Rung> ladder() {
    const auto preset = [](const char* name) {
        return [name](stone::Scene& s, stone::RenderSettings& r) {
            stone::apply_quality_preset(*stone::find_quality_preset(name), s, r);
        };
    };
    const auto balancedWith =
        [preset](std::function<void(stone::Scene&, stone::RenderSettings&)> f) {
            return [preset, f](stone::Scene& s, stone::RenderSettings& r) {
                preset("balanced")(s, r);
                f(s, r);
            };
        };
    using S = stone::Scene;
    using R = stone::RenderSettings;
    return {
        {"fast", preset("fast")},
        {"balanced", preset("balanced")},
        {"exact", preset("exact")},
        {"flat", balancedWith([](S& s, R&) { s.shading = stone::ShadingModel::Flat; })},
        {"gouraud", balancedWith([](S& s, R&) { s.shading = stone::ShadingModel::Gouraud; })},
        {"nearest", balancedWith([](S&, R& r) { r.filter = stone::TextureFilter::Nearest; })},
        {"trilinear", balancedWith([](S&, R& r) { r.filter = stone::TextureFilter::Trilinear; })},
        {"affine", balancedWith([](S&, R& r) { r.perspectiveCorrect = false; })},
        {"subpixel-4", balancedWith([](S&, R& r) { r.subpixelBits = 4; })},
        {"fast-math", balancedWith([](S&, R& r) { r.fastMath = true; })},
        {"lod-25%", balancedWith([](S& s, R&) {
             s.mesh = std::make_shared<const stone::Mesh>(stone::decimate_mesh(*s.mesh, 0.25f));
         })},
        {"ss-2x2", balancedWith([](S&, R& r) { r.supersample = 2; })},
        {"scale-50%", balancedWith([](S&, R& r) { r.renderScale = 0.5f; })},
        {"scale-25%", balancedWith([](S&, R& r) { r.renderScale = 0.25f; })},
        {"pbr", balancedWith([](S& s, R&) { s.shading = stone::ShadingModel::Pbr; })},
    };
}

struct Result {
    std::string scene, rung;
    double medianMs = 0.0;  // of the rounds' medians
    double p25Ms = 0.0;     // the rounds' 25th and 75th percentiles: the interval
    double p75Ms = 0.0;
    std::vector<double> roundMs;
    stone::ImageError error;
    double flipMean = 0.0;
    double flipVsSupersampled = -1.0;  // < 0: not comparable (another shading model)
    std::string reference;
    bool pareto = false;
    std::string dominatedBy;
    std::string withinNoiseOf;  // a more accurate rung, no slower beyond the intervals
};

// The q-quantile (0..1) of `v`, linear between order statistics.
double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double at = q * double(v.size() - 1);
    const std::size_t i = std::size_t(at);
    return i + 1 < v.size() ? v[i] + (v[i + 1] - v[i]) * (at - double(i)) : v[i];
}

// A rung is dominated when another is more accurate and faster beyond both intervals (its 75th
// percentile below this one's 25th); a more accurate rung with a lower median inside the
// intervals leaves it "within noise" of that rung. The rest make the Pareto front.
void judge(std::vector<Result>& results, std::size_t first) {
    constexpr double kSameFlip = 1e-6;
    for (std::size_t a = first; a < results.size(); ++a) {
        Result& A = results[a];
        if (A.flipVsSupersampled < 0) continue;
        A.pareto = true;
        for (std::size_t b = first; b < results.size(); ++b) {
            const Result& B = results[b];
            if (a == b || B.flipVsSupersampled < 0) continue;
            if (!(B.flipVsSupersampled < A.flipVsSupersampled - kSameFlip)) continue;
            if (B.p75Ms < A.p25Ms) {
                A.pareto = false;
                if (A.dominatedBy.empty()) A.dominatedBy = B.rung;
            } else if (B.medianMs <= A.medianMs && A.withinNoiseOf.empty()) {
                A.withinNoiseOf = B.rung;
            }
        }
    }
}

// ---- The plot: median ms (x) against mean FLIP versus the 4x4 reference (y) -------------------

void fill_rect(stone::Image8& im, int x0, int y0, int x1, int y1, std::uint32_t rgb) {
    for (int y = std::max(0, y0); y <= std::min(im.height - 1, y1); ++y)
        for (int x = std::max(0, x0); x <= std::min(im.width - 1, x1); ++x) {
            std::uint8_t* p = &im.rgba[4 * (std::size_t(y) * im.width + x)];
            p[0] = std::uint8_t(rgb >> 16);
            p[1] = std::uint8_t(rgb >> 8);
            p[2] = std::uint8_t(rgb);
            p[3] = 255;
        }
}

void line(stone::Image8& im, double x0, double y0, double x1, double y1, std::uint32_t rgb) {
    const int steps = int(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
    for (int i = 0; i <= steps; ++i) {
        const double t = double(i) / steps;
        const int x = int(std::lround(x0 + (x1 - x0) * t)),
                  y = int(std::lround(y0 + (y1 - y0) * t));
        fill_rect(im, x, y, x, y, rgb);
    }
}

// Text in stb_easy_font's 8-pixel-high strokes, top-left at (x, y).
void text(stone::Image8& im, float x, float y, const std::string& s, std::uint32_t rgb) {
    static char buffer[64 * 1024];
    std::string copy = s;
    const int quads = stb_easy_font_print(x, y, copy.data(), nullptr, buffer, sizeof buffer);
    for (int q = 0; q < quads; ++q) {
        const float* v = reinterpret_cast<const float*>(buffer + q * 64);  // 4 vertices, 16 bytes
        const float x0 = v[0], y0 = v[1], x1 = v[8], y1 = v[9];            // corners 0 and 2
        fill_rect(im, int(std::lround(x0)), int(std::lround(y0)), int(std::lround(x1)) - 1,
                  int(std::lround(y1)) - 1, rgb);
    }
}

// Time on a logarithmic axis (grid at 1, 2 and 5 of each decade), FLIP linear from 0; each rung
// a point with its interval as a bar, its label beside it moved down or to the left until it
// overlaps no other; the Pareto front joined in green, its points green, dominated rungs red, the
// others white.
stone::Image8 plot(const std::vector<const Result*>& rows) {
    constexpr int W = 720, H = 440, left = 44, right = 24, top = 24, bottom = 44;
    stone::Image8 im{W, H, std::vector<std::uint8_t>(std::size_t(W) * H * 4, 0)};
    fill_rect(im, 0, 0, W - 1, H - 1, 0x101018);
    double lo = 1e30, hi = 1e-30, maxFlip = 1e-9;
    for (const Result* r : rows) {
        lo = std::min(lo, std::max(r->p25Ms, 1e-3));
        hi = std::max(hi, r->p75Ms);
        maxFlip = std::max(maxFlip, r->flipVsSupersampled);
    }
    const double logLo = std::floor(std::log10(lo) * 4.0) / 4.0;
    const double logHi = std::max(logLo + 0.25, std::ceil(std::log10(hi) * 4.0) / 4.0);
    maxFlip *= 1.1;
    const auto px = [&](double ms) {
        return left +
               (std::log10(std::max(ms, 1e-3)) - logLo) / (logHi - logLo) * (W - left - right);
    };
    const auto py = [&](double f) { return H - bottom - f / maxFlip * (H - top - bottom); };
    for (int decade = int(std::floor(logLo)); decade <= int(std::ceil(logHi)); ++decade)
        for (double m : {1.0, 2.0, 5.0}) {
            const double ms = m * std::pow(10.0, decade);
            if (std::log10(ms) < logLo - 1e-9 || std::log10(ms) > logHi + 1e-9) continue;
            line(im, px(ms), top, px(ms), H - bottom, 0x262633);
            text(im, float(px(ms)) - 8, H - bottom + 6, app::fixed(ms, ms < 1.0 ? 2 : 0), 0xA0A0A0);
        }
    for (int i = 1; i <= 10; ++i)
        line(im, left, py(maxFlip * i / 10), W - right, py(maxFlip * i / 10), 0x262633);
    line(im, left, H - bottom, W - right, H - bottom, 0xA0A0A0);
    line(im, left, top, left, H - bottom, 0xA0A0A0);
    text(im, W / 2 - 150, H - bottom + 22,
         "median frame time, ms (log scale; bars: 25th-75th percentile of rounds)", 0xC0C0C0);
    text(im, 4, 6,
         "mean FLIP against the 4x4 reference (top of the axis: " + app::fixed(maxFlip, 4) + ")",
         0xC0C0C0);
    text(im, W - 230, top + 6, "green: Pareto front, red: dominated", 0xC0C0C0);
    std::vector<const Result*> front;
    for (const Result* r : rows)
        if (r->pareto) front.push_back(r);
    std::sort(front.begin(), front.end(),
              [](const Result* a, const Result* b) { return a->medianMs < b->medianMs; });
    for (std::size_t i = 1; i < front.size(); ++i)
        line(im, px(front[i - 1]->medianMs), py(front[i - 1]->flipVsSupersampled),
             px(front[i]->medianMs), py(front[i]->flipVsSupersampled), 0x30C050);
    struct Box {
        int x0, y0, x1, y1;
    };
    std::vector<Box> placed;
    const auto free = [&](const Box& b) {
        for (const Box& o : placed)
            if (b.x0 <= o.x1 && o.x0 <= b.x1 && b.y0 <= o.y1 && o.y0 <= b.y1) return false;
        return b.x0 >= 0 && b.x1 < W && b.y0 >= 0 && b.y1 < H;
    };
    const auto color_of = [](const Result* r) -> std::uint32_t {
        return r->pareto ? 0x40F060 : (r->dominatedBy.empty() ? 0xE0E0E0 : 0xF04040);
    };
    const auto point_of = [&](const Result* r) {
        return std::pair{int(std::lround(px(r->medianMs))),
                         int(std::lround(py(r->flipVsSupersampled)))};
    };
    for (const Result* r : rows) {
        const std::uint32_t c = color_of(r);
        const auto [x, y] = point_of(r);
        line(im, px(r->p25Ms), y, px(r->p75Ms), y, c);
        fill_rect(im, x - 3, y - 3, x + 3, y + 3, c);
        placed.push_back({x - 3, y - 3, x + 3, y + 3});
    }
    for (const Result* r : rows) {
        const auto [x, y] = point_of(r);
        const int w = stb_easy_font_width(const_cast<char*>(r->rung.c_str()));
        Box label{x + 6, y - 4, x + 6 + w, y + 5};
        for (int step = 0; step < 24 && !free(label); ++step) {
            const int dy = (step / 2 + 1) * 10 * (step % 2 ? -1 : 1);
            label = step < 12 ? Box{x + 6, y - 4 + dy, x + 6 + w, y + 5 + dy}
                              : Box{x - 6 - w, y - 4 + dy / 2, x - 6, y + 5 + dy / 2};
        }
        placed.push_back(label);
        text(im, float(label.x0), float(label.y0), r->rung, color_of(r));
    }
    return im;
}

// A FLIP heatmap with its colour bar below: magma from 0 to 1, labelled.
stone::Image8 with_color_bar(const stone::Image8& heatmap) {
    constexpr int kBar = 30;
    stone::Image8 out{heatmap.width, heatmap.height + kBar,
                      std::vector<std::uint8_t>(4 * std::size_t(heatmap.width) *
                                                std::size_t(heatmap.height + kBar))};
    std::copy(heatmap.rgba.begin(), heatmap.rgba.end(), out.rgba.begin());
    fill_rect(out, 0, heatmap.height, out.width - 1, out.height - 1, 0x101018);
    const int x0 = 20, x1 = std::max(x0 + 1, heatmap.width - 20);
    std::vector<float> ramp(std::size_t(x1 - x0));
    for (int x = x0; x < x1; ++x) ramp[std::size_t(x - x0)] = float(x - x0) / float(x1 - x0 - 1);
    const stone::Image8 bar = stone::heatmap_image(ramp, x1 - x0, 1);
    for (int y = heatmap.height + 3; y < heatmap.height + 13; ++y)
        std::copy_n(bar.rgba.begin(), bar.rgba.size(),
                    out.rgba.begin() + 4 * (std::size_t(y) * out.width + x0));
    text(out, float(x0) - 2, float(heatmap.height + 16), "0", 0xC0C0C0);
    text(out, float(x1) - 4, float(heatmap.height + 16), "1", 0xC0C0C0);
    text(out, float((x0 + x1) / 2 - 14), float(heatmap.height + 16), "FLIP", 0xC0C0C0);
    return out;
}

}  // namespace

int run_accuracy(const std::vector<std::string>& args) {
    std::string outDir = "accuracy";
    std::string modelPath = "/usr/share/assimp/models/OBJ/spider.obj";
    bool asJson = false;
    int width = 640, height = 360, frames = 3, rounds = 7, threads = 0;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        const auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw Error(a + " needs a value");
            return args[++i];
        };
        if (a == "--out")
            outDir = value();
        else if (a == "--json")
            asJson = true;
        else if (a == "--model")
            modelPath = value();
        else if (a == "--size")
            app::parse_size(a, value(), width, height, 4096);
        else if (a == "--frames")
            frames = app::parse_int(a, value(), 1, 1000);
        else if (a == "--rounds")
            rounds = app::parse_int(a, value(), 1, 1000);
        else if (a == "--threads")
            threads = app::parse_int(a, value(), 0, 256);
        else
            throw Error(
                "accuracy: unknown option '" + a +
                "' (options: --out DIR, --json, --model FILE, --size WxH, --frames N, --rounds N, "
                "--threads N)");
    }
    std::filesystem::create_directories(outDir);

    std::vector<NamedScene> scenes = {circle_scene(), sphere_scene(),
                                      model_scene(modelPath, float(width) / float(height))};
    const std::vector<Rung> rungs = ladder();
    std::vector<Result> results;
    for (const NamedScene& named : scenes) {
        stone::RenderSettings base;
        base.width = width;
        base.height = height;
        base.threads = threads;
        base.timeSeconds = 2.0f;  // the pulse at its widest
        std::fprintf(stderr, "accuracy: %s references\n", named.name.c_str());
        stone::Scene blinn = named.scene;
        blinn.shading = stone::ShadingModel::Phong;
        stone::Scene pbr = named.scene;
        pbr.shading = stone::ShadingModel::Pbr;
        const stone::Image8 ref1 = stone::render_reference(blinn, base, 1);
        const stone::Image8 ref4 = stone::render_reference(blinn, base, 4);
        const stone::Image8 refPbr = stone::render_reference(pbr, base, 1);
        stone::write_png(outDir + "/" + named.name + "-reference.png", ref1);
        stone::write_png(outDir + "/" + named.name + "-reference-4x4.png", ref4);

        const std::size_t first = results.size();
        // Each rung's own renderer (its caches stay warm between rounds), scene and settings.
        struct Prepared {
            stone::Scene scene;
            stone::RenderSettings settings;
            std::unique_ptr<stone::Renderer> renderer;
        };
        std::vector<Prepared> prepared;
        for (const Rung& rung : rungs) {
            std::fprintf(stderr, "accuracy: %s %s\n", named.name.c_str(), rung.name.c_str());
            Prepared p{named.scene, base, std::make_unique<stone::Renderer>()};
            rung.apply(p.scene, p.settings);
            const bool isPbr = p.scene.shading == stone::ShadingModel::Pbr;
            const bool super = p.settings.supersample > 1;
            const stone::Image8& ref = isPbr ? refPbr : (super ? ref4 : ref1);
            const stone::RungMeasurement m =
                stone::measure_rung(*p.renderer, p.scene, p.settings, 1, ref);
            Result r;
            r.scene = named.name;
            r.rung = rung.name;
            r.error = m.error;
            r.flipMean = m.flip.mean;
            r.reference = isPbr ? "pbr 1x" : (super ? "4x4" : "1x");
            if (!isPbr)
                r.flipVsSupersampled = super ? m.flip.mean : stone::flip(ref4, m.image).mean;
            const std::string stem = outDir + "/" + named.name + "-" + rung.name;
            stone::write_png(stem + ".png", m.image);
            stone::write_png(stem + "-flip.png", with_color_bar(stone::flip_heatmap(m.flip)));
            results.push_back(r);
            prepared.push_back(std::move(p));
        }
        // Timing, interleaved: every round runs each rung for `frames` frames in turn, so a slow
        // spell of the host falls on every rung alike; a round's figure is its frames' median.
        std::fprintf(stderr, "accuracy: %s timing, %d rounds\n", named.name.c_str(), rounds);
        for (int round = 0; round < rounds; ++round)
            for (std::size_t i = 0; i < prepared.size(); ++i) {
                Prepared& p = prepared[i];
                std::vector<double> ms;
                stone::Frame frame;
                for (int f = 0; f < frames; ++f)
                    ms.push_back(p.renderer->render(p.scene, p.settings, {}, frame).times.totalMs);
                results[first + i].roundMs.push_back(quantile(ms, 0.5));
            }
        for (std::size_t i = first; i < results.size(); ++i) {
            Result& r = results[i];
            r.medianMs = quantile(r.roundMs, 0.5);
            r.p25Ms = quantile(r.roundMs, 0.25);
            r.p75Ms = quantile(r.roundMs, 0.75);
        }
        judge(results, first);
        std::vector<const Result*> rows;
        for (std::size_t i = first; i < results.size(); ++i)
            if (results[i].flipVsSupersampled >= 0) rows.push_back(&results[i]);
        stone::write_png(outDir + "/" + named.name + "-pareto.png", plot(rows));
    }

    // ---- Report
    std::ostringstream md;
    md << "# Accuracy ladder\n\n"
       << width << "x" << height << ". Timing interleaved: " << rounds
       << " rounds, each running every rung for " << frames
       << " frames in turn; a rung's time is the median of its rounds' medians, its interval "
          "the 25th to 75th percentile of the rounds. Errors against the reference renderer "
          "(double precision; `1x` one sample per pixel centre, `4x4` supersampled, `pbr 1x` the "
          "physically based model). \"FLIP vs 4x4\" scores every Blinn-Phong rung against the "
          "supersampled reference, so aliasing counts. A rung is dominated when another is "
          "faster beyond both intervals and no less accurate; a more accurate rung within the "
          "intervals leaves it \"within noise\". Plots: `<scene>-pareto.png` (x: median ms, log "
          "scale, with the intervals; y: FLIP vs 4x4; green = Pareto front, red = dominated). "
          "Heatmaps: `<scene>-<rung>-flip.png` (magma, with its colour bar).\n";
    json j;
    j["size"] = {width, height};
    j["frames"] = frames;
    j["rounds"] = rounds;
    j["rungs"] = json::array();
    for (const NamedScene& named : scenes) {
        md << "\n## " << named.name << "\n\n"
           << "| rung | median ms | interval ms | PSNR dB | max error | mean FLIP | FLIP vs 4x4 | "
              "reference | note |\n|---|---:|---:|---:|---:|---:|---:|---|---|\n";
        for (const Result& r : results) {
            if (r.scene != named.name) continue;
            const std::string psnr =
                std::isinf(r.error.psnrDb) ? "inf" : app::fixed(r.error.psnrDb, 2);
            std::string note = r.pareto ? "Pareto front"
                               : !r.dominatedBy.empty()
                                   ? "slower and less accurate than " + r.dominatedBy
                                   : "";
            if (!r.withinNoiseOf.empty())
                note +=
                    (note.empty() ? "" : "; ") + std::string("within noise of ") + r.withinNoiseOf;
            md << "| " << r.rung << " | " << app::fixed(r.medianMs, 2) << " | "
               << app::fixed(r.p25Ms, 2) << "-" << app::fixed(r.p75Ms, 2) << " | " << psnr << " | "
               << app::fixed(r.error.maxAbsError, 4) << " | " << app::fixed(r.flipMean, 5) << " | "
               << (r.flipVsSupersampled < 0 ? "-" : app::fixed(r.flipVsSupersampled, 5)) << " | "
               << r.reference << " | " << note << " |\n";
            json row = {
                {"scene", r.scene},
                {"name", r.rung},
                {"median_ms", r.medianMs},
                {"p25_ms", r.p25Ms},
                {"p75_ms", r.p75Ms},
                {"max_abs_error", r.error.maxAbsError},
                {"mean_abs_error", r.error.meanAbsError},
                {"flip_mean", r.flipMean},
                {"reference", r.reference},
                {"pareto", r.pareto},
                {"dominated_by", r.dominatedBy.empty() ? json(nullptr) : json(r.dominatedBy)},
                {"within_noise_of",
                 r.withinNoiseOf.empty() ? json(nullptr) : json(r.withinNoiseOf)}};
            row["psnr_db"] = std::isinf(r.error.psnrDb) ? json(nullptr) : json(r.error.psnrDb);
            row["flip_mean_vs_supersampled"] =
                r.flipVsSupersampled < 0 ? json(nullptr) : json(r.flipVsSupersampled);
            j["rungs"].push_back(row);
        }
    }
    stone::write_file(outDir + "/accuracy.md", md.str());
    stone::write_file(outDir + "/accuracy.json", j.dump(2) + "\n");
    if (asJson)
        std::cout << j.dump(2) << "\n";
    else
        std::cout << md.str();
    std::fprintf(stderr, "accuracy: wrote %s/accuracy.md, accuracy.json, plots and heatmaps\n",
                 outDir.c_str());
    return 0;
}
