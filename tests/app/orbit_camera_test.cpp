// The lab's orbit camera: it reproduces the scene's camera, and orbits about the scene's up.
#include "orbit_camera.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

namespace lab {
namespace {

void expect_near(const glm::vec3& a, const glm::vec3& b, const char* what) {
    EXPECT_LT(glm::length(a - b), 1e-4f) << what << ": (" << a.x << ", " << a.y << ", " << a.z
                                         << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")";
}

TEST(OrbitCamera, ReproducesTheCameraForAnyUp) {
    for (const glm::vec3 up : {glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0),
                               glm::normalize(glm::vec3(0.3f, 1.0f, -0.2f))}) {
        stone::Camera c;
        c.eye = {2.0f, -1.0f, 3.0f};
        c.target = {0.5f, 0.25f, -0.5f};
        c.up = up * 2.0f;  // any length
        const stone::Camera back = camera_from_orbit(c, orbit_from_camera(c));
        expect_near(back.eye, c.eye, "eye");
        expect_near(back.target, c.target, "target");
        expect_near(back.up, up, "up");
    }
}

// Dragging sideways turns about up: a z-up scene keeps the eye's height along z (the lab forced
// +y before, so a z-up scene tumbled).
TEST(OrbitCamera, SidewaysDragTurnsAboutTheScenesUp) {
    stone::Camera c;
    c.eye = {4.0f, 1.0f, 2.0f};
    c.target = {0.0f, 0.0f, 0.5f};
    c.up = {0.0f, 0.0f, 1.0f};
    Orbit o = orbit_from_camera(c);
    orbit_rotate(o, 300.0f, 0.0f);
    const stone::Camera turned = camera_from_orbit(c, o);
    EXPECT_NEAR(turned.eye.z, c.eye.z, 1e-4f);
    EXPECT_GT(glm::length(turned.eye - c.eye), 1.0f);
    EXPECT_NEAR(glm::length(turned.eye - c.target), glm::length(c.eye - c.target), 1e-4f);
    expect_near(turned.up, c.up, "up");
    // Dragging up raises the eye along z.
    orbit_rotate(o, 0.0f, 50.0f);
    EXPECT_GT(camera_from_orbit(c, o).eye.z, c.eye.z + 0.1f);
}

TEST(OrbitCamera, AnUpAlongTheViewTakesAnotherAxis) {
    stone::Camera c;
    c.eye = {0.0f, 5.0f, 0.0f};
    c.target = {0.0f, 0.0f, 0.0f};
    c.up = {0.0f, 1.0f, 0.0f};  // parallel to the view
    const Orbit o = orbit_from_camera(c);
    expect_near(o.up, {0.0f, 0.0f, 1.0f}, "up");
    expect_near(camera_from_orbit(c, o).eye, c.eye, "eye");
}

TEST(OrbitCamera, PanMovesTheTargetInTheViewPlane) {
    stone::Camera c;
    c.eye = {4.0f, 0.0f, 0.0f};
    c.target = {0.0f, 0.0f, 0.0f};
    c.up = {0.0f, 0.0f, 1.0f};
    Orbit o = orbit_from_camera(c);
    orbit_pan(o, 50.0f, 0.0f, 100.0f, 500.0f);  // a drag down moves the target up (z)
    EXPECT_GT(o.target.z, 0.05f);
    EXPECT_NEAR(o.target.x, 0.0f, 1e-5f);
}

}  // namespace
}  // namespace lab
