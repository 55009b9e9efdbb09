#include "soak.h"

#include <malloc.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>

#include "stone/assets/scene_io.h"
#include "stone/model/error.h"
#include "stone/pipeline/render.h"

namespace {

using stone::Error;

// Resident set size now, from /proc/self/statm (pages).
double rss_mb() {
    std::ifstream statm("/proc/self/statm");
    long long size = 0, resident = 0;
    statm >> size >> resident;
    return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

class Dice {
  public:
    explicit Dice(unsigned seed) : rng_(seed) {}
    float uniform(float lo, float hi) {
        return std::uniform_real_distribution<float>(lo, hi)(rng_);
    }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
    // One of the values at the edges of a parameter's range, or an ordinary one.
    float pick(std::initializer_list<float> extremes, float lo, float hi) {
        if (chance(0.3)) return *(extremes.begin() + integer(0, int(extremes.size()) - 1));
        return uniform(lo, hi);
    }
    glm::vec3 direction() {
        if (chance(0.05)) return glm::vec3(0.0f);  // no direction at all
        return {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
    }
    glm::vec3 color() { return {uniform(0, 1), uniform(0, 1), uniform(0, 1)}; }
    glm::vec3 position(float extent) {
        return {uniform(-extent, extent), uniform(-extent, extent), uniform(-extent, extent)};
    }

  private:
    std::mt19937 rng_;
};

constexpr float kHuge = 1e30f;

void randomize(Dice& d, const stone::Scene& base, stone::Scene& s, stone::RenderSettings& r,
               stone::FrameRequest& q, int maxWidth, int maxHeight) {
    s = base;
    s.shading = stone::ShadingModel(d.integer(0, 3));
    const float distance = d.pick({1e-3f, 0.0f, 1e4f}, 0.2f, 20.0f);
    s.camera.eye = s.camera.target + d.direction() * distance;
    s.camera.fovYDegrees = d.pick({0.01f, 179.9f}, 10.0f, 120.0f);
    s.camera.nearPlane = d.pick({1e-6f, 1e-4f, 5.0f}, 0.01f, 1.0f);
    s.camera.farPlane = s.camera.nearPlane * d.pick({1.0001f, 1e7f}, 2.0f, 1e4f);
    s.lights = {};
    for (int i = d.integer(0, 3); i > 0; --i)
        s.lights.directional.push_back(
            {d.chance(0.9), d.direction(), d.color(), d.pick({0.0f, 1e6f}, 0.0f, 4.0f)});
    for (int i = d.integer(0, 3); i > 0; --i) {
        stone::PointLight p;
        p.enabled = d.chance(0.9);
        p.position = d.position(d.pick({0.0f, 1e6f}, 0.5f, 5.0f));
        p.color = d.color();
        p.intensity = d.pick({0.0f, 1e6f}, 0.0f, 4.0f);
        p.radius = d.pick({0.0f, 1e-20f, kHuge, -1.0f}, 0.1f, 10.0f);
        p.falloff = stone::Falloff(d.integer(0, 2));
        p.pulse = {d.chance(0.5), d.pick({0.0f, kHuge}, 0.0f, 3.0f),
                   d.pick({0.0f, kHuge}, 0.0f, 6.0f), d.pick({0.0f, -1.0f, 1e-30f}, 0.1f, 10.0f)};
        s.lights.point.push_back(p);
    }
    for (int i = d.integer(0, 2); i > 0; --i) {
        stone::SpotLight p;
        p.enabled = d.chance(0.9);
        p.position = d.position(5.0f);
        p.direction = d.direction();
        p.color = d.color();
        p.intensity = d.pick({0.0f, 1e6f}, 0.0f, 4.0f);
        p.innerAngleDegrees = d.pick({0.0f, 90.0f, 180.0f, -10.0f}, 0.0f, 60.0f);
        p.outerAngleDegrees =
            d.chance(0.2) ? p.innerAngleDegrees : d.pick({0.0f, 180.0f, 400.0f}, 0.0f, 90.0f);
        p.range = d.pick({0.0f, kHuge}, 0.1f, 20.0f);
        p.falloff = stone::Falloff(d.integer(0, 2));
        s.lights.spot.push_back(p);
    }
    s.lights.ambient = {d.color(), d.pick({0.0f, 1.0f, 10.0f}, 0.0f, 0.5f)};
    if (d.chance(0.5))
        s.materialOverride.specularPower = d.pick({0.0f, 1.0f, 1e6f, kHuge}, 1.0f, 256.0f);
    if (d.chance(0.5)) s.materialOverride.specularIntensity = d.pick({0.0f, 100.0f}, 0.0f, 2.0f);
    if (d.chance(0.5))
        s.materialOverride.roughness = d.pick({0.0f, 1e-4f, 0.045f, 1.0f}, 0.0f, 1.0f);
    if (d.chance(0.5)) s.materialOverride.metallic = d.pick({0.0f, 1.0f}, 0.0f, 1.0f);
    s.stars.enabled = d.chance(0.8);
    s.stars.count = d.integer(0, 5000);
    s.stars.seed = std::uint32_t(d.integer(0, 1 << 30));
    r.width = d.chance(0.1) ? 1 : d.integer(1, maxWidth);
    r.height = d.chance(0.1) ? 1 : d.integer(1, maxHeight);
    r.backfaceCulling = d.chance(0.7);
    r.threads = d.integer(1, 4);
    r.textures = d.chance(0.8);
    r.filter = stone::TextureFilter(d.integer(0, 1));
    r.wrap = stone::TextureWrap(d.integer(0, 1));
    r.perspectiveCorrect = d.chance(0.8);
    r.timeSeconds = d.pick({0.0f, 1e9f, -5.0f}, 0.0f, 100.0f);
    q.views = std::uint32_t(d.integer(0, int(stone::kAllViews)));
    q.thumbnails = std::uint32_t(d.integer(0, int(stone::kAllViews)));
    q.thumbnailWidth = d.integer(1, maxWidth);
    q.thumbnailHeight = d.integer(1, maxHeight);
    q.floats = true;  // the values checked below
}

template <typename T>
bool all_finite(const std::vector<T>& v) {
    for (const T& x : v)
        for (int c = 0; c < T::length(); ++c)
            if (!std::isfinite(x[c])) return false;
    return true;
}

}  // namespace

int app::run_soak(const SoakCommand& c) {
    const int frames = c.frames, maxWidth = c.maxWidth, maxHeight = c.maxHeight;
    const unsigned seed = unsigned(c.seed);
    const bool checkMemory = c.checkMemory;
    // One malloc arena: the random thread counts make a new pool of threads for most frames, and
    // glibc gives threads arenas of their own, whose freed memory stays resident spread over
    // them (bounded: +4 to +6% over 10,000 frames, +4% over 20,000) and would hide a leak's
    // growth in that noise; with one arena, memory one pool frees is what the next one reuses.
    mallopt(M_ARENA_MAX, 1);
    const stone::Scene base = stone::load_scene(stone::builtin_scene_path()).scene;
    stone::Renderer renderer;
    stone::Frame frame;
    const stone::Framebuffer& fb = frame.floats;
    Dice dice(seed);
    // The first fifth: a rare combination (largest size, most samples, most threads, every view)
    // can first bring its buffers to their final capacity well after the first tenth.
    const int warmup = std::max(1, frames / 5);
    double warmRss = 0.0, peakAfterWarmup = 0.0;
    int refused = 0;
    for (int f = 0; f < frames; ++f) {
        stone::Scene scene;
        stone::RenderSettings settings;
        stone::FrameRequest request;
        randomize(dice, base, scene, settings, request, maxWidth, maxHeight);
        if (f < 4) {  // the largest frame first, on 1 to 4 threads (every pool size below), so
                      // buffers reach their final capacity early
            settings.width = maxWidth;
            settings.height = maxHeight;
            settings.threads = f + 1;
            request.views = request.thumbnails = stone::kAllViews;
            request.thumbnailWidth = maxWidth - 1;
            request.thumbnailHeight = maxHeight - 1;
        }
        try {
            renderer.render(scene, settings, request, frame);
        } catch (const Error&) {
            ++refused;  // an invalid camera (e.g. near >= far after rounding) is refused, not drawn
            continue;
        }
        const char* bad = !all_finite(fb.color)      ? "colour"
                          : !all_finite(fb.normal)   ? "normal"
                          : !all_finite(fb.lighting) ? "lighting"
                          : !all_finite(fb.uv)       ? "uv"
                                                     : nullptr;
        for (float z : fb.depth)
            if (!(z >= 0.0f && z <= 1.0f)) bad = "depth";
        if (bad)
            throw Error("soak: frame " + std::to_string(f) + " (seed " + std::to_string(seed) +
                        ", " + stone::to_string(scene.shading) + ", " +
                        std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                        "): non-finite value in the " + bad + " buffer");
        if (f == warmup) warmRss = rss_mb();
        if (f > warmup) peakAfterWarmup = std::max(peakAfterWarmup, rss_mb());
    }
    const double growth = warmRss > 0.0 ? (peakAfterWarmup - warmRss) / warmRss : 0.0;
    std::printf("soak: %d frames (%d refused as invalid settings), seed %u, up to %dx%d\n", frames,
                refused, seed, maxWidth, maxHeight);
    std::printf("resident memory after warm-up %.1f MB, peak after %.1f MB (%+.1f%%)\n", warmRss,
                peakAfterWarmup, growth * 100.0);
    if (checkMemory && growth > 0.05)
        throw Error("soak: resident memory grew " + std::to_string(growth * 100.0) +
                    "% after warm-up (limit 5%)");
    return 0;
}
