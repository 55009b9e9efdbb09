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
    kBufferAll = 0xFu,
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

    void resize(int width, int height, std::uint32_t buffers);
};

}  // namespace stone
