// Random triangles, coordinates drawn from the whole float range (NaN and Inf included), through
// the whole pipeline for every shading model: no crash, and every colour finite.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include "stone/pipeline/render.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    constexpr std::size_t kVertexBytes = 3 * sizeof(float);
    const std::size_t vertices = std::min<std::size_t>(size / kVertexBytes, 3 * 64) / 3 * 3;
    if (vertices == 0) return 0;
    stone::Mesh mesh;
    for (std::size_t i = 0; i < vertices; ++i) {
        float p[3];
        std::memcpy(p, data + i * kVertexBytes, kVertexBytes);
        mesh.positions.push_back({p[0], p[1], p[2]});
        // Normals and UVs as a loader would hand them over: finite and unit.
        mesh.normals.push_back({0.0f, 0.0f, 1.0f});
        mesh.uvs.push_back({std::isfinite(p[0]) ? p[0] : 0.0f, std::isfinite(p[1]) ? p[1] : 0.0f});
        mesh.indices.push_back(std::uint32_t(i));
    }
    mesh.materials.push_back(stone::Material{});
    mesh.groups.push_back({0, std::uint32_t(vertices / 3), 0});

    stone::Scene scene;
    scene.mesh = std::make_shared<const stone::Mesh>(std::move(mesh));
    scene.camera.eye = {0.0f, 0.0f, 3.0f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.stars.count = 50;
    scene.lights.directional.push_back({});
    scene.lights.point.push_back({});
    scene.lights.spot.push_back({});
    stone::RenderSettings settings;
    settings.width = 48;
    settings.height = 32;
    settings.threads = 1;
    settings.backfaceCulling = size % 2 == 0;
    stone::Renderer renderer;
    stone::Frame frame;
    const stone::Framebuffer& fb = frame.floats;
    for (stone::ShadingModel model : {stone::ShadingModel::Flat, stone::ShadingModel::Gouraud,
                                      stone::ShadingModel::Phong, stone::ShadingModel::Pbr}) {
        scene.shading = model;
        renderer.render(scene, settings, {.views = stone::kAllViews, .floats = true}, frame);
        for (std::size_t i = 0; i < fb.color.size(); ++i) {
            const glm::vec3 c = fb.color[i];
            if (std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)) continue;
            std::fprintf(stderr, "%s: pixel %zu is (%g, %g, %g)\n", stone::to_string(model), i, c.x,
                         c.y, c.z);
            __builtin_trap();
        }
    }
    return 0;
}
