// The draw function. It reads like the pipeline in DESIGN.md:
//   vertex stage -> primitive setup + binning (and the star field's placing) -> per tile, in
//   parallel: clear, rasterization, pixel stage, output merge, the tile's stars.
// Triangles are set up in fixed-size chunks whose results are kept in chunk order, and each tile
// draws its triangles in that order, so the image is the same for any thread count.
#include "stone/render.h"

#include <chrono>
#include <cmath>
#include <glm/matrix.hpp>
#include <memory>

#include "pipeline.h"
#include "stone/color.h"
#include "stone/error.h"
#include "thread_pool.h"

namespace stone {

namespace {

constexpr std::size_t kVertexChunk = 8192;
constexpr std::size_t kTriangleChunk = 8192;

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

int chunk_count(std::size_t n, std::size_t chunk) {
    return int((n + chunk - 1) / chunk);
}

FrameUniforms make_uniforms(const Scene& scene, const RenderSettings& settings) {
    FrameUniforms u;
    const float aspect = float(settings.width) / float(settings.height);
    u.clipFromWorld = clip_from_view(scene.camera, aspect) * view_from_world(scene.camera);
    u.worldFromObject = scene.worldFromObject;
    u.worldNormalFromObject = glm::transpose(glm::inverse(glm::mat3(scene.worldFromObject)));
    u.cameraPosition = scene.camera.eye;
    u.lights = resolve_lights(scene.lights, settings.timeSeconds);
    u.shading = scene.shading;
    u.background =
        scene.shading == ShadingModel::Pbr ? srgb_to_linear(scene.background) : scene.background;
    u.settings = settings;
    u.nearPlane = scene.camera.nearPlane;
    u.farPlane = scene.camera.farPlane;
    u.materials = frame_materials(scene, settings);
    return u;
}

// Clears one tile's rows of the debug buffers (shade_tile writes every colour and depth); run by
// the tile's own job, so the clear is parallel and the tile is in cache when it is drawn.
void clear_tile(Framebuffer& fb, int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y) {
        const std::size_t a = std::size_t(y) * fb.width + x0, b = std::size_t(y) * fb.width + x1;
        if (!fb.normal.empty())
            std::fill(fb.normal.begin() + a, fb.normal.begin() + b, glm::vec3(0.0f));
        if (!fb.overdraw.empty())
            std::fill(fb.overdraw.begin() + a, fb.overdraw.begin() + b, std::uint16_t(0));
        if (!fb.lighting.empty())
            std::fill(fb.lighting.begin() + a, fb.lighting.begin() + b, glm::vec3(0.0f));
        if (!fb.uv.empty()) std::fill(fb.uv.begin() + a, fb.uv.begin() + b, glm::vec2(0.0f));
    }
}

// `big` reduced by `k` per axis into `fb`: colour averaged over each k x k block, every other
// buffer taken from the block's first sample.
void downsample(const Framebuffer& big, int k, Framebuffer& fb) {
    fb.resize(big.width / k, big.height / k, big.buffers);
    fb.linearColor = big.linearColor;
    fb.nearPlane = big.nearPlane;
    fb.farPlane = big.farPlane;
    const float norm = 1.0f / float(k * k);
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            const std::size_t i = std::size_t(y) * fb.width + x;
            const std::size_t first = std::size_t(y) * k * big.width + std::size_t(x) * k;
            glm::vec3 sum(0.0f);
            for (int dy = 0; dy < k; ++dy)
                for (int dx = 0; dx < k; ++dx) sum += big.color[first + dy * big.width + dx];
            fb.color[i] = sum * norm;
            fb.depth[i] = big.depth[first];
            if (!fb.normal.empty()) fb.normal[i] = big.normal[first];
            if (!fb.overdraw.empty()) fb.overdraw[i] = big.overdraw[first];
            if (!fb.lighting.empty()) fb.lighting[i] = big.lighting[first];
            if (!fb.uv.empty()) fb.uv[i] = big.uv[first];
        }
}

}  // namespace

std::vector<FrameMaterial> frame_materials(const Scene& scene, const RenderSettings& settings) {
    const bool pbr = scene.shading == ShadingModel::Pbr;
    std::vector<FrameMaterial> out;
    for (const Material& original : scene.mesh->materials) {
        const Material m = apply_override(original, scene.materialOverride);
        out.push_back({pbr ? srgb_to_linear(m.baseColor) : m.baseColor,
                       settings.textures ? m.texture.get() : nullptr, m.specularIntensity,
                       m.specularPower, m.metallic, m.roughness});
    }
    return out;
}

void check_frame_size(int width, int height) {
    if (width < 1 || height < 1 || width > kMaxFramebufferSide || height > kMaxFramebufferSide)
        throw Error("image size must be between 1x1 and " + std::to_string(kMaxFramebufferSide) +
                    "x" + std::to_string(kMaxFramebufferSide) + " (got " + std::to_string(width) +
                    "x" + std::to_string(height) + ")");
}

struct Renderer::Impl {
    std::unique_ptr<ThreadPool> pool;
    int poolThreads = -1;  // settings.threads the pool was made for
    std::vector<ClipVertex> vertices;
    // Each triangle's and each vertex's material, for the mesh `materialsOf` (worked out again
    // only when the mesh changes: for a dense mesh it is a serial pass as long as a thread's share
    // of the vertex stage).
    std::weak_ptr<const Mesh> materialsOf;
    std::vector<std::uint32_t> vertexMaterial;
    std::vector<std::uint32_t> triangleMaterial;
    std::vector<std::vector<RasterTriangle>> chunkTriangles;
    std::vector<SetupStorage> chunkStorage;
    std::vector<SetupCounts> chunkCounts;
    // bins[chunk][tile]: that chunk's triangles overlapping the tile, in order.
    std::vector<std::vector<std::vector<const RasterTriangle*>>> bins;
    StarSet stars;
    std::vector<std::vector<PlacedStar>> tileStars;  // [tile]: the stars landing in it, in order
    std::vector<std::uint64_t> tileShaded;
    std::vector<float> jobCost, nextJobCost;  // ms per job of the tile loop, last frame and this
    Framebuffer supersampled;                 // the large frame of a supersampled render
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

RenderStats Renderer::render(const Scene& scene, const RenderSettings& settings, Framebuffer& fb) {
    const Clock::time_point frameStart = Clock::now();
    check_frame_size(settings.width, settings.height);
    if (!scene.mesh) throw Error("scene has no mesh");
    if (settings.subpixelBits != 4 && settings.subpixelBits != 8)
        throw Error("subpixel bits must be 4 or 8 (got " + std::to_string(settings.subpixelBits) +
                    ")");
    if (settings.supersample != 1 && settings.supersample != 2 && settings.supersample != 4)
        throw Error("supersampling must be 1, 2 or 4 samples per axis (got " +
                    std::to_string(settings.supersample) + ")");
    Impl& s = *impl_;
    if (settings.supersample > 1) {
        const int k = settings.supersample;
        if (settings.width * k > kMaxFramebufferSide || settings.height * k > kMaxFramebufferSide)
            throw Error(std::to_string(k) + "x" + std::to_string(k) + " supersampling of " +
                        std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                        " exceeds the largest frame (" + std::to_string(kMaxFramebufferSide) +
                        " per side)");
        RenderSettings big = settings;
        big.width *= k;
        big.height *= k;
        big.supersample = 1;
        RenderStats stats = render(scene, big, s.supersampled);
        const Clock::time_point t = Clock::now();
        downsample(s.supersampled, k, fb);
        stats.times.totalMs += ms_since(t);
        return stats;
    }
    const Mesh& mesh = *scene.mesh;
    if (!s.pool || s.poolThreads != settings.threads) {
        s.pool = std::make_unique<ThreadPool>(settings.threads);
        s.poolThreads = settings.threads;
    }
    ThreadPool& pool = *s.pool;
    const FrameUniforms u = make_uniforms(scene, settings);

    RenderStats stats;
    stats.trianglesIn = mesh.triangle_count();

    // ---- Framebuffer (each tile clears its own part when it is drawn)
    fb.resize(settings.width, settings.height, settings.debugBuffers);
    fb.linearColor = scene.shading == ShadingModel::Pbr;
    fb.nearPlane = scene.camera.nearPlane;
    fb.farPlane = scene.camera.farPlane;

    // ---- Vertex stage
    Clock::time_point t = Clock::now();
    if (s.materialsOf.lock() != scene.mesh) {
        triangle_materials(mesh, s.triangleMaterial);
        s.vertexMaterial.assign(mesh.positions.size(), 0);
        for (std::size_t i = 0; i < mesh.triangle_count(); ++i)
            for (int k = 0; k < 3; ++k)
                s.vertexMaterial[mesh.indices[3 * i + k]] = s.triangleMaterial[i];
        s.materialsOf = scene.mesh;
    }
    s.vertices.resize(mesh.positions.size());
    pool.parallel_for(chunk_count(mesh.positions.size(), kVertexChunk), [&](int c) {
        const std::size_t first = std::size_t(c) * kVertexChunk;
        const std::size_t last = std::min(first + kVertexChunk, mesh.positions.size());
        run_vertex_stage(mesh, u, s.vertexMaterial, first, last, s.vertices.data() + first);
    });
    stats.times.vertexMs = ms_since(t);

    // ---- Primitive setup and binning
    t = Clock::now();
    const int tilesX = (settings.width + kTileSize - 1) / kTileSize;
    const int tilesY = (settings.height + kTileSize - 1) / kTileSize;
    const int tileCount = tilesX * tilesY;
    const int chunks = chunk_count(mesh.triangle_count(), kTriangleChunk);
    s.chunkTriangles.resize(chunks);
    s.chunkStorage.resize(chunks);
    s.chunkCounts.assign(chunks, SetupCounts{});
    s.bins.resize(chunks);
    s.tileStars.resize(std::size_t(tileCount));
    // One more job than chunks: the star field's, placing each star in its tile.
    pool.parallel_for(chunks + 1, [&](int c) {
        if (c == chunks) {
            const Clock::time_point starsStart = Clock::now();
            place_star_field(scene.stars, u, tilesX, s.stars, s.tileStars);
            stats.times.starsMs = ms_since(starsStart);
            return;
        }
        const std::size_t first = std::size_t(c) * kTriangleChunk;
        const std::size_t last = std::min(first + kTriangleChunk, mesh.triangle_count());
        // The chunk's containers and counts are worked on as locals and put back at the end:
        // neighbouring chunks' vector and deque headers share cache lines, and two threads
        // growing them in place fought over those lines on every triangle (setup on the 100k
        // sphere ran no faster on 2 threads than on 1). Moving keeps the elements where they are.
        std::vector<RasterTriangle> tris = std::move(s.chunkTriangles[c]);
        SetupStorage storage = std::move(s.chunkStorage[c]);
        SetupCounts counts;
        tris.clear();
        run_primitive_setup(mesh, u, s.vertices, s.triangleMaterial, first, last, tris, storage,
                            counts);
        std::vector<std::vector<const RasterTriangle*>>& bins = s.bins[c];
        bins.resize(tileCount);
        for (auto& bin : bins) bin.clear();
        for (const RasterTriangle& r : tris)
            for (int ty = r.minY / kTileSize; ty <= r.maxY / kTileSize; ++ty)
                for (int tx = r.minX / kTileSize; tx <= r.maxX / kTileSize; ++tx)
                    bins[std::size_t(ty) * tilesX + tx].push_back(&r);
        s.chunkTriangles[c] = std::move(tris);
        s.chunkStorage[c] = std::move(storage);
        s.chunkCounts[c] = counts;
    });
    for (const SetupCounts& c : s.chunkCounts) {
        stats.trianglesCulled += c.culled;
        stats.trianglesClipped += c.clipped;
        stats.trianglesDropped += c.dropped;
        stats.trianglesDrawn += c.drawn;
    }
    stats.times.setupMs = ms_since(t);

    // ---- Rasterization, pixel stage, output merge
    t = Clock::now();
    s.tileShaded.assign(tileCount, 0);
    // Jobs number the tiles column by column. The pool gives each thread a run of consecutive
    // jobs, so a thread draws a band of columns, mostly the same band every frame (its tiles'
    // colour and depth stay in its core's cache instead of moving between cores), and threads
    // helping each other draw tiles one above the other, never side by side (side-by-side tiles
    // share a cache line at their border in every row). Row-major order with items handed out one
    // by one ran 2 threads only 1.35x faster than 1 on the built-in scene, Gouraud 1.05x.
    // Each job's time this frame splits the jobs between the threads next frame.
    const bool costKnown = s.jobCost.size() == std::size_t(tileCount);
    s.nextJobCost.assign(std::size_t(tileCount), 0.0f);
    pool.parallel_for(
        tileCount,
        [&](int job) {
            const Clock::time_point jobStart = Clock::now();
            const int tile = (job % tilesY) * tilesX + job / tilesY;
            const int x0 = (tile % tilesX) * kTileSize;
            const int y0 = (tile / tilesX) * kTileSize;
            const int x1 = std::min(x0 + kTileSize, settings.width);
            const int y1 = std::min(y0 + kTileSize, settings.height);
            clear_tile(fb, x0, y0, x1, y1);
            thread_local TileVisibility visibility;  // one per worker, reused tile after tile
            visibility.reset(x0, y0, x1, y1);
            for (int c = 0; c < chunks; ++c) {
                const auto& bin = s.bins[c][tile];
                rasterize_into(bin.data(), bin.size(), visibility, fb);
            }
            s.tileShaded[tile] = shade_tile(u, visibility, fb);
            draw_stars(s.tileStars[std::size_t(tile)], fb);
            s.nextJobCost[std::size_t(job)] = float(ms_since(jobStart));
        },
        costKnown ? &s.jobCost : nullptr);
    std::swap(s.jobCost, s.nextJobCost);
    for (std::uint64_t n : s.tileShaded) stats.pixelsShaded += n;
    stats.times.rasterMs = ms_since(t);

    stats.times.totalMs = ms_since(frameStart);
    return stats;
}

}  // namespace stone
