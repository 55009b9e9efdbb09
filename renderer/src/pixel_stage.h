// Pixel stage: turns interpolated attributes into a colour, per shading model, for a batch of up
// to kLanes fragments of one material at a time (lane-wise arithmetic on Lanes). Materials turn
// parameters and textures into surface values; the shading models in shading.cpp turn surface
// values into light. Internal to the renderer.
#pragma once

#include "pipeline.h"
#include "shading_packet.h"

namespace stone {

// Shades the lanes of `group` in `mask` (bit i: lane i; all on one material) and writes their
// colour and debug buffers; lane i is framebuffer pixel first + i.
using ShadeBatchFn = void (*)(const FrameUniforms& u, const TileVisibility::Group& group,
                              std::uint32_t mask, std::uint32_t first, Framebuffer& fb);

// "Model only what a scene requires": the pixel stage specialised for the frame's shading model,
// whether the material has a texture and whether a debug buffer the pixel stage writes is asked
// for (the light types present and specular on/off are hoisted inside the shading models), chosen
// per triangle at draw time. With RenderSettings::specialisePixelStage off, the general stage.
ShadeBatchFn pixel_stage_for(const FrameUniforms& u, const FrameMaterial& m);

}  // namespace stone
