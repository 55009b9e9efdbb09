// What is drawn: a mesh, its material overrides, lights, a camera, the star field, the background.
#pragma once

#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>

#include "stone/model/lights.h"
#include "stone/model/mesh.h"

namespace stone {

enum class ShadingModel { Flat, Gouraud, Phong, Pbr };

struct Camera {
    glm::vec3 eye{0.0f, 1.5f, 4.0f};
    glm::vec3 target{0.0f, 0.5f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovYDegrees = 50.0f;  // vertical
    float nearPlane = 0.05f;
    float farPlane = 100.0f;
};

// Right-handed look-at view matrix. eye == target looks down -z; an up vector parallel to the
// view direction is replaced by another axis, so the matrix is always a rotation + translation.
glm::mat4 view_from_world(const Camera& camera);
// OpenGL-style perspective projection (clip z in [-w, w]). Throws stone::Error for a field of view
// outside (0, 180) degrees, near <= 0, far <= near or a non-finite value.
glm::mat4 clip_from_view(const Camera& camera, float aspect);

// From the target toward the eye: a three-quarter view from the front (+z), right and above.
inline constexpr glm::vec3 kThreeQuarterView{0.55f, 0.45f, 1.0f};

// A camera that looks at the bounds from `towardEye` and fits them in the frame.
Camera frame_bounds(const Bounds& bounds, float fovYDegrees, float aspect,
                    glm::vec3 towardEye = kThreeQuarterView);

// Stars at fixed pseudo-random directions, infinitely far (they turn with the camera and never
// move with it, as a sky does), drawn behind the scene where no surface is.
struct StarField {
    bool enabled = true;
    int count = 3000;
    std::uint32_t seed = 1;

    bool operator==(const StarField&) const = default;
};

// Values that replace every material's own (unset = keep the mesh's).
struct MaterialOverride {
    std::optional<glm::vec3> baseColor;
    std::optional<float> specularIntensity;
    std::optional<float> specularPower;
    std::optional<float> metallic;
    std::optional<float> roughness;
};

struct Scene {
    std::shared_ptr<const Mesh> mesh;
    std::string meshPath;  // as written in the scene file (relative to it), for saving
    glm::mat4 worldFromObject{1.0f};
    Camera camera;
    LightSet lights;
    MaterialOverride materialOverride;
    ShadingModel shading = ShadingModel::Phong;
    StarField stars;
    glm::vec3 background{0.01f, 0.01f, 0.03f};  // display value
};

Material apply_override(const Material& material, const MaterialOverride& override);

// The scene's camera moved to fit its mesh's bounds in world space (worldFromObject applied),
// looking from the side its key light falls on (the brightest directional light, else point
// light), from the front and one side of the light and above: eye, target, near and far change,
// the fov and up stay.
void frame_mesh(Scene& scene, float aspect);

// Opening a mesh into a scene, the one way the CLI and the lab do it: the mesh replaces the
// scene's at the origin (the old mesh's transform and material override go with it), keeps the
// scene's lights, and is framed (frame_mesh).
void open_mesh(Scene& scene, std::shared_ptr<const Mesh> mesh, const std::string& path,
               float aspect);

const char* to_string(ShadingModel model);
std::optional<ShadingModel> parse_shading_model(const std::string& name);

}  // namespace stone
