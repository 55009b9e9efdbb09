// Scene helpers: camera matrices, framing, material overrides, names of the shading models.
#include "stone/model/scene.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "stone/model/error.h"
#include "stone/model/math.h"

namespace stone {

glm::mat4 view_from_world(const Camera& c) {
    const glm::vec3 forward = safe_normalize(c.target - c.eye, glm::vec3(0.0f, 0.0f, -1.0f));
    glm::vec3 up = safe_normalize(c.up, glm::vec3(0.0f, 1.0f, 0.0f));
    if (std::fabs(glm::dot(forward, up)) > 0.9999f)
        up =
            std::fabs(forward.y) < 0.9f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(0.0f, 0.0f, 1.0f);
    return glm::lookAt(c.eye, c.eye + forward, up);
}

glm::mat4 clip_from_view(const Camera& c, float aspect) {
    if (!(c.fovYDegrees > 0.0f && c.fovYDegrees < 180.0f))
        throw Error("field of view must be between 0 and 180 degrees (got " +
                    std::to_string(c.fovYDegrees) + ")");
    if (!(c.nearPlane > 0.0f) || !std::isfinite(c.nearPlane))
        throw Error("near plane must be a positive number (got " + std::to_string(c.nearPlane) +
                    ")");
    if (!(c.farPlane > c.nearPlane) || !std::isfinite(c.farPlane))
        throw Error("far plane must be beyond the near plane (got near " +
                    std::to_string(c.nearPlane) + ", far " + std::to_string(c.farPlane) + ")");
    if (!(aspect > 0.0f) || !std::isfinite(aspect)) throw Error("aspect ratio must be positive");
    return glm::perspective(glm::radians(c.fovYDegrees), aspect, c.nearPlane, c.farPlane);
}

Camera frame_bounds(const Bounds& b, float fovYDegrees, float aspect, glm::vec3 towardEye) {
    Camera c;
    c.fovYDegrees = fovYDegrees;
    const glm::vec3 center = (b.min + b.max) * 0.5f;
    const float radius = std::fmax(glm::length(b.max - b.min) * 0.5f, 1e-3f);
    // Distance at which a sphere of `radius` fits the narrower of the two fields of view.
    const float halfY = glm::radians(fovYDegrees) * 0.5f;
    const float halfX = std::atan(std::tan(halfY) * std::fmax(aspect, 1e-3f));
    const float distance = radius / std::sin(std::fmin(halfX, halfY)) * 1.05f;
    const glm::vec3 direction = glm::normalize(towardEye);
    c.target = center;
    c.eye = center + direction * distance;
    c.nearPlane = std::fmax(distance - radius * 1.5f, distance * 0.01f);
    c.farPlane = distance + radius * 4.0f;
    return c;
}

namespace {

// Where frame_mesh looks from: the side the scene's key light falls on (its brightest enabled
// directional light, else its brightest point light as seen from `center`), turned 40 degrees
// about the camera's up axis so that the light meets the visible surface from the front and one
// side (straight from behind the camera it would flatten the shape), 22 degrees above the
// horizon. Without such a light, or with it straight above or below, the three-quarter view.
glm::vec3 lit_view(const Scene& scene, glm::vec3 center) {
    const auto brightness = [](glm::vec3 color, float intensity) {
        return intensity * std::fmax(color.r, std::fmax(color.g, color.b));
    };
    const auto usable = [](glm::vec3 v) { return is_finite(v) && glm::length(v) > 1e-6f; };
    glm::vec3 toLight(0.0f);
    float best = 0.0f;
    for (const DirectionalLight& d : scene.lights.directional)
        if (d.enabled && usable(d.direction) && brightness(d.color, d.intensity) > best) {
            best = brightness(d.color, d.intensity);
            toLight = -glm::normalize(d.direction);
        }
    if (best == 0.0f)
        for (const PointLight& p : scene.lights.point)
            if (p.enabled && usable(p.position - center) &&
                brightness(p.color, p.intensity) > best) {
                best = brightness(p.color, p.intensity);
                toLight = glm::normalize(p.position - center);
            }
    const glm::vec3 up =
        usable(scene.camera.up) ? glm::normalize(scene.camera.up) : glm::vec3(0.0f, 1.0f, 0.0f);
    // No such light leaves toLight zero, and so `across`.
    const glm::vec3 across = toLight - glm::dot(toLight, up) * up;
    if (glm::length(across) < 1e-3f) return kThreeQuarterView;
    const glm::vec3 front = glm::normalize(across);
    const glm::vec3 side = glm::normalize(glm::cross(up, front));
    const float turn = glm::radians(40.0f);
    return std::cos(turn) * front + std::sin(turn) * side + 0.4f * up;
}

}  // namespace

void frame_mesh(Scene& scene, float aspect) {
    if (!scene.mesh) return;
    Bounds b = compute_bounds(*scene.mesh);
    const glm::vec3 lo = glm::vec3(scene.worldFromObject * glm::vec4(b.min, 1.0f));
    const glm::vec3 hi = glm::vec3(scene.worldFromObject * glm::vec4(b.max, 1.0f));
    b.min = glm::min(lo, hi);
    b.max = glm::max(lo, hi);
    const Camera framed =
        frame_bounds(b, scene.camera.fovYDegrees, aspect, lit_view(scene, (b.min + b.max) * 0.5f));
    scene.camera.eye = framed.eye;
    scene.camera.target = framed.target;
    scene.camera.nearPlane = framed.nearPlane;
    scene.camera.farPlane = framed.farPlane;
}

void open_mesh(Scene& scene, std::shared_ptr<const Mesh> mesh, const std::string& path,
               float aspect) {
    scene.mesh = std::move(mesh);
    scene.meshPath = path;
    scene.worldFromObject = glm::mat4(1.0f);
    scene.materialOverride = {};
    frame_mesh(scene, aspect);
}

Material apply_override(const Material& m, const MaterialOverride& o) {
    Material r = m;
    if (o.baseColor) r.baseColor = *o.baseColor;
    if (o.specularIntensity) r.specularIntensity = *o.specularIntensity;
    if (o.specularPower) r.specularPower = *o.specularPower;
    if (o.metallic) r.metallic = *o.metallic;
    if (o.roughness) r.roughness = *o.roughness;
    return r;
}

const char* to_string(Falloff falloff) {
    switch (falloff) {
        case Falloff::Linear:
            return "linear";
        case Falloff::Quadratic:
            return "quadratic";
        case Falloff::InverseSquare:
            return "inverse_square";
    }
    return "quadratic";
}

const char* to_string(ShadingModel model) {
    switch (model) {
        case ShadingModel::Flat:
            return "flat";
        case ShadingModel::Gouraud:
            return "gouraud";
        case ShadingModel::Phong:
            return "phong";
        case ShadingModel::Pbr:
            return "pbr";
    }
    return "phong";
}

std::optional<ShadingModel> parse_shading_model(const std::string& name) {
    for (ShadingModel m :
         {ShadingModel::Flat, ShadingModel::Gouraud, ShadingModel::Phong, ShadingModel::Pbr})
        if (name == to_string(m)) return m;
    return std::nullopt;
}

}  // namespace stone
