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

#include "format.h"
#include "host.h"
#include "presets.h"
#include "stone/assets/file_io.h"
#include "stone/assets/image_io.h"
#include "stone/assets/mesh_io.h"
#include "stone/assets/scene_io.h"
#include "stone/measure/accuracy.h"
#include "stone/measure/flip.h"
#include "stone/measure/image_metrics.h"
#include "stone/measure/ladder_plot.h"
#include "stone/measure/quality.h"
#include "stone/measure/reference_render.h"
#include "stone/model/error.h"
#include "stone/model/mesh_shapes.h"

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

// A textured real model, lit by the circle's directional light and framed as the lab opens a
// mesh (stone::frame_mesh: from the side that light falls on), with a point light above it on the
// camera's side.
NamedScene model_scene(const std::string& path, float aspect) {
    stone::LoadedMesh loaded = stone::load_mesh(path);
    stone::Scene s;
    const stone::Bounds b = stone::compute_bounds(loaded.mesh);
    const glm::vec3 centre = (b.min + b.max) * 0.5f;
    const float extent = glm::length(b.max - b.min);
    s.mesh = std::make_shared<const stone::Mesh>(std::move(loaded.mesh));
    s.lights.directional.push_back({true, {-0.577f, -0.577f, 0.577f}, {0.75f, 0.75f, 0.94f}, 1.0f});
    s.lights.ambient = {{1.0f, 1.0f, 1.0f}, 0.12f};
    s.stars.enabled = false;
    s.camera.fovYDegrees = 45.0f;
    stone::frame_mesh(s, aspect);
    const glm::vec3 towardEye = glm::normalize(s.camera.eye - s.camera.target);
    s.lights.point.push_back({true,
                              centre + (glm::vec3(0.0f, 0.4f, 0.0f) + 0.3f * towardEye) * extent,
                              {1.0f, 1.0f, 0.6f},
                              1.0f,
                              0.9f * extent,
                              stone::Falloff::Quadratic,
                              {}});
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
            app::apply_preset(*stone::find_quality_preset(name), s, r);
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
        {"lod-25%", balancedWith([](S& s, R&) { s.mesh = app::mesh_at_share(s.mesh, 0.25f); })},
        {"ss-2x2", balancedWith([](S&, R& r) { r.supersample = 2; })},
        {"scale-50%", balancedWith([](S&, R& r) { r.renderScale = 0.5f; })},
        {"scale-25%", balancedWith([](S&, R& r) { r.renderScale = 0.25f; })},
        {"pbr", balancedWith([](S& s, R&) { s.shading = stone::ShadingModel::Pbr; })},
    };
}

struct Result {
    std::string scene;
    // Its name (the rung's), time (median of the rounds' medians, 25th-75th percentile of the
    // rounds), FLIP against the 4x4 reference (< 0: not comparable, another shading model) and
    // the judgement.
    stone::LadderPoint ladder;
    stone::SpeedUp speedUp;  // on balanced
    stone::ImageError error;
    double flipMean = 0.0;
    std::string reference;
    std::size_t triangles = 0;  // in the mesh the rung draws
};

// stone::judge_ladder over one scene's rungs (results[first..]).
void judge(std::vector<Result>& results, std::size_t first) {
    std::vector<stone::LadderPoint> points;
    for (std::size_t i = first; i < results.size(); ++i) points.push_back(results[i].ladder);
    stone::judge_ladder(points);
    for (std::size_t i = first; i < results.size(); ++i) results[i].ladder = points[i - first];
}

// ---- The plot: median ms (x) against mean FLIP versus the 4x4 reference (y) -------------------

// The plot of one scene's comparable rungs (stone::ladder_plot).
stone::Image8 plot(const std::vector<const Result*>& rows) {
    std::vector<stone::LadderPoint> points;
    for (const Result* r : rows) points.push_back(r->ladder);
    return stone::ladder_plot(points, "mean FLIP against the 4x4 reference");
}

// A FLIP heatmap with its colour bar below: magma from 0 to 1, labelled.
stone::Image8 with_color_bar(const stone::Image8& heatmap) {
    constexpr int kBar = 30;
    stone::Image8 out{heatmap.width, heatmap.height + kBar,
                      std::vector<std::uint8_t>(4 * std::size_t(heatmap.width) *
                                                std::size_t(heatmap.height + kBar))};
    std::copy(heatmap.rgba.begin(), heatmap.rgba.end(), out.rgba.begin());
    stone::fill_rect(out, 0, heatmap.height, out.width - 1, out.height - 1, 0x101018);
    const int x0 = 20, x1 = std::max(x0 + 1, heatmap.width - 20);
    std::vector<float> ramp(std::size_t(x1 - x0));
    for (int x = x0; x < x1; ++x) ramp[std::size_t(x - x0)] = float(x - x0) / float(x1 - x0 - 1);
    const stone::Image8 bar = stone::heatmap_image(ramp, x1 - x0, 1);
    for (int y = heatmap.height + 3; y < heatmap.height + 13; ++y)
        std::copy_n(bar.rgba.begin(), bar.rgba.size(),
                    out.rgba.begin() + 4 * (std::size_t(y) * out.width + x0));
    stone::draw_text(out, float(x0) - 2, float(heatmap.height + 16), "0", 0xC0C0C0);
    stone::draw_text(out, float(x1) - 4, float(heatmap.height + 16), "1", 0xC0C0C0);
    stone::draw_text(out, float((x0 + x1) / 2 - 14), float(heatmap.height + 16), "FLIP", 0xC0C0C0);
    return out;
}

// The scene's references, then each rung's image and errors against them (images and heatmaps
// written to outDir); appends one Result a rung and returns the rungs ready to time, each with
// its own renderer (its buffers stay allocated between rounds), held in `renderers`.
std::vector<stone::TimedRung> measure_errors(
    const NamedScene& named, const stone::RenderSettings& base, const std::vector<Rung>& rungs,
    const std::string& outDir, std::vector<Result>& results,
    std::vector<std::unique_ptr<stone::Renderer>>& renderers) {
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

    std::vector<stone::TimedRung> prepared;
    for (const Rung& rung : rungs) {
        std::fprintf(stderr, "accuracy: %s %s\n", named.name.c_str(), rung.name.c_str());
        stone::TimedRung p{renderers.emplace_back(std::make_unique<stone::Renderer>()).get(),
                           named.scene, base};
        rung.apply(p.scene, p.settings);
        const bool isPbr = p.scene.shading == stone::ShadingModel::Pbr;
        const bool super = p.settings.supersample > 1;
        const stone::Image8& ref = isPbr ? refPbr : (super ? ref4 : ref1);
        const stone::RungMeasurement m =
            stone::measure_rung(*p.renderer, p.scene, p.settings, 1, ref);
        Result r;
        r.scene = named.name;
        r.ladder.name = rung.name;
        r.error = m.error;
        r.flipMean = m.flip.mean;
        r.reference = isPbr ? "pbr 1x" : (super ? "4x4" : "1x");
        r.triangles = p.scene.mesh ? p.scene.mesh->triangle_count() : 0;
        if (!isPbr) r.ladder.error = super ? m.flip.mean : stone::flip(ref4, m.image).mean;
        const std::string stem = outDir + "/" + named.name + "-" + rung.name;
        stone::write_png(stem + ".png", m.image);
        stone::write_png(stem + "-flip.png", with_color_bar(stone::flip_heatmap(m.flip)));
        results.push_back(r);
        prepared.push_back(std::move(p));
    }
    return prepared;
}

// Timing, interleaved (stone::time_interleaved): a rung's time is the median of its rounds with
// their 25th and 75th percentiles, and its speed-up balanced's round figures over its own.
// `timed` are the rungs' Results.
void time_rungs(const std::vector<stone::TimedRung>& rungs, int frames, int rounds, Result* timed) {
    const std::vector<std::vector<double>> figures = stone::time_interleaved(rungs, frames, rounds);
    const std::vector<double>* balanced = nullptr;
    for (std::size_t i = 0; i < rungs.size(); ++i)
        if (timed[i].ladder.name == "balanced") balanced = &figures[i];
    for (std::size_t i = 0; i < rungs.size(); ++i) {
        stone::set_times(timed[i].ladder, figures[i]);
        if (balanced) timed[i].speedUp = stone::speed_up(*balanced, figures[i]);
    }
}

// One scene's rungs measured, timed, judged and plotted.
void measure_scene(const NamedScene& named, const app::AccuracyCommand& c,
                   const std::vector<Rung>& rungs, std::vector<Result>& results) {
    stone::RenderSettings base;
    base.width = c.width;
    base.height = c.height;
    base.threads = c.threads;
    base.timeSeconds = 2.0f;  // the pulse at its widest
    const std::size_t first = results.size();
    std::vector<std::unique_ptr<stone::Renderer>> renderers;
    const std::vector<stone::TimedRung> prepared =
        measure_errors(named, base, rungs, c.outDir, results, renderers);
    std::fprintf(stderr, "accuracy: %s timing, %d rounds\n", named.name.c_str(), c.rounds);
    time_rungs(prepared, c.frames, c.rounds, &results[first]);
    judge(results, first);
    std::vector<const Result*> rows;
    for (std::size_t i = first; i < results.size(); ++i)
        if (results[i].ladder.error >= 0) rows.push_back(&results[i]);
    stone::write_png(c.outDir + "/" + named.name + "-pareto.png", plot(rows));
}

json result_json(const Result& r) {
    json row = {
        {"scene", r.scene},
        {"name", r.ladder.name},
        {"median_ms", r.ladder.medianMs},
        {"p25_ms", r.ladder.p25Ms},
        {"p75_ms", r.ladder.p75Ms},
        {"max_abs_error", r.error.maxAbsError},
        {"mean_abs_error", r.error.meanAbsError},
        {"flip_mean", r.flipMean},
        {"reference", r.reference},
        {"triangles", r.triangles},
        {"pareto", r.ladder.pareto},
        {"dominated_by", r.ladder.dominatedBy.empty() ? json(nullptr) : json(r.ladder.dominatedBy)},
        {"within_noise_of",
         r.ladder.withinNoiseOf.empty() ? json(nullptr) : json(r.ladder.withinNoiseOf)}};
    row["speedup_vs_balanced"] = {
        {"median", r.speedUp.median}, {"p25", r.speedUp.p25}, {"p75", r.speedUp.p75}};
    row["psnr_db"] = std::isinf(r.error.psnrDb) ? json(nullptr) : json(r.error.psnrDb);
    row["flip_mean_vs_supersampled"] = r.ladder.error < 0 ? json(nullptr) : json(r.ladder.error);
    return row;
}

// Where the ladder was timed.
struct Timing {
    app::Host host;
    int threads;
    double roundTripNs;
    std::vector<app::CpuSpeed> speeds;
};

// The Markdown report: where and how it was measured, then a table a scene.
std::string report_markdown(const app::AccuracyCommand& c, const Timing& timing,
                            const std::vector<NamedScene>& scenes,
                            const std::vector<Result>& results) {
    std::ostringstream md;
    md << "# Accuracy ladder\n\n"
       << app::describe(timing.host) << " " << timing.threads
       << " thread(s); core-to-core round trip " << app::fixed(timing.roundTripNs, 0)
       << " ns before the timing; the same arithmetic pinned to each CPU: "
       << app::describe(timing.speeds) << ".\n\n"
       << c.width << "x" << c.height << ". Timing interleaved: " << c.rounds
       << " rounds, each running every rung in turn for untimed frames (at least one, for at "
          "least "
       << app::fixed(stone::kRungWarmUpMs, 0) << " ms: its data back in cache) and " << c.frames
       << " timed frames; a rung's time is the median of its rounds' medians, its interval "
          "the 25th to 75th percentile of the rounds; its speed-up is balanced's time over "
          "its own in each round (median, 25th-75th percentile), a ratio of two rungs timed "
          "milliseconds apart. Errors against the reference renderer "
          "(double precision; `1x` one sample per pixel centre, `4x4` supersampled, `pbr 1x` the "
          "physically based model). \"FLIP vs 4x4\" scores every Blinn-Phong rung against the "
          "supersampled reference, so aliasing counts. A rung is dominated when another is "
          "faster beyond both intervals and no less accurate; a more accurate rung within the "
          "intervals leaves it \"within noise\". Plots: `<scene>-pareto.png` (x: median ms, log "
          "scale, with the intervals; y: FLIP vs 4x4, log scale; green = Pareto front, red = "
          "dominated). "
          "Heatmaps: `<scene>-<rung>-flip.png` (magma, with its colour bar).\n";
    for (const NamedScene& named : scenes) {
        md << "\n## " << named.name << "\n\n"
           << "| rung | triangles | median ms | interval ms | speed-up | PSNR dB | max error | "
              "mean FLIP | FLIP vs 4x4 | reference | note |\n"
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
        for (const Result& r : results) {
            if (r.scene != named.name) continue;
            const std::string psnr =
                std::isinf(r.error.psnrDb) ? "inf" : app::fixed(r.error.psnrDb, 2);
            std::string note = r.ladder.pareto ? "Pareto front"
                               : !r.ladder.dominatedBy.empty()
                                   ? "slower and less accurate than " + r.ladder.dominatedBy
                                   : "";
            if (!r.ladder.withinNoiseOf.empty())
                note += (note.empty() ? "" : "; ") + std::string("within noise of ") +
                        r.ladder.withinNoiseOf;
            md << "| " << r.ladder.name << " | " << r.triangles << " | "
               << app::fixed(r.ladder.medianMs, 2) << " | " << app::fixed(r.ladder.p25Ms, 2) << "-"
               << app::fixed(r.ladder.p75Ms, 2) << " | " << app::fixed(r.speedUp.median, 2) << "x ("
               << app::fixed(r.speedUp.p25, 2) << "-" << app::fixed(r.speedUp.p75, 2) << ") | "
               << psnr << " | " << app::fixed(r.error.maxAbsError, 4) << " | "
               << app::fixed(r.flipMean, 5) << " | "
               << (r.ladder.error < 0 ? "-" : app::fixed(r.ladder.error, 5)) << " | " << r.reference
               << " | " << note << " |\n";
        }
    }
    return md.str();
}

}  // namespace

int app::run_accuracy(const AccuracyCommand& c) {
    std::filesystem::create_directories(c.outDir);
    const std::vector<NamedScene> scenes = {
        circle_scene(), sphere_scene(), model_scene(c.modelPath, float(c.width) / float(c.height))};
    const std::vector<Rung> rungs = ladder();
    const Timing timing{app::host(), app::threads_used(c.threads), app::core_round_trip_ns(),
                        app::cpu_speeds()};
    std::vector<Result> results;
    for (const NamedScene& named : scenes) measure_scene(named, c, rungs, results);

    const std::string md = report_markdown(c, timing, scenes, results);
    json j;
    j["cpu"] = timing.host.cpu;
    j["vendor"] = timing.host.vendor;
    j["compiler"] = timing.host.compiler;
    j["threads"] = timing.threads;
    j["core_round_trip_ns"] = timing.roundTripNs;
    j["cpu_probe_ms"] = app::to_json(timing.speeds);
    j["size"] = {c.width, c.height};
    j["frames"] = c.frames;
    j["rounds"] = c.rounds;
    j["rungs"] = json::array();
    for (const Result& r : results) j["rungs"].push_back(result_json(r));
    stone::write_file(c.outDir + "/accuracy.md", md);
    stone::write_file(c.outDir + "/accuracy.json", j.dump(2) + "\n");
    if (c.asJson)
        std::cout << j.dump(2) << "\n";
    else
        std::cout << md;
    std::fprintf(stderr, "accuracy: wrote %s/accuracy.md, accuracy.json, plots and heatmaps\n",
                 c.outDir.c_str());
    return 0;
}
