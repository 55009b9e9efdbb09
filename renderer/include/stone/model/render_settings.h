// How a frame is drawn: its size, the pipeline's switches and the accuracy rungs. Plain data,
// shared by the renderer, the scene format (its "settings" section) and the front ends.
#pragma once

#include "stone/model/texture.h"

namespace stone {

struct RenderSettings {
    int width = 1280;
    int height = 720;
    bool backfaceCulling = true;
    int threads = 0;  // 0 = one per hardware thread
    bool textures = true;
    TextureFilter filter = TextureFilter::Bilinear;
    TextureWrap wrap = TextureWrap::Repeat;
    bool perspectiveCorrect = true;  // false = affine interpolation, the lower-accuracy rung
    // Vertex snapping: 8 (16.8 fixed point) or 4 (vertices on a 1/16-pixel grid, the
    // lower-accuracy rung; coverage is still evaluated on the 16.8 grid).
    int subpixelBits = 8;
    // Samples per pixel per axis (1, 2 or 4): the frame is drawn at that many times the size and
    // each block of colour averaged (in the colour's working space: linear for PBR); depth and
    // the debug values keep each block's first sample. Costs about supersample^2 times the pixel
    // work.
    int supersample = 1;
    // Render scale (1/16 to 1): the frame is drawn at that share of the size on each axis (at
    // least one pixel) and its images upscaled bilinearly to the size: the lever users reach for
    // first, costing about scale^2 of the pixel work plus the upscale. Thumbnails are sampled from
    // the drawn frame (and upscaled where they are larger than it); Frame::floats holds the drawn
    // frame's values.
    float renderScale = 1.0f;
    // Fast maths: the Blinn-Phong highlight uses Schlick's rational x / (n - n x + x) instead of
    // the accurate power (a wider lobe, cheaper). The lower-accuracy rung; the reference ignores
    // it.
    bool fastMath = false;
    // The pixel stage specialised for what the frame uses (shading model, texture, debug
    // buffers); false runs the general one (every attribute, every feature), which gives the same
    // image more slowly: for comparison and benchmarks.
    bool specialisePixelStage = true;
    // Points of a point cloud: squares this many output pixels across (1 to 64).
    float pointSize = 3.0f;
    float timeSeconds = 0.0f;  // animation time (the point-light pulse)
};

}  // namespace stone
