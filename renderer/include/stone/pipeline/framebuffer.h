// A frame's float values at full size: colour and depth always, the debug buffers when asked
// for. The reference renderer writes one; a render keeps one only when asked (FrameRequest).
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace stone {

// Debug values written by the same pass as the colour; a value no view shows is not computed.
enum DebugBuffer : std::uint32_t {
    kBufferNormals = 1u << 0,   // world normal of the visible surface
    kBufferOverdraw = 1u << 1,  // fragments that passed coverage (before the depth test)
    kBufferLighting = 1u << 2,  // light arriving at the surface, without the texture
    kBufferUv = 1u << 3,        // texture coordinates of the visible surface
    kBufferSetup = 1u << 4,     // primitive setup's outcome for the visible triangle (SetupCode)
    kBufferAll = 0x1Fu,
};

// A pixel's primitive-setup code: which triangle class covers it (0 = none), whether it was
// clipped, whether it lies on an edge the near plane made, and a shade that tells neighbouring
// triangles apart.
enum SetupCode : std::uint8_t {
    kSetupFront = 1,
    kSetupBack = 2,       // a back face, drawn because culling is off
    kSetupClipped = 4,    // made by clipping against the near or far plane or the guard band
    kSetupNearEdge = 8,   // within 1.5 pixels of an edge the near plane made
    kSetupShadeShift = 4  // bits 4-7: the triangle's shade, 0 to 15
};

struct Framebuffer {
    int width = 0;
    int height = 0;
    std::uint32_t buffers = 0;  // DebugBuffer bits allocated and written
    bool linearColor = false;   // colour holds linear light (sRGB-encode on resolve)
    float nearPlane = 0.0f;     // of the camera that drew the frame, to linearise depth
    float farPlane = 0.0f;

    std::vector<glm::vec3> color;
    std::vector<float> depth;  // window z in [0, 1]; 1 = far / nothing drawn
    std::vector<glm::vec3> normal;
    std::vector<std::uint16_t> overdraw;
    std::vector<glm::vec3> lighting;
    std::vector<glm::vec2> uv;
    std::vector<std::uint8_t> setup;

    void resize(int width, int height, std::uint32_t buffers);
};

}  // namespace stone
