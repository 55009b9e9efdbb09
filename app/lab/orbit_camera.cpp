#include "orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace lab {
namespace {

constexpr float kMaxPitch = 89.0f;

glm::vec3 eye_offset(const Orbit& o) {
    const float yaw = glm::radians(o.yawDegrees);
    const float pitch = glm::radians(o.pitchDegrees);
    return o.distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                  std::cos(pitch) * std::cos(yaw));
}

}  // namespace

Orbit orbit_from_camera(const stone::Camera& camera) {
    Orbit o;
    o.target = camera.target;
    const glm::vec3 d = camera.eye - camera.target;
    const float len = glm::length(d);
    if (!(len > 1e-6f)) return o;  // eye on the target: keep the default angles
    o.distance = len;
    o.pitchDegrees = std::clamp(glm::degrees(std::asin(std::clamp(d.y / len, -1.0f, 1.0f))),
                                -kMaxPitch, kMaxPitch);
    o.yawDegrees = glm::degrees(std::atan2(d.x, d.z));
    return o;
}

stone::Camera camera_from_orbit(const stone::Camera& base, const Orbit& orbit) {
    stone::Camera c = base;
    c.target = orbit.target;
    c.eye = orbit.target + eye_offset(orbit);
    c.up = {0.0f, 1.0f, 0.0f};
    return c;
}

void orbit_rotate(Orbit& orbit, float dxPixels, float dyPixels) {
    orbit.yawDegrees = std::remainder(orbit.yawDegrees - 0.3f * dxPixels, 360.0f);
    orbit.pitchDegrees = std::clamp(orbit.pitchDegrees + 0.3f * dyPixels, -kMaxPitch, kMaxPitch);
}

void orbit_zoom(Orbit& orbit, float wheelSteps) {
    orbit.distance = std::clamp(orbit.distance * std::pow(0.85f, wheelSteps), 1e-3f, 1e5f);
}

void orbit_pan(Orbit& orbit, float fovYDegrees, float dxPixels, float dyPixels,
               float viewportHeight) {
    if (!(viewportHeight > 0.0f)) return;
    const glm::vec3 forward = -glm::normalize(eye_offset(orbit));
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0.0f, 1.0f, 0.0f)));
    const glm::vec3 up = glm::cross(right, forward);
    const float perPixel =
        2.0f * orbit.distance * std::tan(glm::radians(fovYDegrees) * 0.5f) / viewportHeight;
    orbit.target += (-dxPixels * right + dyPixels * up) * perPixel;
}

}  // namespace lab
