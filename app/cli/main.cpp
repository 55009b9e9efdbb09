// stonelab-cli: the headless front end. Subcommands render, inspect, bench, bench-suite, soak,
// compare, accuracy and info (each with --help). Every failure prints one "error: ..." line on
// stderr and exits 1, or 2 for a usage error.
#include <sys/resource.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "accuracy.h"
#include "arguments.h"
#include "bench_suite.h"
#include "gl_context.h"
#include "gl_renderer.h"
#include "host.h"
#include "inspection_json.h"
#include "presets.h"
#include "soak.h"
#include "stone/assets/image_io.h"
#include "stone/assets/mesh_io.h"
#include "stone/assets/scene_io.h"
#include "stone/measure/flip.h"
#include "stone/measure/image_metrics.h"
#include "stone/measure/quality.h"
#include "stone/model/error.h"
#include "stone/model/mesh_shapes.h"
#include "stone/pipeline/render.h"
#include "stone/pipeline/resolve.h"

namespace {

using stone::Error;

// ---- Scene options -----------------------------------------------------------------------------

// Options every scene-drawing command takes.
class SceneOptions {
  public:
    struct Drawing {
        stone::Scene scene;
        stone::RenderSettings settings;
    };

    void add_to(CLI::App& command) {
        command_ = &command;
        command
            .add_option("--scene", scenePath_, "scene JSON (default: the built-in Stone Circle)")
            ->type_name("FILE");
        command
            .add_option("--mesh", meshPath_,
                        "replace the scene's mesh (.obj .ply .off .stl .gltf .glb) at the origin "
                        "with its own materials, framed (--eye/--target move it), as the lab "
                        "opens one")
            ->type_name("FILE");
        app::add_int(command, "--sphere", sphereTriangles_, 8, 20'000'000,
                     "replace the mesh with a UV sphere of about N triangles covering ~31% of "
                     "the frame (the benchmark sphere)");
        command
            .add_option_function<std::string>(
                "--lod",
                [this](const std::string& text) {
                    lod_ = app::parse_number("--lod", text);
                    if (!(*lod_ > 0.0f && *lod_ <= 1.0f))
                        throw CLI::ValidationError(
                            "--lod",
                            "expects a share of the triangles in (0, 1] (got " + text + ")");
                },
                "decimate the mesh to that share of its triangles (0..1]; over a preset's")
            ->type_name("SHARE");
        add_settings(command);
        add_scene_edits(command);
    }

    // The scene file (or the built-in scene) with the options over it: render settings first
    // (their order on the command line kept, so a later option overrides an earlier one and a
    // preset), then the mesh, then the camera and shading. Warnings go to stderr.
    Drawing build() const {
        stone::LoadedScene loaded =
            stone::load_scene(scenePath_.empty() ? stone::builtin_scene_path() : scenePath_);
        for (const std::string& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
        Drawing d{std::move(loaded.scene), loaded.settings.value_or(stone::RenderSettings{})};
        const std::vector<const Edit*> edits = edits_in_order();
        for (const Edit* e : edits)
            if (e->settings) e->settings(d.settings);
        stone::Scene& scene = d.scene;
        const float aspect = float(d.settings.width) / float(d.settings.height);
        if (!meshPath_.empty()) {
            stone::LoadedMesh mesh = stone::load_mesh(meshPath_);
            for (const std::string& w : mesh.warnings) std::cerr << "warning: " << w << "\n";
            stone::open_mesh(scene, std::make_shared<const stone::Mesh>(std::move(mesh.mesh)),
                             meshPath_, aspect);
        }
        if (sphereTriangles_ > 0) {
            // The benchmark sphere: radius 1, seen from 3.05 units so it covers ~31% of a 16:9
            // frame at the scene's 45 degree field of view.
            scene.mesh = std::make_shared<const stone::Mesh>(
                stone::make_uv_sphere(std::size_t(sphereTriangles_)));
            scene.meshPath = "sphere";
            scene.camera.eye = {0.0f, 0.0f, 3.05f};
            scene.camera.target = {0.0f, 0.0f, 0.0f};
            scene.camera.fovYDegrees = 45.0f;
        }
        // The share of the triangles drawn: --lod's, else the last preset's at this size.
        const stone::QualityPreset* preset = nullptr;
        for (const Edit* e : edits)
            if (e->preset) preset = e->preset;
        const float share = preset ? app::preset_share(*preset, scene.mesh, d.settings) : 1.0f;
        scene.mesh = app::mesh_at_share(scene.mesh, lod_.value_or(share));
        for (const Edit* e : edits)
            if (e->scene) e->scene(scene);
        return d;
    }

  private:
    using SettingEdit = std::function<void(stone::RenderSettings&)>;
    using SceneEdit = std::function<void(stone::Scene&)>;
    struct Edit {
        SettingEdit settings;
        SceneEdit scene;
        const stone::QualityPreset* preset = nullptr;  // for its share of the mesh
    };

    // An option whose text becomes an edit (parse throws CLI::ValidationError on a bad value).
    void add_edit(CLI::App& command, const std::string& flag, const std::string& type,
                  const std::string& help, std::function<Edit(const std::string&)> parse) {
        command
            .add_option_function<std::string>(
                flag, [this, flag, parse](const std::string& text) { edits_[flag] = parse(text); },
                help)
            ->type_name(type);
    }
    void add_flag_edit(CLI::App& command, const std::string& flag, const std::string& help,
                       Edit edit) {
        command.add_flag_callback(
            flag, [this, flag, edit] { edits_[flag] = edit; }, help);
    }

    void add_settings(CLI::App& command) {
        using S = stone::RenderSettings;
        auto setting = [](SettingEdit e) { return Edit{std::move(e), {}}; };
        add_edit(command, "--size", "WxH", "image size (default 1280x720)", [=](const auto& t) {
            int w = 0, h = 0;
            app::parse_size("--size", t, w, h, 16384);
            return setting([w, h](S& s) { s.width = w, s.height = h; });
        });
        add_edit(command, "--time", "SECONDS", "animation time (the point light's pulse)",
                 [=](const auto& t) {
                     const float v = app::parse_number("--time", t);
                     return setting([v](S& s) { s.timeSeconds = v; });
                 });
        add_edit(command, "--threads", "N", "worker threads (0 = one per hardware thread)",
                 [=](const auto& t) {
                     const int n = app::parse_int("--threads", t, 0, 256);
                     return setting([n](S& s) { s.threads = n; });
                 });
        add_edit(command, "--filter", "NAME", "texture filter: nearest, bilinear or trilinear",
                 [=](const auto& t) {
                     const auto f = stone::parse_texture_filter(t);
                     if (!f)
                         throw CLI::ValidationError(
                             "--filter",
                             "must be nearest, bilinear or trilinear (got '" + t + "')");
                     return setting([f = *f](S& s) { s.filter = f; });
                 });
        add_edit(command, "--wrap", "NAME", "texture wrap: repeat or clamp", [=](const auto& t) {
            const auto w = stone::parse_texture_wrap(t);
            if (!w)
                throw CLI::ValidationError("--wrap", "must be repeat or clamp (got '" + t + "')");
            return setting([w = *w](S& s) { s.wrap = w; });
        });
        add_edit(command, "--preset", "NAME",
                 "the ladder's presets: fast, balanced or exact (a later option overrides it)",
                 [=](const auto& t) {
                     const stone::QualityPreset* p = stone::find_quality_preset(t);
                     if (!p)
                         throw CLI::ValidationError(
                             "--preset", "must be fast, balanced or exact (got '" + t + "')");
                     return Edit{[p](S& s) {
                                     stone::Scene ignored;
                                     stone::apply_quality_preset(*p, ignored, s);
                                 },
                                 [p](stone::Scene& scene) { scene.shading = p->shading; }, p};
                 });
        add_edit(command, "--subpixel-bits", "4|8",
                 "vertex snapping grid (default 8: 16.8 fixed point)", [=](const auto& t) {
                     const int bits = app::parse_int("--subpixel-bits", t, 4, 8);
                     if (bits != 4 && bits != 8)
                         throw CLI::ValidationError("--subpixel-bits",
                                                    "must be 4 or 8 (got " + t + ")");
                     return setting([bits](S& s) { s.subpixelBits = bits; });
                 });
        add_edit(command, "--supersample", "1|2|4", "samples per pixel per axis",
                 [=](const auto& t) {
                     const int n = app::parse_int("--supersample", t, 1, 4);
                     if (n == 3)
                         throw CLI::ValidationError("--supersample", "must be 1, 2 or 4 (got 3)");
                     return setting([n](S& s) { s.supersample = n; });
                 });
        add_edit(command, "--render-scale", "S",
                 "draw at S (1/16 to 1) of the size per axis, upscaled bilinearly",
                 [=](const auto& t) {
                     const float v = app::parse_number("--render-scale", t, 1.0f / 16.0f, 1.0f);
                     return setting([v](S& s) { s.renderScale = v; });
                 });
        add_edit(command, "--point-size", "PIXELS",
                 "a point cloud's points (a file with vertices and no faces): squares this many "
                 "pixels across (default 3)",
                 [=](const auto& t) {
                     const float v = app::parse_number("--point-size", t, 1.0f, 64.0f);
                     return setting([v](S& s) { s.pointSize = v; });
                 });
        add_flag_edit(command, "--no-cull", "draw back faces",
                      setting([](S& s) { s.backfaceCulling = false; }));
        add_flag_edit(command, "--affine", "affine (not perspective-correct) interpolation",
                      setting([](S& s) { s.perspectiveCorrect = false; }));
        add_flag_edit(command, "--no-texture", "ignore the materials' textures",
                      setting([](S& s) { s.textures = false; }));
        add_flag_edit(command, "--fast-math", "approximate specular power (Schlick's rational)",
                      setting([](S& s) { s.fastMath = true; }));
        add_flag_edit(command, "--general-pixel-stage",
                      "the unspecialised pixel stage (the same image, for comparison)",
                      setting([](S& s) { s.specialisePixelStage = false; }));
    }

    void add_scene_edits(CLI::App& command) {
        auto scene_edit = [](SceneEdit e) { return Edit{{}, std::move(e)}; };
        add_edit(command, "--shading", "MODEL", "flat, gouraud, phong or pbr", [=](const auto& t) {
            const auto m = stone::parse_shading_model(t);
            if (!m)
                throw CLI::ValidationError("--shading",
                                           "must be flat, gouraud, phong or pbr (got '" + t + "')");
            return scene_edit([m = *m](stone::Scene& s) { s.shading = m; });
        });
        using Camera = stone::Camera;
        const auto vec3 = [this, &command, scene_edit](const std::string& flag,
                                                       const std::string& help,
                                                       glm::vec3 Camera::*field) {
            add_edit(command, flag, "X,Y,Z", help, [flag, field, scene_edit](const std::string& t) {
                const glm::vec3 v = app::parse_vec3(flag, t);
                return scene_edit([v, field](stone::Scene& s) { s.camera.*field = v; });
            });
        };
        vec3("--eye", "camera position", &Camera::eye);
        vec3("--target", "the point the camera looks at", &Camera::target);
        const auto number = [this, &command, scene_edit](const std::string& flag,
                                                         const std::string& help,
                                                         float Camera::*field) {
            add_edit(command, flag, "X", help, [flag, field, scene_edit](const std::string& t) {
                const float v = app::parse_number(flag, t);
                return scene_edit([v, field](stone::Scene& s) { s.camera.*field = v; });
            });
        };
        number("--fov", "vertical field of view in degrees", &Camera::fovYDegrees);
        number("--near", "near plane distance", &Camera::nearPlane);
        number("--far", "far plane distance", &Camera::farPlane);
        add_flag_edit(command, "--no-stars", "hide the star field",
                      scene_edit([](stone::Scene& s) { s.stars.enabled = false; }));
    }

    std::vector<const Edit*> edits_in_order() const {
        std::vector<const Edit*> in;
        for (const CLI::Option* option : command_->parse_order()) {
            const auto e = edits_.find(option->get_name());
            if (e != edits_.end()) in.push_back(&e->second);
        }
        return in;
    }

    const CLI::App* command_ = nullptr;
    std::string scenePath_;
    std::string meshPath_;
    int sphereTriangles_ = 0;
    std::optional<float> lod_;
    std::map<std::string, Edit> edits_;  // by option name
};

const char* kViewHelp =
    "in pipeline order: setup (primitive setup), bins (binning), overdraw (rasterizer), normals, "
    "lighting, uv (pixel stage), depth (output merge), color (the output, the default)";

CLI::Option* add_view(CLI::App& command, stone::View& view) {
    return command
        .add_option_function<std::string>(
            "--view",
            [&view](const std::string& name) {
                const auto v = stone::parse_view(name);
                if (!v)
                    throw CLI::ValidationError(
                        "--view",
                        "must be setup, bins, overdraw, normals, lighting, uv, depth or color "
                        "(got '" +
                            name + "')");
                view = *v;
            },
            kViewHelp)
        ->type_name("VIEW");
}

// ---- render ------------------------------------------------------------------------------------

struct RenderCommand {
    SceneOptions options;
    std::string out;
    stone::View view = stone::View::Color;
    bool gl = false;
};

CLI::App* add_render(CLI::App& cli, RenderCommand& c) {
    CLI::App* command = cli.add_subcommand("render", "draw a scene (or a mesh) to a PNG, any view");
    c.options.add_to(*command);
    command->add_option("--out", c.out, "the PNG to write")->type_name("FILE.png")->required();
    add_view(*command, c.view);
    command
        ->add_flag("--gl", c.gl,
                   "draw the colour view through OpenGL instead (the lab's GPU view; needs a "
                   "display, e.g. under xvfb-run)")
        ->excludes("--view");
    return command;
}

int run_render(const RenderCommand& c) {
    const auto [scene, settings] = c.options.build();
    if (c.gl) {
        const stone::gl::OffscreenContext context;
        stone::gl::Renderer renderer;
        const auto start = std::chrono::steady_clock::now();
        const stone::Image8 image = renderer.render(scene, settings);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        stone::write_png(c.out, image);
        std::printf("OpenGL (%s), %.2f ms -> %s\n", stone::gl::renderer_name().c_str(), ms,
                    c.out.c_str());
        return 0;
    }
    stone::Renderer renderer;
    stone::Frame frame;
    const stone::RenderStats stats =
        renderer.render(scene, settings, {.views = stone::view_bit(c.view)}, frame);
    stone::write_png(c.out, frame.view(c.view));
    std::printf("triangles in %llu / culled %llu / clipped %llu / drawn %llu, %.2f ms -> %s\n",
                (unsigned long long)stats.trianglesIn, (unsigned long long)stats.trianglesCulled,
                (unsigned long long)stats.trianglesClipped,
                (unsigned long long)stats.trianglesDrawn, stats.times.totalMs, c.out.c_str());
    return 0;
}

// ---- inspect -----------------------------------------------------------------------------------

std::string triple(glm::vec3 v) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.4f, %.4f, %.4f)", v.x, v.y, v.z);
    return text;
}

// The inspector's account as a person reads it: the surface, then each light's terms, then the
// sum, the clamp and the value written.
void print_inspection(const stone::PixelInspection& p) {
    std::printf("pixel %d,%d  %s  colour (%d, %d, %d)\n", p.x, p.y, stone::to_string(p.model),
                p.color[0], p.color[1], p.color[2]);
    if (!p.surface) {
        std::printf("no surface: the background (or a star)\n");
        return;
    }
    std::printf("position %s  depth %.6f  uv (%.4f, %.4f)\n", triple(p.position).c_str(), p.depth,
                p.uv.x, p.uv.y);
    std::printf("normal N %s  face normal %s%s\n", triple(p.normal).c_str(),
                triple(p.faceNormal).c_str(), p.backFace ? "  (back face)" : "");
    std::printf("to viewer V %s\n", triple(p.toViewer).c_str());
    if (p.textured) std::printf("texel %s\n", triple(p.texel).c_str());
    std::printf("base colour %s  ambient %s\n", triple(p.baseColor).c_str(),
                triple(p.ambient).c_str());
    for (const stone::LightTerms& l : p.lights) {
        std::printf("%s light %d%s%s\n", stone::to_string(l.kind), l.index,
                    l.kind == stone::LightKind::Directional ? "" : ", falloff ",
                    l.kind == stone::LightKind::Directional ? "" : stone::to_string(l.falloff));
        std::printf("  L %s  N.L %.4f  attenuation %.4f  cone %.4f\n", triple(l.toLight).c_str(),
                    l.nDotL, l.attenuation, l.cone);
        std::printf("  H %s  N.H %.4f  %s %.6f\n", triple(l.half).c_str(), l.nDotH,
                    p.model == stone::ShadingModel::Pbr ? "D*V" : "N.H^power", l.highlight);
        std::printf("  diffuse %s  specular %s\n", triple(l.diffuse).c_str(),
                    triple(l.specular).c_str());
    }
    if (p.model != stone::ShadingModel::Pbr)
        std::printf("diffuse light %s, clamped %s; specular %s\n", triple(p.diffuseSum).c_str(),
                    triple(p.diffuseClamped).c_str(), triple(p.specularSum).c_str());
    std::printf("value %s%s%s -> (%d, %d, %d)\n", triple(p.value).c_str(),
                p.model == stone::ShadingModel::Pbr ? " linear, display " : "",
                p.model == stone::ShadingModel::Pbr ? triple(p.displayValue).c_str() : "",
                p.fragmentColor[0], p.fragmentColor[1], p.fragmentColor[2]);
}

struct InspectCommand {
    SceneOptions options;
    int x = 0, y = 0;
    bool asJson = false;
};

CLI::App* add_inspect(CLI::App& cli, InspectCommand& c) {
    CLI::App* command = cli.add_subcommand(
        "inspect",
        "explain one pixel: its surface, each light's terms, the sum and the clamp (the pixel "
        "inspector)");
    c.options.add_to(*command);
    app::add_int(*command, "--x", c.x, 0, 16383, "the pixel's column, from the left")->required();
    app::add_int(*command, "--y", c.y, 0, 16383, "the pixel's row, from the top")->required();
    command->add_flag("--json", c.asJson, "the inspection as JSON (docs/lighting.md's keys)");
    return command;
}

int run_inspect(const InspectCommand& c) {
    const int x = c.x, y = c.y;
    const auto [scene, settings] = c.options.build();
    if (x >= settings.width || y >= settings.height)
        throw Error("inspect: pixel " + std::to_string(x) + "," + std::to_string(y) +
                    " is outside the " + std::to_string(settings.width) + "x" +
                    std::to_string(settings.height) + " image");
    stone::Renderer renderer;
    stone::Frame frame;
    renderer.render(scene, settings, {.inspect = glm::ivec2(x, y)}, frame);
    if (c.asJson)
        std::cout << app::inspection_json(frame.inspection).dump(2) << "\n";
    else
        print_inspection(frame.inspection);
    return 0;
}

// ---- bench -------------------------------------------------------------------------------------

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double peak_rss_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

struct BenchCommand {
    SceneOptions options;
    int frames = 30;
    int warmup = 3;
    bool asJson = false;
    stone::View view = stone::View::Color;
    bool gl = false;
};

CLI::App* add_bench(CLI::App& cli, BenchCommand& c) {
    CLI::App* command = cli.add_subcommand(
        "bench", "time whole frames (each ending in the 8-bit image) with the host's floor");
    c.options.add_to(*command);
    app::add_int(*command, "--frames", c.frames, 1, 100000, "frames timed (default 30)");
    app::add_int(*command, "--warmup", c.warmup, 0, 100000,
                 "frames drawn first, untimed (default 3)");
    add_view(*command, c.view);
    command->add_flag("--json", c.asJson, "the figures as JSON");
    command
        ->add_flag("--gl", c.gl,
                   "time the same frames through OpenGL instead (the GPU view, each frame read "
                   "back; needs a display)")
        ->excludes("--view");
    return command;
}

// bench --gl: the GPU view's whole frames (drawn and read back), on this machine's OpenGL.
int run_bench_gl(const BenchCommand& c, const stone::Scene& scene,
                 const stone::RenderSettings& settings) {
    const stone::gl::OffscreenContext context;
    stone::gl::Renderer renderer;
    for (int i = 0; i < c.warmup; ++i) renderer.render(scene, settings);
    std::vector<double> total;
    for (int i = 0; i < c.frames; ++i) {
        const auto start = std::chrono::steady_clock::now();
        renderer.render(scene, settings);
        total.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
    }
    const std::string name = stone::gl::renderer_name();
    const app::Host host = app::host();
    const double minMs = *std::min_element(total.begin(), total.end());
    const double maxMs = *std::max_element(total.begin(), total.end());
    if (c.asJson) {
        const nlohmann::json j = {{"median_ms", median(total)},
                                  {"min_ms", minMs},
                                  {"max_ms", maxMs},
                                  {"frames", c.frames},
                                  {"warmup", c.warmup},
                                  {"opengl", name},
                                  {"cpu", host.cpu},
                                  {"triangles", scene.mesh->triangle_count()},
                                  {"shading", stone::to_string(scene.shading)},
                                  {"size", {settings.width, settings.height}}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    std::printf("OpenGL: %s\n%s %dx%d, %zu triangles, %d frames (+%d warm-up), each read back\n",
                name.c_str(), stone::to_string(scene.shading), settings.width, settings.height,
                scene.mesh->triangle_count(), c.frames, c.warmup);
    std::printf("median %.3f ms  min %.3f  max %.3f\n", median(total), minMs, maxMs);
    std::printf("host: %s\n", host.cpu.c_str());
    return 0;
}

int run_bench(const BenchCommand& c) {
    const int frames = c.frames, warmup = c.warmup;
    const bool asJson = c.asJson;
    const auto [scene, settings] = c.options.build();
    if (c.gl) return run_bench_gl(c, scene, settings);
    const stone::FrameRequest request{.views = stone::view_bit(c.view)};
    stone::Renderer renderer;
    stone::Frame frame;
    stone::RenderStats stats;
    for (int i = 0; i < warmup; ++i) renderer.render(scene, settings, request, frame);
    std::vector<double> total, vertex, setup, raster, stars, upscale;
    for (int i = 0; i < frames; ++i) {
        stats = renderer.render(scene, settings, request, frame);
        total.push_back(stats.times.totalMs);
        vertex.push_back(stats.times.vertexMs);
        setup.push_back(stats.times.setupMs);
        raster.push_back(stats.times.rasterMs);
        stars.push_back(stats.times.starsMs);
        upscale.push_back(stats.times.upscaleMs);
    }
    const int threads = app::threads_used(settings.threads);
    const double minMs = *std::min_element(total.begin(), total.end());
    const double maxMs = *std::max_element(total.begin(), total.end());
    // The frames' peak, before the probes below allocate their buffers.
    const double peakRss = peak_rss_mb();
    // The floor: writing the frame's 8-bit image once, and 16 bytes a pixel (float colour and
    // depth), in this process; and the 16 bytes a pixel on every thread at once, the most a
    // stage streaming memory gains from the threads here.
    const app::Host host = app::host();
    const std::size_t pixels = std::size_t(settings.width) * std::size_t(settings.height);
    const double memsetImage = app::memset_ms(4 * pixels),
                 memsetFloats = app::memset_ms(16 * pixels),
                 memsetTogether = app::memset_together_ms(16 * pixels, threads);
    const double roundTripNs = app::core_round_trip_ns();
    const std::vector<app::CpuSpeed> speeds = app::cpu_speeds();
    if (asJson) {
        const nlohmann::json j = {{"median_ms", median(total)},
                                  {"cpu", host.cpu},
                                  {"vendor", host.vendor},
                                  {"compiler", host.compiler},
                                  {"memset_ms",
                                   {{"image", memsetImage},
                                    {"floats", memsetFloats},
                                    {"floats_all_threads", memsetTogether}}},
                                  {"core_round_trip_ns", roundTripNs},
                                  {"cpu_probe_ms", app::to_json(speeds)},
                                  {"min_ms", minMs},
                                  {"max_ms", maxMs},
                                  {"frames", frames},
                                  {"warmup", warmup},
                                  {"threads", threads},
                                  {"triangles", stats.trianglesIn},
                                  {"triangles_drawn", stats.trianglesDrawn},
                                  {"pixels_shaded", stats.pixelsShaded},
                                  {"shading", stone::to_string(scene.shading)},
                                  {"size", {settings.width, settings.height}},
                                  {"peak_rss_mb", peakRss},
                                  {"stages_median_ms",
                                   {{"vertex", median(vertex)},
                                    {"setup", median(setup)},
                                    {"raster", median(raster)},
                                    {"stars", median(stars)},
                                    {"upscale", median(upscale)}}}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    std::printf("%s %dx%d, %llu triangles (%llu drawn), %d threads, %d frames (+%d warm-up)\n",
                stone::to_string(scene.shading), settings.width, settings.height,
                (unsigned long long)stats.trianglesIn, (unsigned long long)stats.trianglesDrawn,
                threads, frames, warmup);
    std::printf("median %.3f ms  min %.3f  max %.3f\n", median(total), minMs, maxMs);
    std::printf("host: %s (%s)\n", host.cpu.c_str(), host.compiler.c_str());
    std::printf(
        "memset of the 8-bit image (%.1f MB) %.3f ms, of 16 B/px (%.1f MB) %.3f ms; "
        "frame / image memset %.1fx\n",
        4e-6 * double(pixels), memsetImage, 16e-6 * double(pixels), memsetFloats,
        median(total) / memsetImage);
    if (threads > 1)
        std::printf(
            "memset of 16 B/px on %d threads at once (a buffer each) %.3f ms: %.2fx the bytes a "
            "second of one thread, the most a stage bound by memory gains from them\n",
            threads, memsetTogether, app::bandwidth_scaling(memsetFloats, memsetTogether, threads));
    if (roundTripNs > 0.0)
        std::printf("core-to-core round trip %.0f ns (two threads passing a cache line)\n",
                    roundTripNs);
    std::printf("the same arithmetic pinned to each CPU: %s\n", app::describe(speeds).c_str());
    std::printf("stages (median ms): vertex %.3f  setup %.3f  raster %.3f  stars %.3f",
                median(vertex), median(setup), median(raster), median(stars));
    if (settings.renderScale < 1.0f) std::printf("  upscale %.3f", median(upscale));
    std::printf("\n");
    std::printf("peak RSS %.0f MB\n", peakRss);
    return 0;
}

// ---- compare -----------------------------------------------------------------------------------

stone::Image8 read_image(const std::string& path) {
    const stone::Texture t = stone::load_texture(path);
    stone::Image8 image{t.width, t.height, std::vector<std::uint8_t>(t.texels.size() * 4)};
    for (std::size_t i = 0; i < t.texels.size(); ++i) {
        image.rgba[4 * i + 0] = std::uint8_t(t.texels[i]);
        image.rgba[4 * i + 1] = std::uint8_t(t.texels[i] >> 8);
        image.rgba[4 * i + 2] = std::uint8_t(t.texels[i] >> 16);
        image.rgba[4 * i + 3] = 255;
    }
    return image;
}

struct CompareCommand {
    std::vector<std::string> paths;
    std::string heatmap;
    bool asJson = false;
    std::optional<float> maxFlip, minPsnr;
};

CLI::App* add_compare(CLI::App& cli, CompareCommand& c) {
    CLI::App* command = cli.add_subcommand(
        "compare",
        "PSNR, max and mean abs error and mean FLIP of B against A; exits 1 when "
        "B falls outside --max-flip or --min-psnr");
    command->add_option("images", c.paths, "A.png B.png")
        ->expected(2)
        ->required()
        ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
    command->add_option("--heatmap", c.heatmap, "write |A - B| as a heatmap")->type_name("OUT.png");
    command->add_flag("--json", c.asJson, "the figures as JSON");
    command
        ->add_option_function<std::string>(
            "--max-flip",
            [&c](const std::string& t) {
                c.maxFlip = app::parse_number("--max-flip", t, 0.0f, 1.0f);
            },
            "fail when the mean FLIP is above this (0 to 1)")
        ->type_name("F");
    command
        ->add_option_function<std::string>(
            "--min-psnr",
            [&c](const std::string& t) { c.minPsnr = app::parse_number("--min-psnr", t); },
            "fail when the PSNR is below this many dB")
        ->type_name("DB");
    return command;
}

int run_compare(const CompareCommand& c) {
    const std::vector<std::string>& paths = c.paths;
    const std::string& heatmap = c.heatmap;
    const bool asJson = c.asJson;
    const stone::Image8 a = read_image(paths[0]), b = read_image(paths[1]);
    const stone::ImageError e = stone::compare_images(a, b);
    const double flipMean = stone::flip(a, b).mean;
    if (!heatmap.empty()) stone::write_png(heatmap, stone::error_heatmap(a, b));
    if (asJson) {
        nlohmann::json j = {{"max_abs_error", e.maxAbsError},
                            {"mean_abs_error", e.meanAbsError},
                            {"flip_mean", flipMean}};
        j["psnr_db"] = std::isinf(e.psnrDb) ? nlohmann::json(nullptr) : nlohmann::json(e.psnrDb);
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("PSNR %s dB  max abs error %.6f  mean abs error %.6f  mean FLIP %.6f\n",
                    std::isinf(e.psnrDb) ? "inf" : std::to_string(e.psnrDb).c_str(), e.maxAbsError,
                    e.meanAbsError, flipMean);
    }
    // Outside the bounds asked for: the figures above, then one error line and status 1.
    if (c.maxFlip && flipMean > *c.maxFlip)
        throw Error("compare: mean FLIP " + std::to_string(flipMean) + " is above --max-flip " +
                    std::to_string(*c.maxFlip));
    if (c.minPsnr && e.psnrDb < *c.minPsnr)
        throw Error("compare: PSNR " + std::to_string(e.psnrDb) + " dB is below --min-psnr " +
                    std::to_string(*c.minPsnr));
    return 0;
}

// ---- info --------------------------------------------------------------------------------------

struct InfoCommand {
    std::string path;
    bool asJson = false;
};

CLI::App* add_info(CLI::App& cli, InfoCommand& c) {
    CLI::App* command = cli.add_subcommand(
        "info", "describe a mesh file: counts, attributes, materials, textures, bounds, warnings");
    command->add_option("mesh", c.path, "the mesh file")->required();
    command->add_flag("--json", c.asJson, "the description as JSON");
    return command;
}

int run_info(const InfoCommand& c) {
    const std::string& path = c.path;
    const bool asJson = c.asJson;
    const stone::LoadedMesh loaded = stone::load_mesh(path);
    const stone::Mesh& mesh = loaded.mesh;
    const stone::Bounds b = stone::compute_bounds(mesh);
    nlohmann::json textures = nlohmann::json::array();
    nlohmann::json materials = nlohmann::json::array();
    for (const stone::Material& m : mesh.materials) {
        materials.push_back({{"name", m.name},
                             {"base_color", {m.baseColor.x, m.baseColor.y, m.baseColor.z}},
                             {"specular_intensity", m.specularIntensity},
                             {"specular_power", m.specularPower},
                             {"texture", m.texturePath}});
        if (!m.texturePath.empty())
            textures.push_back({{"path", m.texturePath}, {"found", !m.textureMissing}});
    }
    if (asJson) {
        nlohmann::json j = {
            {"file", path},
            {"vertices", mesh.positions.size()},
            {"triangles", mesh.triangle_count()},
            {"points", mesh.points.size()},
            {"materials", materials},
            {"textures", textures},
            {"normals_from_file", mesh.normalsFromFile},
            {"uvs_from_file", mesh.uvsFromFile},
            {"bounds",
             {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}}},
            {"warnings", loaded.warnings}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return 0;
    }
    std::printf("file       %s\nvertices   %zu\ntriangles  %zu\n", path.c_str(),
                mesh.positions.size(), mesh.triangle_count());
    if (!mesh.points.empty()) std::printf("points     %zu\n", mesh.points.size());
    std::printf("normals    %s\nuvs        %s\n",
                mesh.normalsFromFile   ? "from file"
                : !mesh.points.empty() ? "estimated from the nearest points"
                                       : "computed (smooth, 60 degree crease)",
                mesh.uvsFromFile ? "from file" : "none");
    std::printf("bounds     (%g, %g, %g) .. (%g, %g, %g)\n", b.min.x, b.min.y, b.min.z, b.max.x,
                b.max.y, b.max.z);
    std::printf("materials  %zu\n", mesh.materials.size());
    for (const stone::Material& m : mesh.materials)
        std::printf("  %s  Kd (%g, %g, %g)%s%s%s\n", m.name.c_str(), m.baseColor.x, m.baseColor.y,
                    m.baseColor.z, m.texturePath.empty() ? "" : "  map_Kd ", m.texturePath.c_str(),
                    m.textureMissing ? " (missing)" : "");
    std::printf("warnings   %zu\n", loaded.warnings.size());
    for (const std::string& w : loaded.warnings) std::printf("  %s\n", w.c_str());
    return 0;
}

// ---- bench-suite, soak, accuracy: their options (each runs in a file of its own) ---------------

CLI::App* add_bench_suite(CLI::App& cli, app::BenchSuiteCommand& c) {
    CLI::App* command = cli.add_subcommand("bench-suite", "the benchmark report (Markdown + JSON)");
    command->add_option("--out", c.outDir, "the report's folder")->type_name("DIR")->required();
    command->add_flag("--quick", c.quick, "fewer frames a case (a smoke run)");
    return command;
}

CLI::App* add_soak(CLI::App& cli, app::SoakCommand& c) {
    CLI::App* command = cli.add_subcommand(
        "soak",
        "render many frames with every parameter random; fail on a NaN, a crash or "
        "growing memory");
    app::add_int(*command, "--frames", c.frames, 1, 100'000'000, "frames (default 10000)");
    app::add_size(*command, "--size", c.maxWidth, c.maxHeight, 4096,
                  "the largest frame (default 160x120)");
    app::add_int(*command, "--seed", c.seed, 0, 2'000'000'000, "the random seed (default 1)");
    command->add_flag_callback(
        "--no-memory-check", [&c] { c.checkMemory = false; },
        "skip the memory check (AddressSanitizer's quarantine keeps freed memory)");
    return command;
}

CLI::App* add_accuracy(CLI::App& cli, app::AccuracyCommand& c) {
    CLI::App* command = cli.add_subcommand(
        "accuracy",
        "the speed/accuracy ladder against the reference renderer: a table, JSON, "
        "plots and FLIP heatmaps");
    command->add_option("--out", c.outDir, "the report's folder (default accuracy)")
        ->type_name("DIR");
    command->add_flag("--json", c.asJson, "the results as JSON on stdout");
    command->add_option("--model", c.modelPath, "the third scene's mesh (default: assimp's spider)")
        ->type_name("FILE");
    app::add_size(*command, "--size", c.width, c.height, 4096, "frame size (default 640x360)");
    app::add_int(*command, "--frames", c.frames, 1, 1000, "frames per rung per round (default 3)");
    app::add_int(*command, "--rounds", c.rounds, 1, 1000,
                 "rounds over all rungs, interleaved (default 7)");
    app::add_int(*command, "--threads", c.threads, 0, 256,
                 "worker threads (0 = one per hardware thread)");
    return command;
}

}  // namespace

int main(int argc, char** argv) {
    // Past a file size limit a write fails (EFBIG) and is reported, instead of killing the process.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App cli("stonelab-cli: the headless front end of Raster Surface Stone", "stonelab-cli");
    cli.set_version_flag(
        "--version",
        std::string("stonelab-cli ") + STONE_VERSION + " (assets: " + stone::asset_dir() + ")",
        "the version and the assets folder in use");
    cli.require_subcommand(1);
    app::take_last_values(cli);
    RenderCommand render;
    InspectCommand inspect;
    BenchCommand bench;
    app::BenchSuiteCommand benchSuite;
    app::SoakCommand soak;
    CompareCommand compare;
    app::AccuracyCommand accuracy;
    InfoCommand info;
    CLI::App* renderCommand = add_render(cli, render);
    CLI::App* inspectCommand = add_inspect(cli, inspect);
    CLI::App* benchCommand = add_bench(cli, bench);
    CLI::App* benchSuiteCommand = add_bench_suite(cli, benchSuite);
    CLI::App* soakCommand = add_soak(cli, soak);
    CLI::App* compareCommand = add_compare(cli, compare);
    CLI::App* accuracyCommand = add_accuracy(cli, accuracy);
    add_info(cli, info);  // the one left when no other subcommand was parsed
    if (const int status = app::parse_command_line(cli, argc, argv); status >= 0) return status;
    try {
        if (renderCommand->parsed()) return run_render(render);
        if (inspectCommand->parsed()) return run_inspect(inspect);
        if (benchCommand->parsed()) return run_bench(bench);
        if (benchSuiteCommand->parsed())
            return app::run_bench_suite(std::filesystem::read_symlink("/proc/self/exe").string(),
                                        benchSuite);
        if (soakCommand->parsed()) return app::run_soak(soak);
        if (compareCommand->parsed()) return run_compare(compare);
        if (accuracyCommand->parsed()) return app::run_accuracy(accuracy);
        return run_info(info);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return app::kExitFailure;
    }
}
