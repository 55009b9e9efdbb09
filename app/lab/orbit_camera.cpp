#include "orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace lab {
namespace {

constexpr float kMaxPitch = 89.0f;

// The horizon's axes for an up axis: `front` (yaw 0) is +z made perpendicular to up, or +y where
// up is along z; `side` (yaw 90) completes a right-handed frame, so +y up gives +x and +z.
struct Horizon {
    glm::vec3 side, front;
};

Horizon horizon(const glm::vec3& up) {
    const glm::vec3 seed = std::fabs(up.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::vec3 front = glm::normalize(seed - glm::dot(seed, up) * up);
    return {glm::cross(up, front), front};
}

glm::vec3 eye_offset(const Orbit& o) {
    const float yaw = glm::radians(o.yawDegrees);
    const float pitch = glm::radians(o.pitchDegrees);
    const Horizon h = horizon(o.up);
    return o.distance * (std::cos(pitch) * (std::sin(yaw) * h.side + std::cos(yaw) * h.front) +
                         std::sin(pitch) * o.up);
}

}  // namespace

Orbit orbit_from_camera(const stone::Camera& camera) {
    Orbit o;
    o.target = camera.target;
    const glm::vec3 d = camera.eye - camera.target;
    const float len = glm::length(d);
    const float upLength = glm::length(camera.up);
    if (upLength > 1e-6f && std::isfinite(upLength)) o.up = camera.up / upLength;
    // An up along the view cannot be orbited about: the axis view_from_world takes instead.
    if (len > 1e-6f && std::fabs(glm::dot(o.up, d / len)) > 0.9999f)
        o.up = std::fabs(d.y / len) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
    if (!(len > 1e-6f)) return o;  // eye on the target: keep the default angles
    o.distance = len;
    const Horizon h = horizon(o.up);
    o.pitchDegrees =
        std::clamp(glm::degrees(std::asin(std::clamp(glm::dot(d, o.up) / len, -1.0f, 1.0f))),
                   -kMaxPitch, kMaxPitch);
    o.yawDegrees = glm::degrees(std::atan2(glm::dot(d, h.side), glm::dot(d, h.front)));
    return o;
}

stone::Camera camera_from_orbit(const stone::Camera& base, const Orbit& orbit) {
    stone::Camera c = base;
    c.target = orbit.target;
    c.eye = orbit.target + eye_offset(orbit);
    c.up = orbit.up;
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
    const glm::vec3 right = glm::normalize(glm::cross(forward, orbit.up));
    const glm::vec3 up = glm::cross(right, forward);
    const float perPixel =
        2.0f * orbit.distance * std::tan(glm::radians(fovYDegrees) * 0.5f) / viewportHeight;
    orbit.target += (-dxPixels * right + dyPixels * up) * perPixel;
}

}  // namespace lab
