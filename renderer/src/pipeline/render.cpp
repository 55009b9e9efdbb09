// The draw function. It reads like the pipeline in DESIGN.md:
//   vertex stage -> primitive setup + binning (and the star field's placing) -> per tile, in
//   parallel, in the tile's own storage: rasterization, pixel stage, output merge, the tile's
//   stars, and the resolve into each image the frame asks for -> the depth view's grey levels.
// Triangles are set up in chunks whose results are kept in chunk order, and each tile (or band of
// a tile) draws its triangles in that order, so the image is the same for any thread count. A
// mesh of one chunk is set up by each thread into a copy of its own (make_copy).
#include "stone/pipeline/render.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/matrix.hpp>
#include <memory>

#include "pipeline.h"
#include "point_sprites.h"
#include "resolve_rect.h"
#include "stone/model/color.h"
#include "stone/model/error.h"
#include "thread_pool.h"

namespace stone {

namespace {

// The vertex stage's and primitive setup's items: at most kMostPerChunk vertices or triangles (a
// dense mesh's chunks stay few, and so do the bins each tile walks), at least kLeastPerChunk
// (some microseconds of work: an item that another core takes costs that core its data's trip
// across, a few hundred nanoseconds a cache line on some hosts, and the tiles one bin more to
// walk; a mesh of a few hundred triangles in chunks of 128 set up 2x slower on 2 threads than
// on 1 there), and otherwise small enough that each thread gets kChunksPerThread of them, so
// that the pool can even out their costs: a mesh of a chunk or two left one thread doing nearly
// all of its stage.
constexpr std::size_t kMostPerChunk = 8192;
constexpr std::size_t kLeastPerChunk = 1024;
constexpr std::size_t kChunksPerThread = 4;

// A mesh of this many triangles or more sets up each frame's triangles in the other of two sets
// of arrays. The pixel stage reads a tile's triangles on whichever thread draws it, so the lines
// of last frame's sit in that core's caches, and the setup overwriting them waited for each to
// be dropped there; two frames of a dense mesh's triangles no longer fit those caches, so the
// lines written are mostly the core's own. For a small mesh both sets stay in the caches and
// alternating only spreads the frame over more lines.
constexpr std::size_t kAlternateFrom = std::size_t(1) << 16;

// A frame of few tiles for its threads (a small or render-scaled frame) draws each tile as
// bands of rows, up to kMostBands of them, until each thread has kJobsPerThread jobs: a tile
// holding most of the scene otherwise left the other threads idle.
constexpr int kJobsPerThread = 8;
constexpr int kMostBands = 4;

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

int chunk_count(std::size_t n, std::size_t chunk) {
    return int((n + chunk - 1) / chunk);
}

// Items of `n` vertices or triangles for a pool of `threads`, a multiple of kLanes: as many
// chunks of equal size as the limits above allow (one chunk when n is under two of the least).
std::size_t chunk_size(std::size_t n, int threads) {
    const std::size_t chunks =
        std::clamp<std::size_t>(n / kLeastPerChunk, 1, kChunksPerThread * std::size_t(threads));
    const std::size_t share = (n + chunks - 1) / chunks;
    return std::clamp((share + kLanes - 1) / kLanes * kLanes, std::size_t(kLanes), kMostPerChunk);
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

// A mesh whose bounding box lies wholly beyond one plane of the view volume (the sides, the far
// plane, or behind the near plane) has nothing to draw: the vertex stage and primitive setup are
// skipped. The planes are linear in clip space, so the box's corners beyond one put every point
// of the mesh beyond it; the margin covers the rounding of the vertex stage's float transforms.
bool outside_view(const Bounds& b, const glm::mat4& clipFromObject, float nearPlane) {
    bool beyond[6] = {true, true, true, true, true, true};
    const glm::dmat4 m(clipFromObject);
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec4 c =
            m * glm::dvec4(corner & 1 ? b.max.x : b.min.x, corner & 2 ? b.max.y : b.min.y,
                           corner & 4 ? b.max.z : b.min.z, 1.0);
        const double margin = 1e-5 * (std::fabs(c.x) + std::fabs(c.y) + std::fabs(c.z) +
                                      std::fabs(c.w) + double(nearPlane));
        beyond[0] &= c.x + c.w < -margin;
        beyond[1] &= c.w - c.x < -margin;
        beyond[2] &= c.y + c.w < -margin;
        beyond[3] &= c.w - c.y < -margin;
        beyond[4] &= c.w - c.z < -margin;  // past the far plane
        beyond[5] &= c.w - double(nearPlane) < -margin;
    }
    return std::find(std::begin(beyond), std::end(beyond), true) != std::end(beyond);
}

// What one worker draws a tile in, reused tile after tile: its visibility, its own storage, and
// (when supersampling) that storage reduced to output pixels.
struct TileScratch {
    TileVisibility visibility;
    TileBuffers drawn;
    TileBuffers reduced;
};

// Pixels [x0, x1) x [y0, y1) as `b` holds them, rows `stride` apart; with `spans`, only in the
// tile's spans.
PixelRect pixels_of(const TileBuffers& b, int x0, int y0, int x1, int y1, std::size_t stride,
                    glm::vec3 background, const TileVisibility* spans) {
    const auto data = [](const auto& v) { return v.empty() ? nullptr : v.data(); };
    return {.x0 = x0,
            .y0 = y0,
            .x1 = x1,
            .y1 = y1,
            .stride = stride,
            .color = b.color.data(),
            .depth = b.depth.data(),
            .normal = data(b.normal),
            .overdraw = data(b.overdraw),
            .lighting = data(b.lighting),
            .uv = data(b.uv),
            .setup = data(b.setup),
            .spanBegin = spans ? spans->spanBegin.data() : nullptr,
            .spanEnd = spans ? spans->spanEnd.data() : nullptr,
            .background = background};
}

// `big` (every row held whole) reduced by `k` per axis into `small`: colour averaged over each
// k x k block, every other value taken from the block's first sample. Returns the reduced pixels,
// in output coordinates.
PixelRect downsample(const PixelRect& big, int k, TileBuffers& small) {
    const int w = (big.x1 - big.x0) / k, h = (big.y1 - big.y0) / k;
    const std::size_t n = std::size_t(w) * std::size_t(h);
    small.color.resize(n);
    small.depth.resize(n);
    small.normal.resize(big.normal ? n : 0);
    small.overdraw.resize(big.overdraw ? n : 0);
    small.lighting.resize(big.lighting ? n : 0);
    small.uv.resize(big.uv ? n : 0);
    small.setup.resize(big.setup ? n : 0);
    const float norm = 1.0f / float(k * k);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + x;
            const std::size_t first = std::size_t(y) * k * big.stride + std::size_t(x) * k;
            glm::vec3 sum(0.0f);
            for (int dy = 0; dy < k; ++dy)
                for (int dx = 0; dx < k; ++dx) sum += big.color[first + dy * big.stride + dx];
            small.color[i] = sum * norm;
            small.depth[i] = big.depth[first];
            if (big.normal) small.normal[i] = big.normal[first];
            if (big.overdraw) small.overdraw[i] = big.overdraw[first];
            if (big.lighting) small.lighting[i] = big.lighting[first];
            if (big.uv) small.uv[i] = big.uv[first];
            if (big.setup) small.setup[i] = big.setup[first];
        }
    PixelRect reduced = pixels_of(small, big.x0 / k, big.y0 / k, big.x1 / k, big.y1 / k,
                                  std::size_t(w), big.background, nullptr);
    reduced.binned = big.binned;
    reduced.binShare = big.binShare;
    return reduced;
}

// The rectangle's values (every row held whole) copied into the frame's float buffers.
void copy_floats(const PixelRect& r, Framebuffer& fb) {
    for (int y = r.y0; y < r.y1; ++y) {
        const std::size_t from = std::size_t(y - r.y0) * r.stride, n = std::size_t(r.x1 - r.x0);
        const std::size_t to = std::size_t(y) * fb.width + r.x0;
        std::copy_n(r.color + from, n, fb.color.begin() + to);
        std::copy_n(r.depth + from, n, fb.depth.begin() + to);
        if (!fb.normal.empty()) std::copy_n(r.normal + from, n, fb.normal.begin() + to);
        if (!fb.overdraw.empty()) std::copy_n(r.overdraw + from, n, fb.overdraw.begin() + to);
        if (!fb.lighting.empty()) std::copy_n(r.lighting + from, n, fb.lighting.begin() + to);
        if (!fb.uv.empty()) std::copy_n(r.uv + from, n, fb.uv.begin() + to);
        if (!fb.setup.empty()) std::copy_n(r.setup + from, n, fb.setup.begin() + to);
    }
}

// `image` sized for a view that is asked for, empty when it is not (its memory kept for the
// next frame that asks: freeing and allocating images as views come and go fragments the heap).
void size_image(Image8& image, bool wanted, int width, int height) {
    image.width = wanted ? width : 0;
    image.height = wanted ? height : 0;
    image.rgba.resize(4 * std::size_t(image.width) * std::size_t(image.height));
}

// The pixel FrameRequest::inspect names, when it lies in the frame.
std::optional<glm::ivec2> inspected_pixel(const FrameRequest& request,
                                          const RenderSettings& settings) {
    if (!request.inspect) return std::nullopt;
    const glm::ivec2 p = *request.inspect;
    if (p.x < 0 || p.y < 0 || p.x >= settings.width || p.y >= settings.height) return std::nullopt;
    return p;
}

// The inspected pixel's colour as the colour image holds it (when it was asked for).
void set_inspected_color(PixelInspection& inspection, const Frame& frame, glm::ivec2 pixel,
                         const RenderSettings& settings) {
    const Image8& image = frame.view(View::Color);
    if (!inspection.inside || image.width != settings.width || image.height != settings.height)
        return;
    const std::size_t i = 4 * (std::size_t(pixel.y) * std::size_t(image.width) + pixel.x);
    inspection.color = {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]};
}

}  // namespace

std::vector<FrameMaterial> frame_materials(const Scene& scene, const RenderSettings& settings) {
    const bool pbr = scene.shading == ShadingModel::Pbr;
    std::vector<FrameMaterial> out;
    for (const Material& original : scene.mesh->materials) {
        const Material m = apply_override(original, scene.materialOverride);
        out.push_back({pbr ? srgb_to_linear(m.baseColor) : m.baseColor,
                       settings.textures ? m.texture.get() : nullptr, m.specularIntensity,
                       m.specularPower, Highlight(m.specularPower, settings.fastMath), m.metallic,
                       m.roughness,
                       pbr && settings.textures ? m.metallicRoughnessTexture.get() : nullptr});
    }
    return out;
}

void check_frame_size(int width, int height) {
    if (width < 1 || height < 1 || width > kMaxFramebufferSide || height > kMaxFramebufferSide)
        throw Error("image size must be between 1x1 and " + std::to_string(kMaxFramebufferSide) +
                    "x" + std::to_string(kMaxFramebufferSide) + " (got " + std::to_string(width) +
                    "x" + std::to_string(height) + ")");
}

namespace {

// The frame's tiles: kTileSize squares over the drawn frame, and the setup chunks binned into them.
struct TileGrid {
    int tilesX = 0, tilesY = 0, count = 0;
    int bands = 1;              // jobs per tile: bands of kTileSize / bands rows, top to bottom
    int jobs = 0;               // count * bands
    int chunks = 0;             // setup chunks (0 when nothing is in view)
    std::size_t chunkSize = 0;  // triangles per setup chunk
    bool byRows = false;        // jobs number the tiles row by row (else column by column)
};

// What every tile of a frame reads: the frame-wide choices the tile loop shares.
struct TilePass {
    const Scene& scene;
    const FrameUniforms& u;
    const FrameRequest& request;
    const FrameFormat& format;
    Frame& frame;
    TileGrid grid;
    int drawnWidth, drawnHeight;
    int samples;
    std::uint32_t buffers;  // DebugBuffer bits the views need
    bool wholeTiles;        // every pixel of a tile in its storage (supersampling, floats)
    bool binsWanted;
    glm::ivec2 inspected;  // the inspected drawn pixel; -1 = none
    std::optional<FragmentTrace>& trace;
    // A frame drawn to be upscaled, one sample a pixel: [tile column * drawn height + row], the
    // columns each tile drew in each of its rows (null otherwise).
    RowSpan* tileSpans;
};

// Throws stone::Error for settings outside their documented ranges and a scene without a mesh.
void check_render_settings(const Scene& scene, const RenderSettings& settings) {
    check_frame_size(settings.width, settings.height);
    if (!scene.mesh) throw Error("scene has no mesh");
    if (settings.subpixelBits != 4 && settings.subpixelBits != 8)
        throw Error("subpixel bits must be 4 or 8 (got " + std::to_string(settings.subpixelBits) +
                    ")");
    if (settings.supersample != 1 && settings.supersample != 2 && settings.supersample != 4)
        throw Error("supersampling must be 1, 2 or 4 samples per axis (got " +
                    std::to_string(settings.supersample) + ")");
    if (!(settings.renderScale >= 1.0f / 16.0f && settings.renderScale <= 1.0f))
        throw Error("render scale must be between 1/16 and 1 (got " +
                    std::to_string(settings.renderScale) + ")");
    if (!(settings.pointSize >= 1.0f && settings.pointSize <= 64.0f))
        throw Error("point size must be between 1 and 64 pixels (got " +
                    std::to_string(settings.pointSize) + ")");
}

// Each image the request asks for sized (the others emptied), and the float buffers.
void size_outputs(const FrameRequest& request, const RenderSettings& settings,
                  const FrameFormat& format, std::uint32_t buffers, Frame& frame) {
    int thumbnailWidth = 0, thumbnailHeight = 0;
    view_size(settings.width, settings.height, request.thumbnailWidth, request.thumbnailHeight,
              thumbnailWidth, thumbnailHeight);
    for (int v = 0; v < kViewCount; ++v) {
        size_image(frame.views[v], request.views & view_bit(View(v)), settings.width,
                   settings.height);
        size_image(frame.thumbnails[v], request.thumbnails & view_bit(View(v)), thumbnailWidth,
                   thumbnailHeight);
    }
    if (request.floats) {
        frame.floats.resize(settings.width, settings.height, buffers);
        frame.floats.linearColor = format.linearColor;
        frame.floats.nearPlane = format.nearPlane;
        frame.floats.farPlane = format.farPlane;
    } else {
        frame.floats.resize(0, 0, 0);
    }
}

}  // namespace

// An image of a render-scaled frame and the output image it is upscaled into, with the rows'
// spans of the drawn frame (or none).
struct UpscaledImage {
    const Image8* from;
    Image8* to;
    const RowSpan* spans;
};

// What the vertex stage and primitive setup make of the mesh in a frame, the bins that lead each
// tile to its triangles, and the stars each tile draws.
struct FrameGeometry {
    TransformedVertices vertices;
    // Two sets, a dense mesh's frames alternating between them (kAlternateFrom).
    std::vector<std::vector<RasterTriangle>> chunkTriangles[2];
    int triangleSet = 0;  // the set this frame's setup writes
    std::vector<SetupStorage> chunkStorage;
    std::vector<SetupCounts> chunkCounts;
    // bins[chunk][tile]: that chunk's triangles overlapping the tile, in order.
    std::vector<std::vector<std::vector<const RasterTriangle*>>> bins;
    StarSet stars;
    // The bins view: [tile] triangles binned to it, and the most any tile holds.
    std::vector<std::uint32_t> tileTriangles;
    std::uint32_t mostBinned = 0;
    // A copy (Renderer::Impl::copies): made this frame, and its stages' times (ms).
    bool made = false;
    double vertexMs = 0.0, setupMs = 0.0, starsMs = 0.0;
};

struct Renderer::Impl {
    std::unique_ptr<ThreadPool> pool;
    int poolThreads = -1;  // settings.threads the pool was made for
    // The calling thread alone, for the frames that `choice` keeps off `pool` (`alone`).
    ThreadPool alonePool{1};
    ThreadChoice choice;
    bool alone = false;
    Clock::time_point lastFrameEnd;  // of the last frame render() drew (none yet: the epoch)
    // geometry[0], or with copies > 1 one copy per thread of the pool, each thread's tiles read
    // from its own (see geometry_for).
    std::vector<FrameGeometry> geometry;
    int copies = 1;
    std::atomic<bool> firstCopyMade{false};  // geometry[0] is made this frame (copies > 1)
    // Each triangle's and each vertex's material, for the mesh `materialsOf` (worked out again
    // only when the mesh changes: for a dense mesh it is a serial pass as long as a thread's share
    // of the vertex stage).
    std::weak_ptr<const Mesh> materialsOf;
    Bounds meshBounds;  // of `materialsOf`
    std::vector<std::uint32_t> vertexMaterial;
    std::vector<std::uint32_t> triangleMaterial;
    std::vector<std::uint64_t> jobShaded;
    std::vector<float> jobCost, nextJobCost;  // ms per job of the tile loop, last frame and this
    // [job]: the eye distances of the depth view's and the depth thumbnail's pixels in its band.
    std::vector<DepthRange> jobDepth, jobThumbnailDepth;
    // [thread of the pool]: where it draws its tiles, reused tile after tile and frame after frame
    // (kept when the pool is remade, so its memory is not allocated again).
    std::vector<TileScratch> scratch;
    Frame scaled;  // the frame drawn at the render scale, before its images are upscaled
    // A frame drawn to be upscaled: the columns each tile drew in each row (TilePass::tileSpans),
    // and per row the columns its tiles drew, outside which its images hold the background (none
    // when the tiles recorded no spans: a supersampled frame).
    std::vector<RowSpan> tileSpans, rowSpans;
    std::vector<UpscaledImage> upscaled;  // a render-scaled frame's images, to be upscaled

    // The steps of a frame, in order (render() is their outline).
    ThreadPool& pool_for(int threads);
    // The mesh's materials per triangle and vertex (when the mesh changed); false when the mesh
    // lies wholly outside the view.
    bool mesh_in_view(const Scene& scene, const FrameUniforms& u);
    void transform_vertices(const Scene& scene, const FrameUniforms& u, ThreadPool& pool);
    void set_up_and_bin(const Scene& scene, const FrameUniforms& u, const TileGrid& grid,
                        ThreadPool& pool, RenderStats& stats);
    // Both stages, the stars and the bins view's counts for a mesh of one chunk, into the copy
    // of thread k; and the geometry a thread's tiles read.
    void make_copy(const TilePass& pass, int k);
    const FrameGeometry& geometry_for(const TilePass& pass, int thread);
    // Sizes g's containers for the grid; the setup's triangles go to the other set when the
    // mesh alternates.
    void prepare_setup(const Mesh& mesh, const TileGrid& grid, FrameGeometry& g);
    // Setup chunk c into g, binned.
    void set_up_chunk(const Scene& scene, const FrameUniforms& u, const TileGrid& grid,
                      FrameGeometry& g, int c);
    static void place_stars(const Scene& scene, const FrameUniforms& u, const TileGrid& grid,
                            FrameGeometry& g);
    static void count_setup(const FrameGeometry& g, RenderStats& stats);
    // The binning view's count per tile, and the most any tile holds.
    static void count_binned(const TileGrid& grid, FrameGeometry& g);
    void draw_tile(const TilePass& pass, int job, int thread);
    // rowSpans from tileSpans (`recorded`), or none.
    void join_tile_spans(const TileGrid& grid, int width, int height, bool recorded);
    void finish_depth_views(const FrameRequest& request, Frame& frame, ThreadPool& pool) const;
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}

// The pool for `threads` (remade when the count changes), or the calling thread alone when the
// frame's choice says so, and a scratch per thread.
ThreadPool& Renderer::Impl::pool_for(int threads) {
    if (!pool || poolThreads != threads) {
        pool = std::make_unique<ThreadPool>(threads);
        poolThreads = threads;
        choice = ThreadChoice{};
    }
    if (scratch.size() < std::size_t(pool->size())) scratch.resize(std::size_t(pool->size()));
    return alone ? alonePool : *pool;
}

void Renderer::Impl::count_binned(const TileGrid& grid, FrameGeometry& g) {
    g.tileTriangles.assign(std::size_t(grid.count), 0);
    for (int c = 0; c < grid.chunks; ++c)
        for (int tile = 0; tile < grid.count; ++tile)
            g.tileTriangles[std::size_t(tile)] += std::uint32_t(g.bins[c][tile].size());
    g.mostBinned = *std::max_element(g.tileTriangles.begin(), g.tileTriangles.end());
}

Renderer::~Renderer() = default;

RenderStats Renderer::render_scaled(const Scene& scene, const RenderSettings& settings,
                                    const FrameRequest& request, Frame& frame) {
    Impl& s = *impl_;
    RenderSettings drawn = settings;
    drawn.renderScale = 1.0f;
    drawn.width = std::max(1, int(std::lround(double(settings.width) * settings.renderScale)));
    drawn.height = std::max(1, int(std::lround(double(settings.height) * settings.renderScale)));
    // The drawn pixel under the inspected pixel's centre.
    FrameRequest drawnRequest = request;
    if (request.inspect) {
        const std::optional<glm::ivec2> p = inspected_pixel(request, settings);
        drawnRequest.inspect =
            p ? glm::ivec2(int((double(p->x) + 0.5) * drawn.width / settings.width),
                           int((double(p->y) + 0.5) * drawn.height / settings.height))
              : glm::ivec2(-1);
    }
    RenderStats stats = draw(scene, drawn, drawnRequest, s.scaled, true);
    const Clock::time_point t = Clock::now();
    int thumbnailWidth = 0, thumbnailHeight = 0;
    view_size(settings.width, settings.height, request.thumbnailWidth, request.thumbnailHeight,
              thumbnailWidth, thumbnailHeight);
    // Each requested image at its size from the drawn one, in one loop of two bands of rows per
    // thread, each band upscaling its share of the rows of every image (a loop per image, at
    // thumbnail size a few rows a thread, cost each image a round trip between the cores to start
    // and end it). Every view but the binning view (a colour per tile) holds the background's
    // word outside the drawn frame's row spans, and the upscale fills what reads only that. The
    // thumbnails are sampled, not drawn, and get no spans.
    ThreadPool& pool = s.pool_for(settings.threads);
    const RowSpan* spans = s.rowSpans.empty() ? nullptr : s.rowSpans.data();
    std::vector<UpscaledImage>& images = s.upscaled;
    images.clear();
    const auto wanted = [&](const Image8& from, Image8& to, bool asked, int w, int h,
                            const RowSpan* rowSpans) {
        size_image(to, asked, w, h);
        if (asked) images.push_back({&from, &to, rowSpans});
    };
    for (int v = 0; v < kViewCount; ++v) {
        wanted(s.scaled.views[v], frame.views[v], request.views & view_bit(View(v)), settings.width,
               settings.height, View(v) == View::Bins ? nullptr : spans);
        wanted(s.scaled.thumbnails[v], frame.thumbnails[v], request.thumbnails & view_bit(View(v)),
               thumbnailWidth, thumbnailHeight, nullptr);
    }
    const int bands = 2 * pool.size();
    pool.parallel_for(images.empty() ? 0 : bands, [&](int c, int) {
        for (const UpscaledImage& image : images) {
            const std::int64_t h = image.to->height;
            const int y0 = int(h * c / bands), y1 = int(h * (c + 1) / bands);
            if (y0 < y1) upscale_bilinear(*image.from, *image.to, y0, y1, image.spans);
        }
    });
    std::swap(frame.floats, s.scaled.floats);
    frame.inspection = s.scaled.inspection;
    if (request.inspect) {
        frame.inspection.x = request.inspect->x;
        frame.inspection.y = request.inspect->y;
        set_inspected_color(frame.inspection, frame, *request.inspect, settings);
    }
    stats.times.upscaleMs = ms_since(t);
    stats.times.totalMs += stats.times.upscaleMs;
    return stats;
}

bool Renderer::Impl::mesh_in_view(const Scene& scene, const FrameUniforms& u) {
    const Mesh& mesh = *scene.mesh;
    if (materialsOf.lock() != scene.mesh) {
        triangle_materials(mesh, triangleMaterial);
        vertexMaterial.assign(mesh.positions.size(), 0);
        for (std::size_t i = 0; i < mesh.triangle_count(); ++i)
            for (int k = 0; k < 3; ++k)
                vertexMaterial[mesh.indices[3 * i + k]] = triangleMaterial[i];
        meshBounds = compute_bounds(mesh);
        materialsOf = scene.mesh;
    }
    return !outside_view(meshBounds, u.clipFromWorld * u.worldFromObject, u.nearPlane);
}

void Renderer::Impl::transform_vertices(const Scene& scene, const FrameUniforms& u,
                                        ThreadPool& pool) {
    const Mesh& mesh = *scene.mesh;
    TransformedVertices& vertices = geometry[0].vertices;
    vertices.resize(mesh.positions.size());
    const std::size_t chunk = chunk_size(mesh.positions.size(), pool.size());
    pool.parallel_for(chunk_count(mesh.positions.size(), chunk), [&](int c, int) {
        const std::size_t first = std::size_t(c) * chunk;
        const std::size_t last = std::min(first + chunk, mesh.positions.size());
        run_vertex_stage(mesh, u, vertexMaterial, first, last, vertices);
    });
}

void Renderer::Impl::prepare_setup(const Mesh& mesh, const TileGrid& grid, FrameGeometry& g) {
    if (mesh.triangle_count() >= kAlternateFrom) g.triangleSet ^= 1;
    g.chunkTriangles[g.triangleSet].resize(grid.chunks);
    g.chunkStorage.resize(grid.chunks);
    g.chunkCounts.assign(grid.chunks, SetupCounts{});
    g.bins.resize(grid.chunks);
}

void Renderer::Impl::set_up_chunk(const Scene& scene, const FrameUniforms& u, const TileGrid& grid,
                                  FrameGeometry& g, int c) {
    const Mesh& mesh = *scene.mesh;
    const std::size_t first = std::size_t(c) * grid.chunkSize;
    const std::size_t last = std::min(first + grid.chunkSize, mesh.triangle_count());
    // The chunk's containers and counts are worked on as locals and put back at the end:
    // neighbouring chunks' vector and deque headers share cache lines, and two threads growing
    // them in place fought over those lines on every triangle (setup on the 100k sphere ran no
    // faster on 2 threads than on 1). Moving keeps the elements where they are.
    std::vector<RasterTriangle>& chunkTriangles = g.chunkTriangles[g.triangleSet][c];
    std::vector<RasterTriangle> tris = std::move(chunkTriangles);
    SetupStorage storage = std::move(g.chunkStorage[c]);
    SetupCounts counts;
    tris.clear();
    run_primitive_setup(mesh, u, g.vertices, triangleMaterial, first, last, tris, storage, counts);
    std::vector<std::vector<const RasterTriangle*>>& chunkBins = g.bins[c];
    chunkBins.resize(grid.count);
    for (auto& bin : chunkBins) bin.clear();
    for (const RasterTriangle& r : tris)
        for (int ty = r.minY / kTileSize; ty <= r.maxY / kTileSize; ++ty)
            for (int tx = r.minX / kTileSize; tx <= r.maxX / kTileSize; ++tx)
                chunkBins[std::size_t(ty) * grid.tilesX + tx].push_back(&r);
    chunkTriangles = std::move(tris);
    g.chunkStorage[c] = std::move(storage);
    g.chunkCounts[c] = counts;
}

void Renderer::Impl::place_stars(const Scene& scene, const FrameUniforms& u, const TileGrid& grid,
                                 FrameGeometry& g) {
    const Clock::time_point start = Clock::now();
    place_star_field(scene.stars, u, grid.tilesX, grid.count, g.stars);
    g.starsMs = ms_since(start);
}

void Renderer::Impl::count_setup(const FrameGeometry& g, RenderStats& stats) {
    for (const SetupCounts& c : g.chunkCounts) {
        stats.trianglesCulled += c.culled;
        stats.trianglesClipped += c.clipped;
        stats.trianglesDropped += c.dropped;
        stats.trianglesDrawn += c.drawn;
    }
}

void Renderer::Impl::set_up_and_bin(const Scene& scene, const FrameUniforms& u,
                                    const TileGrid& grid, ThreadPool& pool, RenderStats& stats) {
    FrameGeometry& g = geometry[0];
    prepare_setup(*scene.mesh, grid, g);
    // One more job than chunks: the star field's, placing each star in its tile.
    pool.parallel_for(grid.chunks + 1, [&](int c, int) {
        if (c == grid.chunks) {
            place_stars(scene, u, grid, g);
            return;
        }
        set_up_chunk(scene, u, grid, g, c);
    });
    count_setup(g, stats);
    stats.times.starsMs = g.starsMs;
}

// A mesh of one chunk has both stages run by one thread while the others wait, and then the
// other threads' tiles read every triangle and vertex they draw from that thread's caches. Where
// the cores are slow to pass cache lines, that made the other threads' tiles slow, and the next
// frame's setup, writing over the lines they had read, several times slower than alone. Each
// thread instead runs both stages into a copy of its own, at the same time (the copies are the
// same), before the first tile it draws, and draws its tiles from it: no thread waits for
// another's copy (a loop making the copies before the tile loop made each thread wait for the
// slower copy, and cost a loop's start and end). Copy k is made by thread k only. A thread that
// comes to the tiles once copy 0 is made (a worker that was asleep) draws from copy 0 instead of
// keeping its tile waiting on a copy of its own.
void Renderer::Impl::make_copy(const TilePass& pass, int k) {
    const Mesh& mesh = *pass.scene.mesh;
    FrameGeometry& g = geometry[std::size_t(k)];
    const Clock::time_point start = Clock::now();
    g.vertices.resize(mesh.positions.size());
    prepare_setup(mesh, pass.grid, g);
    run_vertex_stage(mesh, pass.u, vertexMaterial, 0, mesh.positions.size(), g.vertices);
    const Clock::time_point setUp = Clock::now();
    set_up_chunk(pass.scene, pass.u, pass.grid, g, 0);
    if (pass.binsWanted) count_binned(pass.grid, g);
    g.vertexMs = std::chrono::duration<double, std::milli>(setUp - start).count();
    g.setupMs = ms_since(setUp);
    place_stars(pass.scene, pass.u, pass.grid, g);
    g.made = true;
}

const FrameGeometry& Renderer::Impl::geometry_for(const TilePass& pass, int thread) {
    if (copies == 1) return geometry[0];
    FrameGeometry& own = geometry[std::size_t(thread)];
    if (own.made) return own;
    if (thread != 0 && firstCopyMade.load(std::memory_order_acquire)) return geometry[0];
    make_copy(pass, thread);
    if (thread == 0) firstCopyMade.store(true, std::memory_order_release);
    return own;
}

void Renderer::Impl::draw_tile(const TilePass& pass, int job, int thread) {
    const TileGrid& grid = pass.grid;
    const int place = job / grid.bands;  // the tile's place in the jobs' order
    const int tile =
        grid.byRows ? place : (place % grid.tilesY) * grid.tilesX + place / grid.tilesY;
    const int rows = kTileSize / grid.bands;
    const int x0 = (tile % grid.tilesX) * kTileSize;
    const int y0 = (tile / grid.tilesX) * kTileSize + job % grid.bands * rows;
    const int x1 = std::min(x0 + kTileSize, pass.drawnWidth);
    const int y1 = std::min(y0 + rows, pass.drawnHeight);
    if (y0 >= y1) return;  // a band below the frame's last row
    const FrameGeometry& g = geometry_for(pass, thread);
    TileScratch& tileScratch = scratch[std::size_t(thread)];
    TileVisibility& visibility = tileScratch.visibility;
    visibility.reset(x0, y0, x1, y1);
    const std::vector<PlacedStar>& starsHere = g.stars.tiles[std::size_t(tile)];
    bool empty = starsHere.empty() && !pass.wholeTiles;  // background only: no span to draw
    for (int c = 0; c < grid.chunks && empty; ++c) empty = g.bins[c][tile].empty();
    // An empty job costs its fill alone, about the same for each: it is left untimed (cost 0),
    // since reading the clock costs a good share of that fill.
    const Clock::time_point jobStart = empty ? Clock::time_point() : Clock::now();
    if (!empty) {
        tileScratch.drawn.prepare(visibility, pass.buffers);
        if (pass.wholeTiles) visibility.cover_all();
        for (int c = 0; c < grid.chunks; ++c) {
            const auto& bin = g.bins[c][tile];
            rasterize_into(bin.data(), bin.size(), visibility, tileScratch.drawn);
        }
        for (const PlacedStar& star : starsHere)
            if (star.y >= y0 && star.y < y1) visibility.cover(star.x, star.y, star.x, star.y);
        const glm::ivec2 at = pass.inspected;
        const bool here = at.x >= x0 && at.x < x1 && at.y >= y0 && at.y < y1;
        TileVisibility::Group group;
        const int groupX = x0 + (at.x - x0) / kLanes * kLanes;
        if (here) group = visibility.groups[visibility.group(groupX, at.y)];
        jobShaded[job] = shade_tile(pass.u, visibility, tileScratch.drawn);
        if (here && group.triangle[at.x - groupX])
            trace_fragment(pass.u, visibility, group, at.x - groupX, pass.trace.emplace());
        draw_stars(starsHere, visibility, tileScratch.drawn);
    }

    // Resolve: the tile's pixels into every image asked for, while they are in cache.
    PixelRect pixels = pixels_of(tileScratch.drawn, x0, y0, x1, y1, visibility.row_stride(),
                                 pass.u.background, &visibility);
    pixels.blank = empty;
    if (pass.binsWanted) {
        pixels.binned = true;
        pixels.binShare =
            g.mostBinned ? float(g.tileTriangles[std::size_t(tile)]) / float(g.mostBinned) : 0.0f;
    }
    if (pass.samples > 1) pixels = downsample(pixels, pass.samples, tileScratch.reduced);
    const FrameRequest& request = pass.request;
    if (request.floats) copy_floats(pixels, pass.frame.floats);
    for (int v = 0; v < kViewCount; ++v) {
        if (request.views & view_bit(View(v)))
            resolve_rect(pixels, pass.format, View(v), pass.frame.views[v], jobDepth[job]);
        if (request.thumbnails & view_bit(View(v)))
            resolve_rect(pixels, pass.format, View(v), pass.frame.thumbnails[v],
                         jobThumbnailDepth[job]);
    }
    if (pass.tileSpans)
        for (int y = y0; y < y1; ++y)
            pass.tileSpans[std::size_t(tile % grid.tilesX) * std::size_t(pass.drawnHeight) +
                           std::size_t(y)] = {
                std::clamp(visibility.spanBegin[std::size_t(y - y0)], x0, x1),
                std::clamp(visibility.spanEnd[std::size_t(y - y0)], x0, x1)};
    if (!empty) nextJobCost[std::size_t(job)] = float(ms_since(jobStart));
}

void Renderer::Impl::join_tile_spans(const TileGrid& grid, int width, int height, bool recorded) {
    rowSpans.clear();
    if (!recorded) return;
    rowSpans.assign(std::size_t(height), RowSpan{width, 0});
    for (int column = 0; column < grid.tilesX; ++column) {
        const RowSpan* spans = &tileSpans[std::size_t(column) * std::size_t(height)];
        for (std::size_t y = 0; y < rowSpans.size(); ++y) {
            if (spans[y].begin >= spans[y].end) continue;
            rowSpans[y].begin = std::min(rowSpans[y].begin, spans[y].begin);
            rowSpans[y].end = std::max(rowSpans[y].end, spans[y].end);
        }
    }
}

void Renderer::Impl::finish_depth_views(const FrameRequest& request, Frame& frame,
                                        ThreadPool& pool) const {
    // The depth view's grey levels, once the tiles' ranges are known.
    const auto finish = [&](Image8& image, const std::vector<DepthRange>& ranges) {
        DepthRange range;
        for (const DepthRange& r : ranges) range.add(r);
        constexpr int kRows = 64;
        pool.parallel_for(chunk_count(std::size_t(image.height), kRows), [&](int c, int) {
            finish_depth(image, range, c * kRows, std::min(image.height, (c + 1) * kRows));
        });
    };
    if (request.views & view_bit(View::Depth)) finish(frame.views[int(View::Depth)], jobDepth);
    if (request.thumbnails & view_bit(View::Depth))
        finish(frame.thumbnails[int(View::Depth)], jobThumbnailDepth);
}

RenderStats Renderer::render(const Scene& scene, const RenderSettings& settings,
                             const FrameRequest& request, Frame& frame) {
    Impl& s = *impl_;
    // A choice once the pool this frame runs on exists and has threads to leave idle.
    const bool choosing = s.pool && s.poolThreads == settings.threads && s.pool->size() > 1;
    const double gapMs = s.lastFrameEnd == Clock::time_point() ? 0.0 : ms_since(s.lastFrameEnd);
    s.alone = choosing && s.choice.alone(gapMs);
    const RenderStats stats = draw(scene, settings, request, frame);
    if (choosing) s.choice.record(stats.times.totalMs);
    s.lastFrameEnd = Clock::now();
    return stats;
}

RenderStats Renderer::draw(const Scene& scene, const RenderSettings& settings,
                           const FrameRequest& request, Frame& frame, bool toUpscale) {
    const Clock::time_point frameStart = Clock::now();
    check_render_settings(scene, settings);
    Impl& s = *impl_;
    if (!scene.mesh->points.empty()) {
        Scene squares;
        return draw(with_point_sprites(scene, settings, squares), settings, request, frame,
                    toUpscale);
    }
    if (settings.renderScale < 1.0f) return render_scaled(scene, settings, request, frame);
    const int samples = settings.supersample;
    if (settings.width * samples > kMaxFramebufferSide ||
        settings.height * samples > kMaxFramebufferSide)
        throw Error(std::to_string(samples) + "x" + std::to_string(samples) + " supersampling of " +
                    std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                    " exceeds the largest frame (" + std::to_string(kMaxFramebufferSide) +
                    " per side)");
    // Supersampling draws a frame `samples` times the size; each tile reduces its own pixels
    // (tiles are a multiple of `samples` pixels wide and high, and so is the frame drawn).
    RenderSettings drawn = settings;
    drawn.width *= samples;
    drawn.height *= samples;
    drawn.supersample = 1;
    const Mesh& mesh = *scene.mesh;
    ThreadPool& pool = s.pool_for(settings.threads);
    const FrameUniforms u = make_uniforms(scene, drawn);
    RenderStats stats;
    stats.trianglesIn = mesh.triangle_count();

    // ---- The frame's outputs (the tiles write every pixel of each)
    const std::uint32_t buffers = buffers_for_views(request.views | request.thumbnails);
    const FrameFormat format{settings.width, settings.height, scene.shading == ShadingModel::Pbr,
                             scene.camera.nearPlane, scene.camera.farPlane};
    size_outputs(request, settings, format, buffers, frame);
    // The inspected pixel's first sample, in the drawn frame (outside it: none).
    const std::optional<glm::ivec2> inspected = inspected_pixel(request, settings);
    std::optional<FragmentTrace> trace;

    // ---- Vertex stage, primitive setup and binning
    Clock::time_point t = Clock::now();
    const bool inView = s.mesh_in_view(scene, u);
    TileGrid grid;
    grid.tilesX = (drawn.width + kTileSize - 1) / kTileSize;
    grid.tilesY = (drawn.height + kTileSize - 1) / kTileSize;
    grid.count = grid.tilesX * grid.tilesY;
    grid.byRows = toUpscale;
    while (pool.size() > 1 && grid.bands < kMostBands &&
           grid.count * grid.bands < kJobsPerThread * pool.size())
        grid.bands *= 2;
    grid.jobs = grid.count * grid.bands;
    grid.chunkSize = chunk_size(mesh.triangle_count(), pool.size());
    grid.chunks = inView ? chunk_count(mesh.triangle_count(), grid.chunkSize) : 0;
    if (!inView) stats.trianglesDropped = mesh.triangle_count();
    s.copies = pool.size() > 1 && grid.chunks == 1 &&
                       chunk_count(mesh.positions.size(),
                                   chunk_size(mesh.positions.size(), pool.size())) == 1
                   ? pool.size()
                   : 1;
    if (s.geometry.size() < std::size_t(s.copies)) s.geometry.resize(std::size_t(s.copies));
    const bool binsWanted = (request.views | request.thumbnails) & view_bit(View::Bins);
    if (s.copies > 1) {
        // The copies are made in the tile loop (make_copy); the vertex stage's share before them.
        stats.times.vertexMs = ms_since(t);
        for (FrameGeometry& g : s.geometry) g.made = false;
        s.firstCopyMade.store(false, std::memory_order_relaxed);
    } else {
        if (inView) s.transform_vertices(scene, u, pool);
        stats.times.vertexMs = ms_since(t);
        t = Clock::now();
        s.set_up_and_bin(scene, u, grid, pool, stats);
        // The binning view: each tile's triangles, against the most any tile holds.
        if (binsWanted) s.count_binned(grid, s.geometry[0]);
        stats.times.setupMs = ms_since(t);
    }

    // ---- Rasterization, pixel stage, output merge, resolve
    t = Clock::now();
    s.jobShaded.assign(grid.jobs, 0);
    s.jobDepth.assign(grid.jobs, DepthRange{});
    s.jobThumbnailDepth.assign(grid.jobs, DepthRange{});
    // Jobs number the tiles column by column (a tile's bands top to bottom). The pool gives each
    // thread a run of consecutive jobs, so a thread draws a band of columns, mostly the same band
    // every frame (its part of the images stays in its core's cache instead of moving between
    // cores), and threads helping each other draw tiles one above the other, never side by side
    // (side-by-side tiles share a cache line at their border in every row). Row-major order with
    // items handed out one by one ran 2 threads only 1.35x faster than 1 on the built-in scene,
    // Gouraud 1.05x. A frame drawn to be upscaled numbers them row by row instead: the upscale
    // splits the threads' work into bands of rows, so a thread then draws mostly the rows its
    // band reads (drawn by columns, each band read half its rows from the other core's cache,
    // and the tiles wrote over lines the other core had read). Each job's time this frame splits
    // the jobs between the threads next frame.
    const bool costKnown = s.jobCost.size() == std::size_t(grid.jobs);
    if (toUpscale) s.tileSpans.resize(std::size_t(grid.tilesX) * std::size_t(drawn.height));
    s.nextJobCost.assign(std::size_t(grid.jobs), 0.0f);
    // Supersampled tiles and float copies want every pixel of the tile in its storage.
    const TilePass pass{.scene = scene,
                        .u = u,
                        .request = request,
                        .format = format,
                        .frame = frame,
                        .grid = grid,
                        .drawnWidth = drawn.width,
                        .drawnHeight = drawn.height,
                        .samples = samples,
                        .buffers = buffers,
                        .wholeTiles = samples > 1 || request.floats,
                        .binsWanted = binsWanted,
                        .inspected = inspected ? *inspected * samples : glm::ivec2(-1),
                        .trace = trace,
                        .tileSpans = toUpscale && samples == 1 ? s.tileSpans.data() : nullptr};
    pool.parallel_for(
        grid.jobs, [&](int job, int thread) { s.draw_tile(pass, job, thread); },
        costKnown ? &s.jobCost : nullptr);
    std::swap(s.jobCost, s.nextJobCost);
    double copyMs = 0.0;  // the loop's time making the copy counted below
    if (s.copies > 1) {
        // Every job was drawn from a copy: the first made stands for them all.
        const FrameGeometry& g = *std::find_if(s.geometry.begin(), s.geometry.end(),
                                               [](const FrameGeometry& c) { return c.made; });
        Impl::count_setup(g, stats);
        stats.times.vertexMs += g.vertexMs;
        stats.times.setupMs = g.setupMs;
        stats.times.starsMs = g.starsMs;
        copyMs = g.vertexMs + g.setupMs + g.starsMs;
    }
    if (toUpscale) s.join_tile_spans(grid, drawn.width, drawn.height, pass.tileSpans != nullptr);
    for (std::uint64_t n : s.jobShaded) stats.pixelsShaded += n;
    s.finish_depth_views(request, frame, pool);
    stats.times.rasterMs = std::max(0.0, ms_since(t) - copyMs);
    frame.inspection = PixelInspection{};
    if (inspected) {
        frame.inspection =
            inspection_of(scene, u, trace ? &*trace : nullptr, inspected->x, inspected->y);
        set_inspected_color(frame.inspection, frame, *inspected, settings);
    }

    stats.times.totalMs = ms_since(frameStart);
    return stats;
}

}  // namespace stone
