// Pixel stage: turns interpolated attributes into a colour, per shading model, for a batch of up
// to kLanes fragments of one material at a time (lane-wise arithmetic on Lanes). Materials turn
// parameters and textures into surface values; the shading models in shading.cpp turn surface
// values into light. Internal to the renderer.
#pragma once

#include "pipeline.h"
#include "shading_packet.h"

namespace stone {

// Visible pixels waiting to be shaded: one material, each lane its own triangle. Lanes from
// `count` on repeat lane 0 (so every lane reads valid, finite attributes) and are not written.
struct FragmentBatch {
    int count = 0;
    std::uint32_t pixel[kLanes] = {};
    const RasterTriangle* triangle[kLanes] = {};
    // Weights of each lane's triangle's three corners: perspective-correct barycentrics.
    Lanes b0 = {}, b1 = {}, b2 = {};
};

// Shades the batch and writes colour and the debug buffers.
using ShadeBatchFn = void (*)(const FrameUniforms& u, const FragmentBatch& batch, Framebuffer& fb);

// "Model only what a scene requires": the pixel stage specialised for the frame's shading model,
// whether the material has a texture and whether a debug buffer the pixel stage writes is asked
// for (the light types present and specular on/off are hoisted inside the shading models), chosen
// per triangle at draw time. With RenderSettings::specialisePixelStage off, the general stage.
ShadeBatchFn pixel_stage_for(const FrameUniforms& u, const FrameMaterial& m);

}  // namespace stone
