// Types passed between the pipeline stages (internal to the renderer). The stages, in order:
//   vertex_stage.cpp     object -> world -> clip; Gouraud lighting per vertex
//   primitive_setup.cpp  back-face culling, homogeneous clipping, w-divide, viewport, 16.8 snap
//   rasterizer.cpp       tiles, edge functions, top-left rule, barycentrics, early depth test
//   pixel_stage.cpp      interpolation, materials, shading per visible pixel, output merge
//   star_field.cpp       depth-tested points behind the scene, drawn per tile
//   resolve.cpp          each tile's values into the frame's 8-bit images (resolve_rect.h)
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <vector>

#include "shading_packet.h"
#include "stone/model/math.h"
#include "stone/model/scene.h"
#include "stone/pipeline/framebuffer.h"
#include "stone/pipeline/render.h"
#include "stone/pipeline/shading.h"
#include "stone/pipeline/star_field.h"

namespace stone {

// ---- Fixed point and guard band --------------------------------------------------------------

constexpr int kSubpixelBits = 8;  // 16.8 fixed point
constexpr std::int32_t kSubpixelOne = 1 << kSubpixelBits;
// Triangles are clipped to the viewport grown by this many pixels on each side. With the largest
// supported framebuffer side (kMaxFramebufferSide) snapped coordinates stay below 2^23, so edge
// function products (two differences of < 2^24) stay below 2^48 and fit int64 with room to spare.
constexpr int kGuardBandPixels = 4096;
constexpr int kMaxFramebufferSide = 16384;
constexpr int kTileSize = 64;
// A triangle whose corners lie at most this many pixels apart on each axis has edge values below
// 2^30 wherever the rasterizer evaluates them (see rasterize_triangle).
constexpr int kSmallTriangleSpan = 64;

// ---- Attributes interpolated across a triangle -----------------------------------------------

enum Attribute : int {
    kAttrWorldPos = 0,   // 3
    kAttrNormal = 3,     // 3
    kAttrUv = 6,         // 2
    kAttrDiffuse = 8,    // 3, Gouraud / flat light
    kAttrSpecular = 11,  // 3
    kAttrCount = 14,
};

// A vertex's position on screen: 16.8 fixed point, window depth, 1 / w.
struct ScreenVertex {
    std::int32_t x, y;
    float z, invW;
};

struct ClipVertex {
    glm::vec4 clip;
    std::array<float, kAttrCount> attr;
};

// A vertex's tests and snapped position (finish_clip_vertex), so that a triangle that needs no
// clipping reuses its corners' instead of redoing them per triangle.
struct VertexCorner {
    ScreenVertex screen;       // valid when outcode == 0
    std::uint8_t outcode;      // ClipPlanes::outcode bits
    std::uint8_t viewportOut;  // viewport_outcode bits
    bool finite;
};

// The vertex stage's output, two arrays indexed alike: `corners`, what primitive setup reads of
// every triangle's corners, apart from `vertices`, read only for triangles it clips and by the
// pixel stage. The setup's pass over a dense mesh then reads 20 bytes a corner rather than a
// whole vertex, and leaves alone the lines the pixel stage reads on other threads.
struct TransformedVertices {
    std::vector<ClipVertex> vertices;
    std::vector<VertexCorner> corners;

    void resize(std::size_t n) {
        vertices.resize(n);
        corners.resize(n);
    }
};

// ---- Per-frame state shared by the stages ----------------------------------------------------

struct FrameMaterial {
    glm::vec3 baseColor;     // linear for PBR, display values otherwise
    const Texture* texture;  // null: untextured (or textures off)
    float specularIntensity;
    float specularPower;
    Highlight highlight;  // of specularPower, with RenderSettings::fastMath
    float metallic;
    float roughness;
    // Material::metallicRoughnessTexture for the physically based model with textures on; null
    // otherwise.
    const Texture* metallicRoughness;
};

struct FrameUniforms {
    glm::mat4 clipFromWorld;
    glm::mat4 worldFromObject;
    glm::mat3 worldNormalFromObject;
    glm::vec3 cameraPosition;
    FrameLights lights;
    std::vector<FrameMaterial> materials;
    ShadingModel shading;
    glm::vec3 background;  // linear for PBR, display values otherwise
    RenderSettings settings;
    float nearPlane;
    float farPlane;
};

// A packet's material: the frame material's parameters, its base colour on every lane.
inline void set_material(SurfacePacket& s, const FrameMaterial& m) {
    s.baseColor = broadcast(m.baseColor);
    s.specularIntensity = m.specularIntensity;
    s.highlight = m.highlight;
    s.metallic = splat(m.metallic);
    s.roughness = splat(m.roughness);
}

// ---- Clip space and the viewport ---------------------------------------------------------------

constexpr int kPlaneCount = 6;
constexpr int kMaxClipVertices = 3 + kPlaneCount;

// `bit` where `test` holds, else 0: for a comparison of doubles and, lane by lane, for a lane
// mask (all bits set = true) of lanes of doubles, so that the outcode formulas below are written
// once for both (the vertex stage runs them on lanes).
inline int bit_if(bool test, int bit) {
    return test ? bit : 0;
}
template <typename Mask>
Mask bit_if(Mask test, int bit) {
    return test & bit;
}

// Signed distances to the clip planes (inside >= 0): near (w = near), far (z = w), then the
// guard band left, right, bottom, top.
struct ClipPlanes {
    double nearPlane;
    double gx;  // guard band half-width in NDC units
    double gy;

    template <typename D>
    D distance(int plane, D x, D y, D z, D w) const {
        switch (plane) {
            case 0:
                return w - nearPlane;
            case 1:
                return w - z;
            case 2:
                return x + gx * w;
            case 3:
                return gx * w - x;
            case 4:
                return y + gy * w;
            default:
                return gy * w - y;
        }
    }

    double distance(int plane, const glm::dvec4& c) const {
        return distance(plane, c.x, c.y, c.z, c.w);
    }

    // Bit p set where outside plane p.
    template <typename D>
    auto outcode(D x, D y, D z, D w) const {
        return bit_if(distance(0, x, y, z, w) < 0.0, 1) | bit_if(distance(1, x, y, z, w) < 0.0, 2) |
               bit_if(distance(2, x, y, z, w) < 0.0, 4) | bit_if(distance(3, x, y, z, w) < 0.0, 8) |
               bit_if(distance(4, x, y, z, w) < 0.0, 16) |
               bit_if(distance(5, x, y, z, w) < 0.0, 32);
    }
};

// Outside the viewport proper (not the guard band): a triangle wholly beyond one of these edges
// covers no pixel.
template <typename D>
auto viewport_outcode(D x, D y, D w) {
    return bit_if(x < -w, 1) | bit_if(x > w, 2) | bit_if(y < -w, 4) | bit_if(y > w, 8);
}

inline ClipPlanes clip_planes_for(const FrameUniforms& u) {
    const float width = float(u.settings.width), height = float(u.settings.height);
    return {u.nearPlane, (width * 0.5f + kGuardBandPixels) / (width * 0.5f),
            (height * 0.5f + kGuardBandPixels) / (height * 0.5f)};
}

// A clip position inside every plane on the screen: x and y on the snapping grid, in subpixels
// of that grid (integers held in doubles), window depth (not yet clamped to [0, 1]) and 1 / w;
// for a double or lanes of doubles. `subpixelBits` 8 snaps to the 16.8 grid; 4 to every 16th
// point of it.
template <typename D>
struct ScreenPoint {
    D x, y, z, invW;
};

template <typename D>
ScreenPoint<D> screen_point(D x, D y, D z, D w, int width, int height, int subpixelBits) {
    const D invW = 1.0 / w;
    const double grid = double(1 << subpixelBits);
    // Inside the guard band |v| < 2^24, far below 2^51: adding and subtracting 1.5 * 2^52 rounds
    // to an integer, to even on ties (as lrint in the default rounding mode).
    const auto round = [&](D v) { return (v * grid + 0x1.8p52) - 0x1.8p52; };
    return {round((x * invW * 0.5 + 0.5) * double(width)),
            round((0.5 - y * invW * 0.5) * double(height)), z * invW * 0.5 + 0.5, invW};
}

inline ScreenVertex to_screen(const glm::dvec4& clip, int width, int height, int subpixelBits) {
    const ScreenPoint<double> p =
        screen_point(clip.x, clip.y, clip.z, clip.w, width, height, subpixelBits);
    const std::int32_t step = kSubpixelOne >> subpixelBits;
    return {std::int32_t(p.x) * step, std::int32_t(p.y) * step, saturate(float(p.z)),
            float(p.invW)};
}

// Outcodes, finiteness and (inside every plane) the snapped screen position of `clip`.
inline VertexCorner finish_clip_vertex(const FrameUniforms& u, const ClipPlanes& planes,
                                       const glm::vec4& clip) {
    const glm::dvec4 c(clip);
    VertexCorner v;
    v.finite = std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
    v.outcode = std::uint8_t(v.finite ? planes.outcode(c.x, c.y, c.z, c.w) : 0x3F);
    v.viewportOut = std::uint8_t(v.finite ? viewport_outcode(c.x, c.y, c.w) : 0);
    v.screen = v.outcode == 0
                   ? to_screen(c, u.settings.width, u.settings.height, u.settings.subpixelBits)
                   : ScreenVertex{0, 0, 0.0f, 0.0f};
    return v;
}

// Flat shading's light: one evaluation per face, at its centroid with the face normal.
struct FaceLight {
    glm::vec3 normal, diffuse, specular;
    glm::vec3 centroid;  // where it was evaluated (for the pixel inspector)
};

// A triangle ready to rasterize: snapped, counter-clockwise on screen (positive area in the edge
// function convention). Its corners' attributes are not copied: they point into the vertex
// stage's output, or into the setup chunk's SetupStorage for corners made by clipping; flat
// shading's light is the face's own (also in SetupStorage), so flat triangles copy nothing either.
struct RasterTriangle {
    std::int32_t x[3];
    std::int32_t y[3];
    std::int64_t area2;                   // twice the signed area in fixed-point units squared, > 0
    std::int32_t minX, minY, maxX, maxY;  // pixel bounds (inclusive), inside the viewport
    float z[3];                           // window depth in [0, 1]
    float invW[3];                        // 1 / w (1 for affine interpolation)
    const float* attr[3];                 // kAttrCount values per corner
    const FaceLight* face;                // flat shading's light of the whole face; else null
    std::uint32_t material;
    bool small;  // corners at most kSmallTriangleSpan apart per axis (32-bit edge values suffice)
    bool backFacing;  // the mesh's winding faces away from the camera (drawn with culling off)
    bool clipped;     // made by clipping (the setup view)
    // Bit k: the edge opposite corner k lies on the near plane, made by clipping (the setup view).
    std::uint8_t nearEdges;
};

// What one setup chunk's triangles point into besides the vertex stage's output: attributes of
// corners made by clipping (a deque: pointers to its elements stay valid as it grows) and the
// faces' flat light.
struct SetupStorage {
    std::deque<std::array<float, kAttrCount>> clipped;
    std::vector<FaceLight> faceLights;  // indexed by triangle - first of the chunk
};

struct SetupCounts {
    std::uint64_t culled = 0;
    std::uint64_t clipped = 0;
    std::uint64_t dropped = 0;
    std::uint64_t drawn = 0;
};

// The frame's materials: overrides applied, base colour linearised for PBR, textures only when
// on (shared by the renderer and the reference renderer).
std::vector<FrameMaterial> frame_materials(const Scene& scene, const RenderSettings& settings);

// Throws stone::Error naming the size when a frame side is outside [1, kMaxFramebufferSide].
void check_frame_size(int width, int height);

// ---- Stage entry points ----------------------------------------------------------------------

// Vertices [first, last) of the mesh to clip space plus attributes, into the same places of
// `out` (sized for the mesh).
void run_vertex_stage(const Mesh& mesh, const FrameUniforms& u,
                      const std::vector<std::uint32_t>& vertexMaterial, std::size_t first,
                      std::size_t last, TransformedVertices& out);

// Triangles [first, last): cull, clip, snap; appends to `out`, whose triangles point into
// `vertices` and `storage` (both must outlive them).
void run_primitive_setup(const Mesh& mesh, const FrameUniforms& u,
                         const TransformedVertices& vertices,
                         const std::vector<std::uint32_t>& triangleMaterial, std::size_t first,
                         std::size_t last, std::vector<RasterTriangle>& out, SetupStorage& storage,
                         SetupCounts& counts);

// A tile's visibility buffer: for each pixel, the nearest fragment so far (its depth, its
// triangle, and its corner weights before the perspective division). Rasterization fills it; the
// pixel stage then shades each visible pixel once, so hidden fragments cost no shading. Pixels
// are kept in groups of kLanes of a row, one vector each, groups starting at x0 + a multiple of
// kLanes (a row's last group is padded past x1 and never covered): rasterization tests and merges
// a whole group at a time, and the pixel stage shades one. Triangles are named by their index in
// `triangles`, so a group's triangles are one vector of 32-bit lanes too.
struct TileVisibility {
    // Empty: depth 1, no triangle (the weights are then not read).
    struct alignas(32) Group {
        Lanes depth = Lanes{} + 1.0f;  // window z; 1 = nothing drawn
        // l_k / w_k for the screen-space barycentrics l_k: the perspective-correct weights once
        // divided by their sum, which the pixel stage does for the fragments that stay visible
        // (not for every fragment merged).
        Lanes q0, q1, q2;
        LaneInts triangle = {};  // index in `triangles`; 0 = none
    };

    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the tile: [x0, x1) x [y0, y1)
    int groupsPerRow = 0;
    std::vector<Group> groups;
    std::vector<const RasterTriangle*> triangles;  // the tile's triangles in draw order, after null
    // Per row (index y - y0), the columns [spanBegin, spanEnd) of the groups that may hold
    // something (a triangle's bounds or a star touched them), whole groups clipped to x1: only
    // these are shaded and resolved from the tile's storage; every other pixel is background.
    std::vector<std::int32_t> spanBegin, spanEnd;

    // Makes it the visibility of the given tile, every group empty, no span. Groups are empty but
    // between rasterization and shade_tile, which empties each group it has shaded (it has it in
    // cache), so reset only sizes them.
    void reset(int tileX0, int tileY0, int tileX1, int tileY1);

    // Widens the spans of rows [ya, yb] to the groups holding columns [xa, xb] (inclusive, inside
    // the tile); cover_all spans every row whole.
    void cover(int xa, int ya, int xb, int yb) {
        const std::int32_t begin = x0 + (xa - x0) / kLanes * kLanes;
        const std::int32_t end = std::min(x1, x0 + ((xb - x0) / kLanes + 1) * kLanes);
        for (int y = ya; y <= yb; ++y) {
            const std::size_t r = std::size_t(y - y0);
            spanBegin[r] = std::min(spanBegin[r], begin);
            spanEnd[r] = std::max(spanEnd[r], end);
        }
    }
    void cover_all() { cover(x0, y0, x1 - 1, y1 - 1); }

    // Index in `groups` of the group holding pixel (x, y) of the tile, x = x0 + a multiple of
    // kLanes.
    std::size_t group(int x, int y) const {
        return std::size_t(y - y0) * std::size_t(groupsPerRow) + std::size_t((x - x0) / kLanes);
    }
    // Pixels between rows of the tile's storage (TileBuffers): rows are whole groups.
    std::size_t row_stride() const { return std::size_t(groupsPerRow * kLanes); }
    // Index of pixel (x, y) in the tile's storage.
    std::size_t pixel(int x, int y) const {
        return std::size_t(y - y0) * row_stride() + std::size_t(x - x0);
    }
};

// A tile's own colour, depth and debug values while it is drawn, indexed by
// TileVisibility::pixel (rows padded to whole groups): the pixel stage and the stars write them
// inside the tile's spans, and the tile's resolve reads them into the frame's images. Debug
// buffers exist when asked for and are zero outside what the pixel stage wrote.
struct TileBuffers {
    std::uint32_t buffers = 0;  // DebugBuffer bits
    std::vector<glm::vec3> color;
    std::vector<float> depth;
    std::vector<glm::vec3> normal;
    std::vector<std::uint16_t> overdraw;
    std::vector<glm::vec3> lighting;
    std::vector<glm::vec2> uv;
    std::vector<std::uint8_t> setup;  // SetupCode

    // Sized for `tile` with the given debug buffers, those cleared.
    void prepare(const TileVisibility& tile, std::uint32_t wanted);
};

// Rasterizes `triangles` (in order) into the tile: coverage, early depth test, overdraw count;
// widens the tile's spans by each triangle's bounds.
void rasterize_into(const RasterTriangle* const* triangles, std::size_t count, TileVisibility& tile,
                    TileBuffers& out);

// The pixel stage and output merge for every visible pixel in the tile's spans, and the
// background for every other pixel there; writes those pixels' depth too (the storage is not
// cleared beforehand), and leaves the tile's groups empty. Returns pixels shaded.
std::uint64_t shade_tile(const FrameUniforms& u, TileVisibility& tile, TileBuffers& out);

// One fragment as the pixel stage shaded it, its shading traced (the pixel inspector).
struct FragmentTrace {
    const RasterTriangle* triangle = nullptr;
    int lane = 0;        // the traced lane of the packets below
    Lanes b0, b1, b2;    // its perspective-correct corner weights
    float depth = 1.0f;  // window depth
    glm::vec2 uv{0.0f};
    SurfacePacket surface;  // position, normal, base colour (texel applied), material
    bool textured = false;
    Vec3Packet texel;
    Vec3Packet diffuse, specular;  // the Blinn-Phong models' light
    Vec3Packet color;              // the pixel stage's colour
    // The shading model's trace where it ran: Phong and PBR at the pixel (lane `lane`), Gouraud
    // at the triangle's corners (lanes 0 to 2), flat at the face's centroid (lane 0).
    ShadeTrace shading;
};

// Runs the pixel stage for lane `lane` of `group` (covered, in `tile`, whose triangles are still
// valid) as shade_tile does, with a trace.
void trace_fragment(const FrameUniforms& u, const TileVisibility& tile,
                    const TileVisibility::Group& group, int lane, FragmentTrace& out);

// The pixel inspector's account of output pixel (x, y) from its traced fragment (null: no
// triangle covers it), the lights as `scene` lists them.
PixelInspection inspection_of(const Scene& scene, const FrameUniforms& u,
                              const FragmentTrace* fragment, int x, int y);

// A star where it lands this frame: its pixel and its colour (linear for PBR, display values
// otherwise).
struct PlacedStar {
    std::int32_t x, y;
    glm::vec3 color;
};

// A star field's stars (generate_stars), generated once for its settings (`madeFor`), and their
// directions by component (x[i], y[i], z[i] of stars[i]), padded with zeros to whole packets of
// four, for the frame's first test of which stars can land in it; and where they land.
struct StarSet {
    StarField madeFor;
    std::vector<Star> stars;
    std::vector<float> x, y, z;
    // [tileY * tilesX + tileX]: the stars landing in that tile, in order.
    std::vector<std::vector<PlacedStar>> tiles;
    // What `tiles` was placed for (none: not placed since the stars were generated, or the field
    // is off). A frame with the same view, size and colour space keeps the last frame's places:
    // the camera stands still while lights and materials change.
    struct Placement {
        glm::mat4 clipFromWorld;
        int width, height, tilesX;
        bool linear;
        bool operator==(const Placement&) const = default;
    };
    std::optional<Placement> placedFor;
};

// The stars in front of the camera and inside the frame, in order, each listed under the tile
// holding its pixel (set.tiles, one list for each of the frame's `tileCount` tiles); `set` keeps
// the generated stars between frames, and its lists stand as they are where the stars would be
// placed as they were last (StarSet::placedFor).
void place_star_field(const StarField& stars, const FrameUniforms& u, int tilesX, int tileCount,
                      StarSet& set);

// Draws the stars in the tile's rows where no surface is (depth still 1), after the tile is
// shaded; their pixels must lie in the tile's spans (cover them before shading).
void draw_stars(const std::vector<PlacedStar>& stars, const TileVisibility& tile, TileBuffers& out);

}  // namespace stone
