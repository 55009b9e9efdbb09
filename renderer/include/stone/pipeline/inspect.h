// The pixel inspector: why one pixel has its colour, term by term. The renderer fills it for the
// pixel FrameRequest::inspect names, from its own shading code run for that pixel's fragment with
// a trace (not a second implementation), so its final value is the pixel's own.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "stone/model/lights.h"
#include "stone/model/scene.h"

namespace stone {

enum class LightKind { Directional, Point, Spot };
const char* to_string(LightKind kind);

// One enabled light's share of a pixel. For Gouraud and flat shading the terms are those of the
// shading points the model uses: Gouraud's three corners interpolated with the pixel's weights,
// flat's face centroid (a corner the near plane made is lit where it lies, while the pixel
// interpolates the light along the clipped edge).
struct LightTerms {
    LightKind kind = LightKind::Directional;
    int index = 0;                      // in the scene's list of lights of its kind
    Falloff falloff = Falloff::Linear;  // point and spot lights
    glm::vec3 toLight{0.0f};            // L: unit, from the surface towards the light
    float nDotL = 0.0f;                 // saturate(N . L): the original lab's light ratio
    float attenuation = 1.0f;           // the distance falloff (1 for a directional light)
    float cone = 1.0f;                  // the spot cone factor (1 for the others)
    glm::vec3 half{0.0f};               // H = normalize(L + V)
    float nDotH = 0.0f;                 // saturate(N . H)
    // Blinn-Phong: saturate(N . H)^power; PBR: the specular lobe D * V.
    float highlight = 0.0f;
    // Blinn-Phong: the light's share of the diffuse light (radiance * N.L * attenuation * cone,
    // before the base colour and the clamp) and its specular colour; PBR: the diffuse and the
    // specular radiance it reflects (linear).
    glm::vec3 diffuse{0.0f};
    glm::vec3 specular{0.0f};
};

struct PixelInspection {
    bool inside = false;   // the pixel lies in the frame (else nothing below is set)
    int x = 0, y = 0;      // output pixel, from the top left
    bool surface = false;  // a triangle covers it (else background or a star; see color)
    ShadingModel model = ShadingModel::Phong;
    // The rest describe the fragment drawn for the pixel (with supersampling, the first sample of
    // its block, as the debug views; with a render scale, the drawn pixel under its centre).
    glm::vec3 position{0.0f};    // world space
    glm::vec3 normal{0.0f};      // the shading normal, unit (flat: the face's)
    glm::vec3 faceNormal{0.0f};  // the triangle's, by its winding (cross product), unit
    bool backFace = false;       // the winding faces away from the camera (culling off)
    glm::vec3 toViewer{0.0f};    // V: unit, from the surface towards the camera
    glm::vec2 uv{0.0f};
    float depth = 1.0f;  // window depth in [0, 1]
    bool textured = false;
    glm::vec3 texel{0.0f};      // the texture's sample (display values; linear for PBR)
    glm::vec3 baseColor{0.0f};  // the material's colour times the texel
    glm::vec3 ambient{0.0f};    // the ambient light (colour * strength)
    std::vector<LightTerms> lights;
    // Blinn-Phong models: ambient + sum of the lights' diffuse, the same clamped to [0, 1] (per
    // corner, before interpolating, for Gouraud), and the summed specular.
    glm::vec3 diffuseSum{0.0f};
    glm::vec3 diffuseClamped{0.0f};
    glm::vec3 specularSum{0.0f};
    // The pixel stage's colour: diffuseClamped * baseColor + specularSum, or PBR's outgoing linear
    // radiance; the output clamps it to [0, 1] (PBR: and sRGB-encodes it).
    glm::vec3 value{0.0f};
    // value clamped to [0, 1] in display units: PBR's sRGB-encoded, the others' as they are.
    glm::vec3 displayValue{0.0f};
    std::array<std::uint8_t, 3> fragmentColor{};  // value as the output writes it
    std::array<std::uint8_t, 3> color{};          // the pixel of the colour image itself
};

}  // namespace stone
