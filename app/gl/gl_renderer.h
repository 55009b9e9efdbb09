// The scene through OpenGL 3.3, for the lab's GPU view and the CLI's `--gl`: GLSL that implements
// the CPU renderer's formulas (flat, Gouraud, Phong, Cook-Torrance; directional, point with each
// falloff and the pulse, spot with both cones, ambient; textures with the same filter and wrap),
// so that the two pictures differ only where rasterization rules, float precision and texture
// filtering do (docs/lighting.md, "The GPU view").
#pragma once

#include <memory>
#include <string>

#include "stone/model/image.h"
#include "stone/model/render_settings.h"
#include "stone/model/scene.h"

namespace stone::gl {

class Renderer {
  public:
    // Needs a current OpenGL 3.3 core context (an OffscreenContext, or the lab's window) on the
    // calling thread for its whole life. Throws stone::Error when a shader does not build.
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Draws the scene at the settings' size and reads the image back (row 0 at the top). Honours
    // the shading model, lights and time, materials and their textures, texture filter and wrap,
    // back-face culling, affine interpolation, fast maths and the star field; one sample per
    // pixel at full size (supersampling and render scale are the CPU renderer's levers), the
    // GPU's own subpixel precision. Throws stone::Error for what it does not draw (a point cloud,
    // more lights of one kind than kMostLights) and for a size outside the renderer's range.
    Image8 render(const Scene& scene, const RenderSettings& settings);

    static constexpr int kMostLights = 16;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The current context's OpenGL renderer and version, e.g. "llvmpipe (LLVM 15.0.6, 256 bits),
// 4.5 (Core Profile) Mesa 22.3.6": which OpenGL a figure comes from.
std::string renderer_name();

}  // namespace stone::gl
