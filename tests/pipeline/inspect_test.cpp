// The pixel inspector: its account of a pixel is the renderer's own (the final colour is the
// pixel's, for every shading model and light type) and its terms are the formulas' values.
#include "stone/pipeline/inspect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <memory>

#include "stone/model/color.h"
#include "stone/model/math.h"
#include "stone/model/mesh_shapes.h"
#include "stone/pipeline/render.h"
#include "stone/pipeline/shading.h"

namespace stone {
namespace {

constexpr int kWidth = 160, kHeight = 120;

// A lit sphere with one light of each kind (a disabled directional one first) and a specular,
// part-metallic material.
Scene lit_sphere(ShadingModel model) {
    Scene scene;
    scene.mesh = std::make_shared<Mesh>(make_uv_sphere(2000));
    scene.camera.eye = {0.0f, 0.3f, 3.0f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.shading = model;
    scene.stars.enabled = false;
    scene.lights.directional.push_back({.enabled = false});
    scene.lights.directional.push_back(
        {.direction = {1.0f, -1.0f, -1.0f}, .color = {1.0f, 0.9f, 0.8f}, .intensity = 0.7f});
    scene.lights.point.push_back({.position = {1.4f, 0.8f, 1.4f},
                                  .color = {0.2f, 0.6f, 1.0f},
                                  .radius = 3.0f,
                                  .falloff = Falloff::Quadratic,
                                  .pulse = {}});
    scene.lights.spot.push_back({.position = {-1.5f, 1.5f, 1.5f},
                                 .direction = {1.0f, -1.0f, -1.0f},
                                 .color = {1.0f, 0.3f, 0.2f},
                                 .innerAngleDegrees = 12.0f,
                                 .outerAngleDegrees = 24.0f,
                                 .range = 6.0f,
                                 .falloff = Falloff::Linear});
    scene.lights.ambient.strength = 0.1f;
    scene.materialOverride.specularIntensity = 0.6f;
    scene.materialOverride.specularPower = 24.0f;
    scene.materialOverride.metallic = 0.3f;
    scene.materialOverride.roughness = 0.4f;
    return scene;
}

RenderSettings small_settings() {
    RenderSettings s;
    s.width = kWidth;
    s.height = kHeight;
    s.threads = 2;
    return s;
}

PixelInspection inspect(Renderer& renderer, const Scene& scene, const RenderSettings& settings,
                        int x, int y, Frame& frame) {
    renderer.render(scene, settings, {.inspect = glm::ivec2(x, y)}, frame);
    return frame.inspection;
}

std::array<std::uint8_t, 3> pixel_of(const Frame& frame, int x, int y) {
    const Image8& image = frame.view(View::Color);
    const std::size_t i = 4 * (std::size_t(y) * std::size_t(image.width) + std::size_t(x));
    return {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]};
}

const ShadingModel kModels[] = {ShadingModel::Flat, ShadingModel::Gouraud, ShadingModel::Phong,
                                ShadingModel::Pbr};

TEST(Inspect, TheFinalColourIsTheRenderedPixelForEveryModelAndLight) {
    Renderer renderer;
    Frame frame;
    for (ShadingModel model : kModels) {
        const Scene scene = lit_sphere(model);
        int surfaces = 0, reached[3] = {0, 0, 0};
        for (int y = 3; y < kHeight; y += 9)
            for (int x = 5; x < kWidth; x += 11) {
                const PixelInspection p = inspect(renderer, scene, small_settings(), x, y, frame);
                ASSERT_TRUE(p.inside);
                EXPECT_EQ(p.x, x);
                EXPECT_EQ(p.y, y);
                EXPECT_EQ(p.color, pixel_of(frame, x, y));
                if (!p.surface) continue;
                ++surfaces;
                EXPECT_EQ(p.fragmentColor, p.color) << to_string(model) << " at " << x << "," << y;
                ASSERT_EQ(p.lights.size(), 3u);  // the enabled ones
                for (const LightTerms& l : p.lights)
                    if (glm::length(l.diffuse) > 1e-3f) ++reached[int(l.kind)];
            }
        EXPECT_GT(surfaces, 40) << to_string(model);
        for (int kind = 0; kind < 3; ++kind)
            EXPECT_GT(reached[kind], 0) << to_string(model) << " light kind " << kind;
    }
}

// Small triangles of many materials, alternating triangle by triangle (some textured): the pixel
// stage packs the few lanes each group has of a material with other groups' (more materials than
// it keeps packed batches for), and every pixel still gets its own fragment's colour, as the
// inspector shades it alone.
TEST(Inspect, PackedLanesOfManyMaterialsKeepEachPixelsColour) {
    auto mesh = std::make_shared<Mesh>(make_uv_sphere(20000));
    const glm::vec3 colors[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
    const auto checker = std::make_shared<const Texture>(make_checker_texture(16, 4));
    mesh->materials.clear();
    for (int k = 0; k < 6; ++k) {
        Material m;
        m.baseColor = colors[k];
        if (k % 2) m.texture = checker;
        mesh->materials.push_back(m);
    }
    mesh->groups.clear();
    for (std::uint32_t t = 0; t < std::uint32_t(mesh->triangle_count()); ++t)
        mesh->groups.push_back({t, 1, (t * 7 / 3) % 6});
    Renderer renderer;
    Frame frame;
    for (ShadingModel model : {ShadingModel::Gouraud, ShadingModel::Phong}) {
        Scene scene = lit_sphere(model);
        scene.mesh = mesh;
        int surfaces = 0;
        for (int y = 1; y < kHeight; y += 4)
            for (int x = 2; x < kWidth; x += 4) {
                const PixelInspection p = inspect(renderer, scene, small_settings(), x, y, frame);
                ASSERT_EQ(p.color, pixel_of(frame, x, y));
                if (!p.surface) continue;
                ++surfaces;
                EXPECT_EQ(p.fragmentColor, p.color) << to_string(model) << " at " << x << "," << y;
            }
        EXPECT_GT(surfaces, 300) << to_string(model);
    }
}

TEST(Inspect, PhongTermsAreTheFormulasAtThePixel) {
    Renderer renderer;
    Frame frame;
    const Scene scene = lit_sphere(ShadingModel::Phong);
    const FrameLights lights = resolve_lights(scene.lights, 0.0f);
    int checked = 0;
    for (int y = 20; y < 100; y += 7)
        for (int x = 40; x < 120; x += 7) {
            const PixelInspection p = inspect(renderer, scene, small_settings(), x, y, frame);
            if (!p.surface) continue;
            ++checked;
            EXPECT_NEAR(glm::length(p.position), 1.0f, 0.01f);  // on the sphere
            EXPECT_NEAR(glm::length(p.normal), 1.0f, 1e-5f);
            EXPECT_GT(glm::dot(p.faceNormal, p.toViewer), 0.0f);  // a front face
            EXPECT_FALSE(p.backFace);
            EXPECT_NEAR(glm::length(p.toViewer - glm::normalize(scene.camera.eye - p.position)),
                        0.0f, 1e-4f);
            ASSERT_EQ(p.lights.size(), 3u);
            const LightTerms& d = p.lights[0];
            const LightTerms& pt = p.lights[1];
            const LightTerms& sp = p.lights[2];
            EXPECT_EQ(d.kind, LightKind::Directional);
            EXPECT_EQ(d.index, 1);  // the scene's second: the first is disabled
            EXPECT_EQ(pt.kind, LightKind::Point);
            EXPECT_EQ(sp.kind, LightKind::Spot);
            EXPECT_EQ(sp.falloff, Falloff::Linear);
            EXPECT_NEAR(glm::length(d.toLight - lights.directional[0].direction * -1.0f), 0, 1e-5f);
            EXPECT_NEAR(d.attenuation, 1.0f, 0.0f);
            const float toPoint = glm::length(scene.lights.point[0].position - p.position);
            EXPECT_NEAR(pt.attenuation, distance_attenuation(toPoint, 3.0f, Falloff::Quadratic),
                        1e-4f);
            const float toSpot = glm::length(scene.lights.spot[0].position - p.position);
            EXPECT_NEAR(sp.attenuation, distance_attenuation(toSpot, 6.0f, Falloff::Linear), 1e-4f);
            EXPECT_NEAR(sp.cone,
                        spot_cone(-sp.toLight, lights.spot[0].direction, lights.spot[0].cosInner,
                                  lights.spot[0].cosOuter),
                        1e-4f);
            glm::vec3 diffuse = p.ambient, specular(0.0f);
            for (std::size_t i = 0; i < 3; ++i) {
                const LightTerms& l = p.lights[i];
                EXPECT_NEAR(l.nDotL, saturate(glm::dot(p.normal, l.toLight)), 1e-5f);
                const glm::vec3 h = glm::normalize(l.toLight + p.toViewer);
                EXPECT_NEAR(glm::length(l.half - h), 0.0f, 1e-4f);
                EXPECT_NEAR(l.nDotH, saturate(glm::dot(p.normal, h)), 1e-4f);
                EXPECT_NEAR(l.highlight, std::pow(l.nDotH, 24.0f), 1e-4f);
                const glm::vec3 radiance = i == 0   ? lights.directional[0].radiance
                                           : i == 1 ? lights.point[0].radiance
                                                    : lights.spot[0].radiance;
                const float weight = l.attenuation * l.cone;
                const glm::vec3 expected = radiance * (l.nDotL * weight);
                EXPECT_NEAR(glm::length(l.diffuse - expected), 0.0f, 1e-5f);
                const glm::vec3 highlight =
                    l.nDotL > 0 ? radiance * (weight * 0.6f * l.highlight) : glm::vec3(0.0f);
                EXPECT_NEAR(glm::length(l.specular - highlight), 0.0f, 1e-5f);
                diffuse += l.diffuse;
                specular += l.specular;
            }
            EXPECT_NEAR(glm::length(p.diffuseSum - diffuse), 0.0f, 1e-5f);
            EXPECT_NEAR(glm::length(p.diffuseClamped - saturate(diffuse)), 0.0f, 1e-5f);
            EXPECT_NEAR(glm::length(p.specularSum - specular), 0.0f, 1e-5f);
            EXPECT_NEAR(glm::length(p.value - (p.diffuseClamped * p.baseColor + p.specularSum)),
                        0.0f, 1e-5f);
        }
    EXPECT_GT(checked, 50);
}

TEST(Inspect, GouraudInterpolatesTheCornersTerms) {
    Renderer renderer;
    Frame frame;
    const Scene scene = lit_sphere(ShadingModel::Gouraud);
    int unclamped = 0;
    for (int y = 20; y < 100; y += 9)
        for (int x = 40; x < 120; x += 9) {
            const PixelInspection p = inspect(renderer, scene, small_settings(), x, y, frame);
            if (!p.surface) continue;
            // Clamping at a corner only lowers the light; where no corner can have been clamped
            // (the light well below 1), the lights' interpolated shares add up to it.
            for (int c = 0; c < 3; ++c) EXPECT_LE(p.diffuseClamped[c], p.diffuseSum[c] + 1e-4f);
            if (glm::any(glm::greaterThan(p.diffuseSum, glm::vec3(0.8f)))) continue;
            ++unclamped;
            EXPECT_NEAR(glm::length(p.diffuseSum - p.diffuseClamped), 0.0f, 1e-4f) << x << "," << y;
            glm::vec3 specular(0.0f);
            for (const LightTerms& l : p.lights) specular += l.specular;
            EXPECT_NEAR(glm::length(specular - p.specularSum), 0.0f, 1e-4f);
        }
    EXPECT_GT(unclamped, 20);
}

TEST(Inspect, PbrSumsItsLightsReflectedRadiance) {
    Renderer renderer;
    Frame frame;
    const Scene scene = lit_sphere(ShadingModel::Pbr);
    const glm::vec3 base = srgb_to_linear(scene.mesh->materials[0].baseColor);
    const glm::vec3 f0 = glm::vec3(0.04f * 0.7f) + base * 0.3f;
    const PixelInspection p = inspect(renderer, scene, small_settings(), 80, 60, frame);
    ASSERT_TRUE(p.surface);
    glm::vec3 sum = p.ambient * (base * 0.7f + f0);
    for (const LightTerms& l : p.lights) sum += l.diffuse + l.specular;
    EXPECT_NEAR(glm::length(sum - p.value), 0.0f, 1e-5f);
    EXPECT_EQ(p.fragmentColor[0], linear_to_srgb_byte(p.value.x));
    for (int c = 0; c < 3; ++c)  // display units: the byte written, before rounding
        EXPECT_NEAR(p.displayValue[c] * 255.0f, float(p.fragmentColor[c]), 0.51f);
}

TEST(Inspect, BackgroundBackFacesScaledAndSupersampledFrames) {
    Renderer renderer;
    Frame frame;
    Scene scene = lit_sphere(ShadingModel::Phong);
    const PixelInspection corner = inspect(renderer, scene, small_settings(), 0, 0, frame);
    EXPECT_TRUE(corner.inside);
    EXPECT_FALSE(corner.surface);
    EXPECT_EQ(corner.color, pixel_of(frame, 0, 0));
    EXPECT_FALSE(inspect(renderer, scene, small_settings(), kWidth, 0, frame).inside);
    EXPECT_FALSE(inspect(renderer, scene, small_settings(), -1, 5, frame).inside);

    // From inside the sphere with culling off, the faces seen are back faces.
    Scene inside = scene;
    inside.camera.eye = {0.0f, 0.0f, 0.2f};
    RenderSettings noCulling = small_settings();
    noCulling.backfaceCulling = false;
    const PixelInspection back = inspect(renderer, inside, noCulling, 80, 60, frame);
    ASSERT_TRUE(back.surface);
    EXPECT_TRUE(back.backFace);
    EXPECT_LT(glm::dot(back.faceNormal, back.toViewer), 0.0f);

    for (int variant = 0; variant < 2; ++variant) {
        RenderSettings s = small_settings();
        if (variant == 0) s.supersample = 2;
        if (variant == 1) s.renderScale = 0.5f;
        const PixelInspection p = inspect(renderer, scene, s, 81, 61, frame);
        EXPECT_TRUE(p.inside);
        EXPECT_EQ(p.x, 81);
        ASSERT_TRUE(p.surface) << variant;
        EXPECT_NEAR(glm::length(p.position), 1.0f, 0.01f);
        EXPECT_EQ(p.color, pixel_of(frame, 81, 61));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(p.fragmentColor[c], p.color[c], 12) << variant;
    }
}

}  // namespace
}  // namespace stone
