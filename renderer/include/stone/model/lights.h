// Light descriptions as the scene file and the lab edit them. Directions point the way the light
// travels (from the light towards the surface), as in the original lab.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

namespace stone {

// Distance falloff for point and spot lights, d = distance, r = radius (or range):
//   Linear:        1 - saturate(d / r)            (the original lab)
//   Quadratic:     (1 - saturate(d / r))^2        (the original lab, squared)
//   InverseSquare: saturate(1 - (d / r)^4)^2 / max(d, 0.01)^2, physical 1/d^2 windowed to reach 0
//                  at r (Karis, "Real Shading in Unreal Engine 4", SIGGRAPH 2013 notes); intensity
//                  is then the value at distance 1, and d < 0.01 is clamped so a light on the
//                  surface stays finite.
// r <= 0 (or NaN) means the light reaches nothing: attenuation 0 everywhere.
enum class Falloff { Linear, Quadratic, InverseSquare };
// The scene format's name: "linear", "quadratic", "inverse_square".
const char* to_string(Falloff falloff);

// The original lab's expanding/shrinking point light: the radius moves between minRadius and
// maxRadius with the given period, r(t) = min + (max - min) * (0.5 - 0.5 cos(2 pi t / period)).
struct RadiusPulse {
    bool enabled = false;
    float minRadius = 0.5f;
    float maxRadius = 3.0f;
    float periodSeconds = 4.0f;
};

struct DirectionalLight {
    bool enabled = true;
    glm::vec3 direction{-0.577f, -0.577f, 0.577f};
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
};

struct PointLight {
    bool enabled = true;
    glm::vec3 position{0.0f, 1.0f, 0.0f};
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
    float radius = 2.0f;
    Falloff falloff = Falloff::Quadratic;
    RadiusPulse pulse;
};

// Soft edge between the inner and outer cone (full angles measured from the axis, in degrees);
// a hard cut when they are equal.
struct SpotLight {
    bool enabled = true;
    glm::vec3 position{0.0f, 2.0f, 0.0f};
    glm::vec3 direction{0.0f, -1.0f, 0.0f};
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
    float innerAngleDegrees = 20.0f;
    float outerAngleDegrees = 30.0f;
    float range = 5.0f;
    Falloff falloff = Falloff::Quadratic;
};

// Added to the light ratio as the original lab does: ratio = saturate(ratio + ambient).
struct Ambient {
    glm::vec3 color{1.0f};
    float strength = 0.1f;
};

struct LightSet {
    std::vector<DirectionalLight> directional;
    std::vector<PointLight> point;
    std::vector<SpotLight> spot;
    Ambient ambient;
};

}  // namespace stone
