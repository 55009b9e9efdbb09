// Types passed between the pipeline stages (internal to the renderer). The stages, in order:
//   vertex_stage.cpp     object -> world -> clip; Gouraud lighting per vertex
//   primitive_setup.cpp  back-face culling, homogeneous clipping, w-divide, viewport, 16.8 snap
//   rasterizer.cpp       tiles, edge functions, top-left rule, interpolation, pixel stage, merge
//   star_field.cpp       depth-tested points behind the scene
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "stone/framebuffer.h"
#include "stone/render.h"
#include "stone/scene.h"
#include "stone/shading.h"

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

// ---- Attributes interpolated across a triangle -----------------------------------------------

enum Attribute : int {
    kAttrWorldPos = 0,   // 3
    kAttrNormal = 3,     // 3
    kAttrUv = 6,         // 2
    kAttrDiffuse = 8,    // 3, Gouraud / flat light
    kAttrSpecular = 11,  // 3
    kAttrCount = 14,
};

struct ClipVertex {
    glm::vec4 clip;
    std::array<float, kAttrCount> attr;
};

// ---- Per-frame state shared by the stages ----------------------------------------------------

struct FrameMaterial {
    glm::vec3 baseColor;     // linear for PBR, display values otherwise
    const Texture* texture;  // null: untextured (or textures off)
    float specularIntensity;
    float specularPower;
    float metallic;
    float roughness;
};

struct FrameUniforms {
    glm::mat4 clipFromWorld;
    glm::mat4 worldFromObject;
    glm::mat3 worldNormalFromObject;
    glm::vec3 cameraPosition;
    FrameLights lights;
    std::vector<FrameMaterial> materials;
    ShadingModel shading;
    RenderSettings settings;
    float nearPlane;
    float farPlane;
};

// A triangle ready to rasterize: snapped, counter-clockwise on screen (positive area in the edge
// function convention). Its corners' attributes are not copied: they point into the vertex
// stage's output, or into the setup chunk's ClippedAttributes for corners made by clipping (and
// for flat shading's per-face light), which keeps the triangle small for dense meshes.
struct RasterTriangle {
    std::int32_t x[3];
    std::int32_t y[3];
    std::int64_t area2;                   // twice the signed area in fixed-point units squared, > 0
    std::int32_t minX, minY, maxX, maxY;  // pixel bounds (inclusive), inside the viewport
    float z[3];                           // window depth in [0, 1]
    float invW[3];                        // 1 / w (1 for affine interpolation)
    const float* attr[3];                 // kAttrCount values per corner
    std::uint32_t material;
};

// Attributes of corners that do not exist in the vertex stage's output. A deque: pointers to its
// elements stay valid as it grows.
using ClippedAttributes = std::deque<std::array<float, kAttrCount>>;

struct SetupCounts {
    std::uint64_t culled = 0;
    std::uint64_t clipped = 0;
    std::uint64_t dropped = 0;
    std::uint64_t drawn = 0;
};

// ---- Stage entry points ----------------------------------------------------------------------

// Vertices [first, last) of the mesh to clip space plus attributes.
void run_vertex_stage(const Mesh& mesh, const FrameUniforms& u,
                      const std::vector<std::uint32_t>& vertexMaterial, std::size_t first,
                      std::size_t last, ClipVertex* out);

// Triangles [first, last): cull, clip, snap; appends to `out` (and to `clipped` for corners that
// are not among `vertices`, which must outlive `out`).
void run_primitive_setup(const Mesh& mesh, const FrameUniforms& u,
                         const std::vector<ClipVertex>& vertices,
                         const std::vector<std::uint32_t>& triangleMaterial, std::size_t first,
                         std::size_t last, std::vector<RasterTriangle>& out,
                         ClippedAttributes& clipped, SetupCounts& counts);

// A tile's visibility buffer: for each pixel, the nearest fragment so far (its triangle, null for
// none, and its perspective-correct corner weights). Rasterization fills it and the depth buffer;
// the pixel stage then shades each visible pixel once, in batches of kLanes pixels that share a
// material whatever their triangles, so hidden fragments and small triangles cost no shading.
struct TileVisibility {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the tile: [x0, x1) x [y0, y1)
    std::vector<const RasterTriangle*> triangle;
    std::vector<float> b0, b1, b2;

    void reset(int tileX0, int tileY0, int tileX1, int tileY1);
};

// Rasterizes `triangles` (in order) into the tile: coverage, early depth test, overdraw count.
void rasterize_into(const RasterTriangle* const* triangles, std::size_t count, TileVisibility& tile,
                    Framebuffer& fb);

// The pixel stage and output merge for every visible pixel of the tile; returns pixels shaded.
std::uint64_t shade_tile(const FrameUniforms& u, const TileVisibility& tile, Framebuffer& fb);

void draw_star_field(const StarField& stars, const FrameUniforms& u, Framebuffer& fb);

}  // namespace stone
