// Orbit camera for the lab: left-drag orbits around the target, the wheel zooms, right/middle-drag
// pans in the view plane. Angles in degrees, about the camera's up axis (+y unless the scene says
// otherwise: a z-up scene orbits about z).
#pragma once

#include "stone/model/scene.h"

namespace lab {

struct Orbit {
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};  // unit length
    float distance = 4.0f;
    float yawDegrees = 0.0f;     // around up; 0 = eye toward +z (toward +y when up is along z)
    float pitchDegrees = 20.0f;  // above the target's horizon, kept inside (-89, 89)
};

// The orbit that reproduces camera's eye, target and up (an up along the view takes the axis
// view_from_world takes).
Orbit orbit_from_camera(const stone::Camera& camera);
// `base` with its eye, target and up replaced by the orbit's; fov, near and far kept.
stone::Camera camera_from_orbit(const stone::Camera& base, const Orbit& orbit);

// Mouse motion in pixels: 0.3 degrees per pixel.
void orbit_rotate(Orbit& orbit, float dxPixels, float dyPixels);
// Positive steps move closer (distance * 0.85 per step), kept inside [1e-3, 1e5].
void orbit_zoom(Orbit& orbit, float wheelSteps);
// Moves the target so the point under the cursor follows it: a pixel is the view-plane extent at
// the target's distance divided by the viewport height.
void orbit_pan(Orbit& orbit, float fovYDegrees, float dxPixels, float dyPixels,
               float viewportHeight);

}  // namespace lab
