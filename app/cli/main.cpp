// stonelab-cli: the headless front end. Subcommands:
//   render  draw a scene (or a mesh) to a PNG, any view
//   inspect explain one pixel: its surface and each light's terms (the pixel inspector)
//   info    describe a mesh file: counts, attributes, materials, textures, bounds, warnings
// Every failure prints one "error: ..." line on stderr and exits non-zero.
#include <sys/resource.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "accuracy.h"
#include "arguments.h"
#include "bench_suite.h"
#include "host.h"
#include "inspection_json.h"
#include "soak.h"
#include "stone/assets/image_io.h"
#include "stone/assets/mesh_io.h"
#include "stone/assets/mesh_lod.h"
#include "stone/assets/scene_io.h"
#include "stone/measure/flip.h"
#include "stone/measure/image_metrics.h"
#include "stone/measure/quality.h"
#include "stone/model/error.h"
#include "stone/model/mesh_shapes.h"
#include "stone/pipeline/render.h"
#include "stone/pipeline/resolve.h"

namespace {

using app::parse_int;
using app::parse_number;
using app::parse_size;
using stone::Error;

const char* kUsage =
    "usage: stonelab-cli <command> [options]\n"
    "\n"
    "commands:\n"
    "  render --out FILE.png [scene options] [--view VIEW]\n"
    "                        VIEW, in pipeline order: setup (primitive setup), bins (binning),\n"
    "                        overdraw (rasterizer), normals, lighting, uv (pixel stage), depth\n"
    "                        (output merge), color (the output, the default)\n"
    "  inspect --x X --y Y [scene options] [--json]   why pixel X,Y (from the top left) has its\n"
    "                        colour: the surface, each light's terms, the sum and the clamp\n"
    "  bench [scene options] [--frames N] [--warmup N] [--view VIEW] [--json]\n"
    "  bench-suite --out DIR [--quick]   the benchmark report (Markdown + JSON)\n"
    "  soak [--frames N] [--size WxH] [--seed S] [--no-memory-check]   random parameters\n"
    "  compare A.png B.png [--json] [--heatmap OUT.png]   PSNR, max and mean abs error, FLIP\n"
    "  accuracy [--out DIR] [--json] [--size WxH] [--frames N] [--model FILE] [--threads N]\n"
    "                        the speed/accuracy ladder against the reference renderer\n"
    "  info MESH [--json]\n"
    "  --version             the version and the assets folder in use\n"
    "\n"
    "scene options:\n"
    "  --scene FILE          scene JSON (default: the built-in Stone Circle)\n"
    "  --mesh FILE           replace the scene's mesh (.obj .ply .off .stl .gltf .glb) at the\n"
    "                        origin with its own materials, framed (--eye/--target move it), as\n"
    "                        the lab opens one\n"
    "  --sphere N            replace the mesh with a UV sphere of about N triangles covering\n"
    "                        ~31% of the frame (the benchmark sphere)\n"
    "  --lod SHARE           decimate the mesh to that share of its triangles (0..1]\n"
    "  --size WxH            image size (default 1280x720)\n"
    "  --shading MODEL       flat | gouraud | phong | pbr\n"
    "  --eye X,Y,Z --target X,Y,Z --fov DEG --near N --far F\n"
    "  --time SECONDS        animation time (point-light pulse)\n"
    "  --threads N           worker threads (0 = one per hardware thread)\n"
    "  --filter nearest|bilinear|trilinear   --wrap repeat|clamp   --affine   --no-texture\n"
    "  --no-cull             draw back faces\n"
    "  --no-stars            hide the star field\n"
    "  --preset fast|balanced|exact   the ladder's presets (later options override them)\n"
    "  --subpixel-bits 4|8   vertex snapping grid (default 8: 16.8 fixed point)\n"
    "  --supersample 1|2|4   samples per pixel per axis\n"
    "  --point-size PIXELS   a point cloud's points (a file with vertices and no faces): squares\n"
    "                        this many pixels across (default 3)\n"
    "  --render-scale S      draw at S (1/16 to 1) of the size per axis, upscaled bilinearly\n"
    "  --fast-math           approximate specular power (Schlick's rational)\n"
    "  --general-pixel-stage the unspecialised pixel stage (same image, for comparison)\n"
    "\n"
    "views: color normals depth overdraw lighting uv\n";

// ---- Argument parsing --------------------------------------------------------------------------

class Args {
  public:
    Args(int argc, char** argv, int first) {
        for (int i = first; i < argc; ++i) items_.emplace_back(argv[i]);
    }
    bool done() const { return pos_ >= items_.size(); }
    std::string next() { return items_[pos_++]; }
    std::string value(const std::string& flag) {
        if (done()) throw Error(flag + " needs a value");
        return next();
    }

  private:
    std::vector<std::string> items_;
    std::size_t pos_ = 0;
};

glm::vec3 parse_vec3(const std::string& flag, const std::string& text) {
    glm::vec3 v(0.0f);
    std::size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = text.find(',', start);
        if ((i < 2) != (comma != std::string::npos))
            throw Error(flag + " expects X,Y,Z (got '" + text + "')");
        v[i] = parse_number(flag, text.substr(start, comma == std::string::npos ? std::string::npos
                                                                                : comma - start));
        start = comma + 1;
    }
    return v;
}

// Options every scene-drawing command takes.
struct SceneOptions {
    std::string scenePath;
    std::string meshPath;
    std::size_t sphereTriangles = 0;
    float lod = 1.0f;
    std::optional<stone::ShadingModel> shading;
    std::optional<glm::vec3> eye, target;
    std::optional<float> fov, nearPlane, farPlane;
    bool noStars = false;
    // The render-setting options in the order given: applied over the scene file's settings
    // section, so an option wins over the file and a later option over an earlier one.
    using SettingEdit = std::function<void(stone::RenderSettings&)>;
    std::vector<SettingEdit> settingEdits;

    // Consumes `flag` (and its value) if it is a scene option.
    bool parse(const std::string& flag, Args& args) {
        using S = stone::RenderSettings;
        auto edit = [&](SettingEdit e) { settingEdits.push_back(std::move(e)); };
        if (flag == "--scene")
            scenePath = args.value(flag);
        else if (flag == "--mesh")
            meshPath = args.value(flag);
        else if (flag == "--lod") {
            lod = parse_number(flag, args.value(flag));
            if (!(lod > 0.0f && lod <= 1.0f))
                throw Error("--lod expects a share of the triangles in (0, 1] (got " +
                            std::to_string(lod) + ")");
        } else if (flag == "--sphere")
            sphereTriangles = std::size_t(parse_int(flag, args.value(flag), 8, 20'000'000));
        else if (flag == "--size") {
            int w = 0, h = 0;
            parse_size(flag, args.value(flag), w, h);
            edit([w, h](S& s) { s.width = w, s.height = h; });
        } else if (flag == "--shading") {
            const std::string name = args.value(flag);
            shading = stone::parse_shading_model(name);
            if (!shading)
                throw Error("--shading must be flat, gouraud, phong or pbr (got '" + name + "')");
        } else if (flag == "--eye")
            eye = parse_vec3(flag, args.value(flag));
        else if (flag == "--target")
            target = parse_vec3(flag, args.value(flag));
        else if (flag == "--fov")
            fov = parse_number(flag, args.value(flag));
        else if (flag == "--near")
            nearPlane = parse_number(flag, args.value(flag));
        else if (flag == "--far")
            farPlane = parse_number(flag, args.value(flag));
        else if (flag == "--time") {
            const float t = parse_number(flag, args.value(flag));
            edit([t](S& s) { s.timeSeconds = t; });
        } else if (flag == "--threads") {
            const int n = parse_int(flag, args.value(flag), 0, 256);
            edit([n](S& s) { s.threads = n; });
        } else if (flag == "--no-cull")
            edit([](S& s) { s.backfaceCulling = false; });
        else if (flag == "--no-stars")
            noStars = true;
        else if (flag == "--affine")
            edit([](S& s) { s.perspectiveCorrect = false; });
        else if (flag == "--no-texture")
            edit([](S& s) { s.textures = false; });
        else if (flag == "--fast-math")
            edit([](S& s) { s.fastMath = true; });
        else if (flag == "--general-pixel-stage")
            edit([](S& s) { s.specialisePixelStage = false; });
        else if (flag == "--preset") {
            const std::string name = args.value(flag);
            const stone::QualityPreset* p = stone::find_quality_preset(name);
            if (!p) throw Error("--preset must be fast, balanced or exact (got '" + name + "')");
            shading = p->shading;
            edit([p](S& s) {
                stone::Scene ignored;
                stone::apply_quality_preset(*p, ignored, s);
            });
        } else if (flag == "--subpixel-bits") {
            const int bits = parse_int(flag, args.value(flag), 4, 8);
            if (bits != 4 && bits != 8) throw Error("--subpixel-bits must be 4 or 8");
            edit([bits](S& s) { s.subpixelBits = bits; });
        } else if (flag == "--render-scale") {
            const float scale = parse_number(flag, args.value(flag));
            if (!(scale >= 1.0f / 16.0f && scale <= 1.0f))
                throw Error("--render-scale must be between 0.0625 and 1 (got " +
                            std::to_string(scale) + ")");
            edit([scale](S& s) { s.renderScale = scale; });
        } else if (flag == "--point-size") {
            const float size = parse_number(flag, args.value(flag));
            if (!(size >= 1.0f && size <= 64.0f))
                throw Error("--point-size must be between 1 and 64 pixels (got " +
                            std::to_string(size) + ")");
            edit([size](S& s) { s.pointSize = size; });
        } else if (flag == "--supersample") {
            const int n = parse_int(flag, args.value(flag), 1, 4);
            if (n == 3) throw Error("--supersample must be 1, 2 or 4 (got 3)");
            edit([n](S& s) { s.supersample = n; });
        } else if (flag == "--filter") {
            const std::string v = args.value(flag);
            const auto filter = stone::parse_texture_filter(v);
            if (!filter)
                throw Error("--filter must be nearest, bilinear or trilinear (got '" + v + "')");
            edit([f = *filter](S& s) { s.filter = f; });
        } else if (flag == "--wrap") {
            const std::string v = args.value(flag);
            const auto wrap = stone::parse_texture_wrap(v);
            if (!wrap) throw Error("--wrap must be repeat or clamp (got '" + v + "')");
            edit([w = *wrap](S& s) { s.wrap = w; });
        } else
            return false;
        return true;
    }

    struct Drawing {
        stone::Scene scene;
        stone::RenderSettings settings;
    };

    // Loads the scene and applies the overrides; warnings go to stderr.
    Drawing build() const {
        stone::LoadedScene loaded =
            stone::load_scene(scenePath.empty() ? stone::builtin_scene_path() : scenePath);
        for (const std::string& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
        Drawing d{std::move(loaded.scene), loaded.settings.value_or(stone::RenderSettings{})};
        for (const SettingEdit& e : settingEdits) e(d.settings);
        stone::Scene& scene = d.scene;
        const float aspect = float(d.settings.width) / float(d.settings.height);
        if (!meshPath.empty()) {
            stone::LoadedMesh mesh = stone::load_mesh(meshPath);
            for (const std::string& w : mesh.warnings) std::cerr << "warning: " << w << "\n";
            stone::open_mesh(scene, std::make_shared<const stone::Mesh>(std::move(mesh.mesh)),
                             meshPath, aspect);
        }
        if (sphereTriangles > 0) {
            // The benchmark sphere: radius 1, seen from 3.05 units so it covers ~31% of a 16:9
            // frame at the scene's 45 degree field of view.
            scene.mesh =
                std::make_shared<const stone::Mesh>(stone::make_uv_sphere(sphereTriangles));
            scene.meshPath = "sphere";
            scene.camera.eye = {0.0f, 0.0f, 3.05f};
            scene.camera.target = {0.0f, 0.0f, 0.0f};
            scene.camera.fovYDegrees = 45.0f;
        }
        if (lod < 1.0f)
            scene.mesh =
                std::make_shared<const stone::Mesh>(stone::decimate_mesh(*scene.mesh, lod));
        if (shading) scene.shading = *shading;
        if (eye) scene.camera.eye = *eye;
        if (target) scene.camera.target = *target;
        if (fov) scene.camera.fovYDegrees = *fov;
        if (nearPlane) scene.camera.nearPlane = *nearPlane;
        if (farPlane) scene.camera.farPlane = *farPlane;
        if (noStars) scene.stars.enabled = false;
        return d;
    }
};

stone::View parse_view_option(const std::string& name) {
    const auto v = stone::parse_view(name);
    if (!v)
        throw Error(
            "--view must be setup, bins, overdraw, normals, lighting, uv, depth or color "
            "(got '" +
            name + "')");
    return *v;
}

// ---- render ------------------------------------------------------------------------------------

int command_render(Args& args) {
    SceneOptions options;
    std::string out;
    stone::View view = stone::View::Color;
    while (!args.done()) {
        const std::string flag = args.next();
        if (options.parse(flag, args)) continue;
        if (flag == "--out")
            out = args.value(flag);
        else if (flag == "--view")
            view = parse_view_option(args.value(flag));
        else
            throw Error("render: unknown option '" + flag + "'");
    }
    if (out.empty()) throw Error("render: --out FILE.png is required");
    const auto [scene, settings] = options.build();
    stone::Renderer renderer;
    stone::Frame frame;
    const stone::RenderStats stats =
        renderer.render(scene, settings, {.views = stone::view_bit(view)}, frame);
    stone::write_png(out, frame.view(view));
    std::printf("triangles in %llu / culled %llu / clipped %llu / drawn %llu, %.2f ms -> %s\n",
                (unsigned long long)stats.trianglesIn, (unsigned long long)stats.trianglesCulled,
                (unsigned long long)stats.trianglesClipped,
                (unsigned long long)stats.trianglesDrawn, stats.times.totalMs, out.c_str());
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

int command_inspect(Args& args) {
    SceneOptions options;
    std::optional<int> x, y;
    bool asJson = false;
    while (!args.done()) {
        const std::string flag = args.next();
        if (options.parse(flag, args)) continue;
        if (flag == "--x")
            x = parse_int(flag, args.value(flag), 0, 16383);
        else if (flag == "--y")
            y = parse_int(flag, args.value(flag), 0, 16383);
        else if (flag == "--json")
            asJson = true;
        else
            throw Error("inspect: unknown option '" + flag + "'");
    }
    if (!x || !y) throw Error("inspect: --x X and --y Y are required");
    const auto [scene, settings] = options.build();
    if (*x >= settings.width || *y >= settings.height)
        throw Error("inspect: pixel " + std::to_string(*x) + "," + std::to_string(*y) +
                    " is outside the " + std::to_string(settings.width) + "x" +
                    std::to_string(settings.height) + " image");
    stone::Renderer renderer;
    stone::Frame frame;
    renderer.render(scene, settings, {.inspect = glm::ivec2(*x, *y)}, frame);
    if (asJson)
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

int command_bench(Args& args) {
    SceneOptions options;
    int frames = 30;
    int warmup = 3;
    bool asJson = false;
    stone::View view = stone::View::Color;
    while (!args.done()) {
        const std::string flag = args.next();
        if (options.parse(flag, args)) continue;
        if (flag == "--frames")
            frames = parse_int(flag, args.value(flag), 1, 100000);
        else if (flag == "--warmup")
            warmup = parse_int(flag, args.value(flag), 0, 100000);
        else if (flag == "--json")
            asJson = true;
        else if (flag == "--view")
            view = parse_view_option(args.value(flag));
        else
            throw Error("bench: unknown option '" + flag + "'");
    }
    const auto [scene, settings] = options.build();
    const stone::FrameRequest request{.views = stone::view_bit(view)};
    stone::Renderer renderer;
    stone::Frame frame;
    stone::RenderStats stats;
    for (int i = 0; i < warmup; ++i) renderer.render(scene, settings, request, frame);
    std::vector<double> total, vertex, setup, raster, stars;
    for (int i = 0; i < frames; ++i) {
        stats = renderer.render(scene, settings, request, frame);
        total.push_back(stats.times.totalMs);
        vertex.push_back(stats.times.vertexMs);
        setup.push_back(stats.times.setupMs);
        raster.push_back(stats.times.rasterMs);
        stars.push_back(stats.times.starsMs);
    }
    const int threads = settings.threads > 0
                            ? settings.threads
                            : int(std::max(1u, std::thread::hardware_concurrency()));
    const double minMs = *std::min_element(total.begin(), total.end());
    const double maxMs = *std::max_element(total.begin(), total.end());
    // The floor: writing the frame's 8-bit image once, and 16 bytes a pixel (float colour and
    // depth), in this process.
    const app::Host host = app::host();
    const std::size_t pixels = std::size_t(settings.width) * std::size_t(settings.height);
    const double memsetImage = app::memset_ms(4 * pixels),
                 memsetFloats = app::memset_ms(16 * pixels);
    if (asJson) {
        const nlohmann::json j = {{"median_ms", median(total)},
                                  {"cpu", host.cpu},
                                  {"vendor", host.vendor},
                                  {"compiler", host.compiler},
                                  {"memset_ms", {{"image", memsetImage}, {"floats", memsetFloats}}},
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
                                  {"peak_rss_mb", peak_rss_mb()},
                                  {"stages_median_ms",
                                   {{"vertex", median(vertex)},
                                    {"setup", median(setup)},
                                    {"raster", median(raster)},
                                    {"stars", median(stars)}}}};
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
    std::printf("stages (median ms): vertex %.3f  setup %.3f  raster %.3f  stars %.3f\n",
                median(vertex), median(setup), median(raster), median(stars));
    std::printf("peak RSS %.0f MB\n", peak_rss_mb());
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

int command_compare(Args& args) {
    std::vector<std::string> paths;
    std::string heatmap;
    bool asJson = false;
    while (!args.done()) {
        const std::string a = args.next();
        if (a == "--json")
            asJson = true;
        else if (a == "--heatmap")
            heatmap = args.value(a);
        else if (!a.empty() && a[0] == '-')
            throw Error("compare: unknown option '" + a + "'");
        else
            paths.push_back(a);
    }
    if (paths.size() != 2) throw Error("compare: give two images (A.png B.png)");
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
        return 0;
    }
    std::printf("PSNR %s dB  max abs error %.6f  mean abs error %.6f  mean FLIP %.6f\n",
                std::isinf(e.psnrDb) ? "inf" : std::to_string(e.psnrDb).c_str(), e.maxAbsError,
                e.meanAbsError, flipMean);
    return 0;
}

// ---- info --------------------------------------------------------------------------------------

int command_info(Args& args) {
    std::string path;
    bool asJson = false;
    while (!args.done()) {
        const std::string a = args.next();
        if (a == "--json")
            asJson = true;
        else if (!a.empty() && a[0] == '-')
            throw Error("info: unknown option '" + a + "'");
        else if (path.empty())
            path = a;
        else
            throw Error("info: one mesh at a time (got '" + path + "' and '" + a + "')");
    }
    if (path.empty()) throw Error("info: give a mesh file");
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

}  // namespace

int main(int argc, char** argv) {
    // Past a file size limit a write fails (EFBIG) and is reported, instead of killing the process.
    std::signal(SIGXFSZ, SIG_IGN);
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const std::string command = argv[1];
    if (command == "--version") {
        std::printf("stonelab-cli %s (assets: %s)\n", STONE_VERSION, stone::asset_dir().c_str());
        return 0;
    }
    try {
        Args args(argc, argv, 2);
        if (command == "render") return command_render(args);
        if (command == "info") return command_info(args);
        if (command == "inspect") return command_inspect(args);
        if (command == "bench") return command_bench(args);
        if (command == "compare") return command_compare(args);
        if (command == "accuracy")
            return run_accuracy(std::vector<std::string>(argv + 2, argv + argc));
        if (command == "soak") return run_soak(std::vector<std::string>(argv + 2, argv + argc));
        if (command == "bench-suite")
            return run_bench_suite(std::filesystem::read_symlink("/proc/self/exe").string(),
                                   std::vector<std::string>(argv + 2, argv + argc));
        throw Error("unknown command '" + command + "' (try --help)");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
