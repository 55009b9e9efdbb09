// Lighting formulas against values worked by hand, their singular points, energy conservation of
// the physically based BRDF, and the shading models' visible behaviour.
#include "stone/pipeline/shading.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <limits>
#include <set>

#include "pipeline/shading_packet.h"
#include "render_helpers.h"
#include "stone/model/math.h"
#include "stone/pipeline/render.h"
#include "stone/pipeline/resolve.h"

namespace stone {
namespace {

const glm::vec3 kSeedDirection(-0.577f, -0.577f, 0.577f);

TEST(Lambert, SeedDirectionalLightOnKnownNormals) {
    EXPECT_NEAR(lambert_ratio(kSeedDirection, {0, 1, 0}), 0.577f, 1e-6f);
    EXPECT_NEAR(lambert_ratio(kSeedDirection, {1, 0, 0}), 0.577f, 1e-6f);
    EXPECT_EQ(lambert_ratio(kSeedDirection, {0, 0, 1}), 0.0f);  // facing away: clamped
    EXPECT_NEAR(lambert_ratio(kSeedDirection, glm::normalize(-kSeedDirection)), 0.99945f, 1e-4f);
    EXPECT_EQ(lambert_ratio(kSeedDirection, glm::vec3(0.0f)), 0.0f);  // zero normal
}

TEST(Attenuation, PointLightInsideOnAndOutsideTheRadius) {
    EXPECT_FLOAT_EQ(distance_attenuation(0.0f, 2.0f, Falloff::Linear), 1.0f);
    EXPECT_FLOAT_EQ(distance_attenuation(1.0f, 2.0f, Falloff::Linear), 0.5f);
    EXPECT_FLOAT_EQ(distance_attenuation(1.5f, 2.0f, Falloff::Linear), 0.25f);
    EXPECT_FLOAT_EQ(distance_attenuation(1.0f, 2.0f, Falloff::Quadratic), 0.25f);
    EXPECT_FLOAT_EQ(distance_attenuation(1.5f, 2.0f, Falloff::Quadratic), 0.0625f);
    EXPECT_EQ(distance_attenuation(2.0f, 2.0f, Falloff::Quadratic), 0.0f);
    EXPECT_EQ(distance_attenuation(3.0f, 2.0f, Falloff::Linear), 0.0f);
    // Inverse square: 1/d^2 near the light, windowed to 0 at the radius.
    EXPECT_NEAR(distance_attenuation(1.0f, 100.0f, Falloff::InverseSquare), 1.0f, 1e-4f);
    EXPECT_NEAR(distance_attenuation(2.0f, 100.0f, Falloff::InverseSquare), 0.25f, 1e-4f);
    EXPECT_EQ(distance_attenuation(100.0f, 100.0f, Falloff::InverseSquare), 0.0f);
}

TEST(Attenuation, SingularRadiiAndDistances) {
    for (Falloff f : {Falloff::Linear, Falloff::Quadratic, Falloff::InverseSquare}) {
        EXPECT_EQ(distance_attenuation(0.0f, 0.0f, f), 0.0f);  // radius 0 reaches nothing
        EXPECT_EQ(distance_attenuation(1.0f, -1.0f, f), 0.0f);
        EXPECT_EQ(distance_attenuation(1.0f, NAN, f), 0.0f);
        const float atLight = distance_attenuation(0.0f, 1e-30f, f);
        EXPECT_TRUE(std::isfinite(atLight));
        EXPECT_TRUE(std::isfinite(distance_attenuation(0.0f, 1e30f, f)));
    }
    // A surface on the light: distance clamped to 0.01, so 1 / 0.01^2.
    EXPECT_FLOAT_EQ(distance_attenuation(0.0f, 1.0f, Falloff::InverseSquare), 1e4f);
}

float cone_at(float degreesOffAxis, float inner, float outer) {
    const float a = glm::radians(degreesOffAxis);
    return spot_cone({std::sin(a), -std::cos(a), 0.0f}, {0, -1, 0}, std::cos(glm::radians(inner)),
                     std::cos(glm::radians(outer)));
}

TEST(SpotCone, InsideOnAndOutside) {
    EXPECT_FLOAT_EQ(cone_at(0.0f, 20.0f, 30.0f), 1.0f);
    EXPECT_FLOAT_EQ(cone_at(19.0f, 20.0f, 30.0f), 1.0f);
    // Halfway in cosine between the cone edges.
    const float cosMid = 0.5f * (std::cos(glm::radians(20.0f)) + std::cos(glm::radians(30.0f)));
    EXPECT_NEAR(cone_at(glm::degrees(std::acos(cosMid)), 20.0f, 30.0f), 0.5f, 1e-3f);
    EXPECT_NEAR(cone_at(30.0f, 20.0f, 30.0f), 0.0f, 1e-5f);
    EXPECT_EQ(cone_at(35.0f, 20.0f, 30.0f), 0.0f);
    // Equal angles: a hard cut.
    EXPECT_EQ(cone_at(24.9f, 25.0f, 25.0f), 1.0f);
    EXPECT_EQ(cone_at(25.1f, 25.0f, 25.0f), 0.0f);
    // Zero-angle cone: only the axis itself is lit.
    EXPECT_EQ(cone_at(0.0f, 0.0f, 0.0f), 1.0f);
    EXPECT_EQ(cone_at(1.0f, 0.0f, 0.0f), 0.0f);
}

TEST(BlinnPhong, HalfVectorHighlight) {
    const glm::vec3 n(0, 1, 0);
    // Light from straight above, viewer straight above: H = N.
    EXPECT_FLOAT_EQ(blinn_phong_specular(n, {0, -1, 0}, {0, 1, 0}, 32.0f), 1.0f);
    // Light at 45 degrees, viewer at 45 degrees on the other side: H = N again.
    const glm::vec3 l = glm::normalize(glm::vec3(1, -1, 0));
    const glm::vec3 v = glm::normalize(glm::vec3(1, 1, 0));
    EXPECT_NEAR(blinn_phong_specular(n, l, v, 10.0f), 1.0f, 1e-5f);
    // Viewer straight above, light at 45 degrees: N.H = cos(22.5 deg).
    EXPECT_NEAR(blinn_phong_specular(n, l, {0, 1, 0}, 4.0f),
                std::pow(std::cos(glm::radians(22.5f)), 4.0f), 1e-5f);
}

TEST(BlinnPhong, SingularPowersAndOppositeLight) {
    const glm::vec3 n(0, 1, 0);
    const glm::vec3 l = glm::normalize(glm::vec3(1, -1, 0));
    EXPECT_EQ(blinn_phong_specular(n, l, {0, 1, 0}, 0.0f), 1.0f);
    EXPECT_EQ(blinn_phong_specular(n, l, {0, 1, 0}, 1e6f), 0.0f);
    EXPECT_EQ(blinn_phong_specular(n, {0, -1, 0}, {0, 1, 0}, 1e6f), 1.0f);
    // An infinite power is the largest (1e30): none off the normal, all on it; NaN is none.
    const float inf = std::numeric_limits<float>::infinity();
    EXPECT_EQ(blinn_phong_specular(n, l, {0, 1, 0}, inf), 0.0f);
    EXPECT_EQ(blinn_phong_specular(n, {0, -1, 0}, {0, 1, 0}, inf), 1.0f);
    EXPECT_EQ(blinn_phong_specular(n, l, {0, 1, 0}, std::numeric_limits<float>::quiet_NaN()), 1.0f);
    // Light travelling straight at the viewer: -L + V = 0, H falls back to N.
    const float opposite = blinn_phong_specular(n, {0, 1, 0}, {0, 1, 0}, 8.0f);
    EXPECT_TRUE(std::isfinite(opposite));
}

// ---- Physically based: energy and singular points ---------------------------------------------

// Directional albedo of the specular lobe for F = 1 (the worst case), by GGX importance sampling
// of the half vector over a stratified 128x128 grid.
double specular_albedo(float roughness, float NoV) {
    const float alpha = roughness * roughness;
    const glm::vec3 n(0, 0, 1);
    const glm::vec3 v(std::sqrt(1.0f - NoV * NoV), 0.0f, NoV);
    double sum = 0.0;
    const int k = 128;
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
            const double u1 = (i + 0.5) / k, u2 = (j + 0.5) / k;
            // GGX half-vector sampling (Walter et al. 2007, eq. 35-36).
            const double cosTheta =
                std::sqrt((1.0 - u1) / (1.0 + (double(alpha) * alpha - 1.0) * u1));
            const double sinTheta = std::sqrt(1.0 - cosTheta * cosTheta);
            const double phi = 2.0 * M_PI * u2;
            const glm::vec3 h(float(sinTheta * std::cos(phi)), float(sinTheta * std::sin(phi)),
                              float(cosTheta));
            const glm::vec3 l = 2.0f * glm::dot(v, h) * h - v;
            const float NoL = glm::dot(n, l);
            if (NoL <= 0.0f) continue;
            const float VoH = glm::dot(v, h);
            const float NoH = h.z;
            // f * NoL / pdf(l) with pdf(l) = D NoH / (4 VoH): D cancels.
            sum += 4.0 * V_SmithGGXCorrelated(NoV, NoL, alpha) * NoL * VoH / NoH;
        }
    return sum / (k * k);
}

TEST(Pbr, DirectionalAlbedoNeverExceedsOne) {
    for (float roughness : {0.05f, 0.1f, 0.25f, 0.5f, 0.75f, 1.0f})
        for (float NoV : {0.05f, 0.2f, 0.5f, 0.8f, 1.0f}) {
            const double albedo = specular_albedo(roughness, NoV);
            EXPECT_LE(albedo, 1.0 + 5e-3) << "roughness " << roughness << " NoV " << NoV;
            EXPECT_GT(albedo, 0.3) << "roughness " << roughness << " NoV " << NoV;
        }
}

TEST(Pbr, TermsAtSingularPoints) {
    EXPECT_TRUE(std::isfinite(D_GGX(1.0f, 0.0f)));  // roughness 0
    EXPECT_TRUE(std::isfinite(D_GGX(0.0f, 0.0f)));
    EXPECT_TRUE(std::isfinite(V_SmithGGXCorrelated(0.0f, 0.0f, 0.0f)));  // grazing both ways
    EXPECT_TRUE(std::isfinite(V_SmithGGXCorrelated(0.0f, 1.0f, 1.0f)));
    EXPECT_EQ(F_Schlick(glm::vec3(0.04f), 1.0f), glm::vec3(0.04f));
    EXPECT_EQ(F_Schlick(glm::vec3(0.04f), 0.0f), glm::vec3(1.0f));
    // GGX normalisation: integral of D (N.H) over the hemisphere is 1 (checked for alpha = 0.5).
    double integral = 0.0;
    const int steps = 20000;
    for (int i = 0; i < steps; ++i) {
        const double theta = (i + 0.5) / steps * M_PI / 2.0;
        integral += D_GGX(float(std::cos(theta)), 0.5f) * std::cos(theta) * std::sin(theta) *
                    (M_PI / 2.0 / steps) * 2.0 * M_PI;
    }
    EXPECT_NEAR(integral, 1.0, 1e-3);
}

// Every model on a grid of extreme inputs: finite, and Blinn-Phong diffuse within [0, 1].
TEST(Shading, ExtremeInputsStayFiniteAndInRange) {
    const float radii[] = {0.0f, 1e-30f, 1e30f};
    const float powers[] = {0.0f, 1.0f, 1e6f};
    const float roughnesses[] = {0.0f, 1e-4f, 0.045f, 1.0f};
    const glm::vec3 normals[] = {{0, 1, 0}, glm::normalize(glm::vec3(1, 1e-7f, 0)), {1, 0, 0}};
    const glm::vec3 cameras[] = {{0, 5, 0}, {0, 0, 0}, {5, 1e-7f, 0}, {0, -5, 0}};
    int evaluated = 0;
    for (float radius : radii)
        for (float power : powers)
            for (float roughness : roughnesses)
                for (const glm::vec3& n : normals)
                    for (const glm::vec3& cam : cameras) {
                        LightSet set;
                        set.directional.push_back({true, {0, -1, 0}, {1, 1, 1}, 1.0f});
                        set.directional.push_back({true, {0, 0, 0}, {1, 1, 1}, 1.0f});  // zero dir
                        set.point.push_back(
                            {true, {0, 0, 0}, {1, 1, 1}, 1.0f, radius, Falloff::Quadratic, {}});
                        set.point.push_back(
                            {true, {0, 1, 0}, {1, 1, 1}, 1.0f, radius, Falloff::InverseSquare, {}});
                        set.spot.push_back({true,
                                            {0, 1, 0},
                                            {0, -1, 0},
                                            {1, 1, 1},
                                            1.0f,
                                            0.0f,
                                            0.0f,
                                            radius,
                                            Falloff::Linear});
                        set.spot.push_back({true,
                                            {0, 0, 0},
                                            {0, 0, 0},
                                            {1, 1, 1},
                                            1.0f,
                                            30.0f,
                                            30.0f,
                                            radius,
                                            Falloff::Quadratic});
                        const FrameLights lights = resolve_lights(set, 0.0f);
                        const SurfaceSample s{{0, 0, 0}, n,    {1, 1, 1}, 1.0f,
                                              power,     1.0f, roughness};
                        const LightSample bp = shade_blinn_phong(lights, s, cam);
                        glm::vec3 irradiance;
                        const glm::vec3 pbr = shade_pbr(lights, s, cam, &irradiance);
                        for (int c = 0; c < 3; ++c) {
                            ASSERT_GE(bp.diffuse[c], 0.0f);
                            ASSERT_LE(bp.diffuse[c], 1.0f);
                            ASSERT_TRUE(std::isfinite(bp.specular[c]) && bp.specular[c] >= 0.0f);
                            ASSERT_TRUE(std::isfinite(pbr[c]) && pbr[c] >= 0.0f)
                                << "radius " << radius << " roughness " << roughness;
                            ASSERT_TRUE(std::isfinite(irradiance[c]));
                        }
                        ++evaluated;
                    }
    EXPECT_EQ(evaluated, 3 * 3 * 4 * 3 * 4);
}

TEST(Lights, PulsingRadius) {
    PointLight l;
    l.pulse = {true, 1.0f, 3.0f, 4.0f};
    EXPECT_FLOAT_EQ(point_radius_at(l, 0.0f), 1.0f);
    EXPECT_FLOAT_EQ(point_radius_at(l, 2.0f), 3.0f);
    EXPECT_NEAR(point_radius_at(l, 1.0f), 2.0f, 1e-5f);
    EXPECT_NEAR(point_radius_at(l, 4.0f), 1.0f, 1e-5f);
    l.pulse.periodSeconds = 0.0f;
    EXPECT_EQ(point_radius_at(l, 1.0f), 1.0f);
    l.pulse.enabled = false;
    EXPECT_EQ(point_radius_at(l, 1.0f), l.radius);
}

// ---- Shading models, end to end ----------------------------------------------------------------

// A 4x4-unit quad on y = 0 made of just two triangles, seen from above.
Scene quad_scene(ShadingModel model) {
    auto m = std::make_shared<Mesh>();
    m->positions = {{-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, {-2, 0, -2}};
    m->normals.assign(4, {0, 1, 0});
    m->uvs.assign(4, {0, 0});
    m->indices = {0, 1, 2, 0, 2, 3};
    Material mat;
    mat.specularIntensity = 0.0f;
    m->materials.push_back(mat);
    m->groups.push_back({0, 2, 0});
    Scene s;
    s.mesh = m;
    s.shading = model;
    s.stars.enabled = false;
    s.camera.eye = {0, 5, 0.001f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 50.0f;
    s.lights.ambient.strength = 0.0f;
    // A point light just above (0.5, 0, 0.5), radius reaching far less than the corners.
    s.lights.point.push_back(
        {true, {0.5f, 0.3f, 0.5f}, {1, 1, 1}, 1.0f, 1.5f, Falloff::Quadratic, {}});
    return s;
}

TEST(ShadingModels, PhongPeaksUnderThePointLightGouraudDoesNot) {
    RenderSettings settings{.width = 101, .height = 101};
    Renderer renderer;
    const Framebuffer phong =
        test::render_floats(renderer, quad_scene(ShadingModel::Phong), settings);
    const Framebuffer gouraud =
        test::render_floats(renderer, quad_scene(ShadingModel::Gouraud), settings);
    auto brightest = [](const Framebuffer& fb) {
        std::size_t best = 0;
        for (std::size_t i = 0; i < fb.color.size(); ++i)
            if (fb.color[i].x > fb.color[best].x) best = i;
        return best;
    };
    // Where the light's foot (0.5, 0, 0.5) projects: camera looks down -y with up = +y
    // replaced, so find it by projecting.
    const Scene s = quad_scene(ShadingModel::Phong);
    const glm::mat4 clip = clip_from_view(s.camera, 1.0f) * view_from_world(s.camera);
    const glm::vec4 c = clip * glm::vec4(0.5f, 0.0f, 0.5f, 1.0f);
    const float px = (c.x / c.w * 0.5f + 0.5f) * 101.0f, py = (0.5f - c.y / c.w * 0.5f) * 101.0f;
    const std::size_t p = brightest(phong);
    EXPECT_NEAR(float(p % 101) + 0.5f, px, 1.5f);
    EXPECT_NEAR(float(p / 101) + 0.5f, py, 1.5f);
    EXPECT_GT(phong.color[p].x, 0.5f);
    // Gouraud lights only the corners, all beyond the radius: no highlight between them.
    const std::size_t under = std::size_t(py) * 101 + std::size_t(px);
    EXPECT_LT(gouraud.color[under].x, 0.05f);
    EXPECT_GT(phong.color[under].x, 10.0f * gouraud.color[under].x + 0.3f);
}

TEST(ShadingModels, FlatShowsOneColourPerFaceUnderADirectionalLight) {
    // A bumpy strip of 40 triangles with smooth normals.
    auto m = std::make_shared<Mesh>();
    for (int i = 0; i <= 20; ++i) {
        const float x = -2.0f + 0.2f * i, y = 0.3f * std::sin(float(i));
        m->positions.push_back({x, y, -1});
        m->positions.push_back({x, y, 1});
        const glm::vec3 n = glm::normalize(glm::vec3(-0.3f * std::cos(float(i)), 1.0f, 0.0f));
        m->normals.push_back(n);
        m->normals.push_back(n);
        m->uvs.push_back({0, 0});
        m->uvs.push_back({0, 0});
    }
    for (std::uint32_t i = 0; i < 20; ++i) {
        const std::uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
        m->indices.insert(m->indices.end(), {a, b, d, a, d, c});
    }
    m->materials.push_back(Material{});
    m->groups.push_back({0, 40, 0});
    auto distinct = [&](ShadingModel model) {
        Scene s;
        s.mesh = m;
        s.shading = model;
        s.stars.enabled = false;
        s.camera.eye = {0, 4, 0.5f};
        s.camera.target = {0, 0, 0};
        s.lights.directional.push_back({true, {-0.577f, -0.577f, 0.577f}, {1, 1, 1}, 1.0f});
        Renderer renderer;
        const Image8 image =
            test::render_color(renderer, s, RenderSettings{.width = 200, .height = 120});
        std::set<std::uint32_t> colours;
        for (std::size_t i = 0; i < image.rgba.size(); i += 4)
            colours.insert(image.rgba[i] << 16 | image.rgba[i + 1] << 8 | image.rgba[i + 2]);
        return colours.size();
    };
    EXPECT_LE(distinct(ShadingModel::Flat), 41u);   // 40 faces + background
    EXPECT_GT(distinct(ShadingModel::Phong), 90u);  // smooth normals: gradients within faces
}

}  // namespace
}  // namespace stone

namespace stone {
namespace {

// pow01 replaces std::pow in the specular terms so they vectorise; it must stay as accurate as
// the float input allows.
TEST(Pow01, MatchesDoublePrecisionPowAcrossTheShadingRange) {
    EXPECT_EQ(pow01(0.0f, 5.0f), 0.0f);
    EXPECT_EQ(pow01(1.0f, 1e6f), 1.0f);
    EXPECT_EQ(pow01(1.0f, 1e30f), 1.0f);
    EXPECT_EQ(pow01(0.5f, 1e6f), 0.0f);
    EXPECT_EQ(pow01(-3.0f, 2.0f), 0.0f);  // clamped into [0, 1]
    EXPECT_EQ(pow01(7.0f, 2.0f), 1.0f);
    double worst = 0.0;
    for (float x : {1e-38f, 1e-20f, 1e-6f, 0.01f, 0.1f, 0.3f, 0.5f, 0.7071f, 0.9f, 0.99f, 0.999f,
                    0.99999f, 0.9999999f})
        for (float y : {0.01f, 0.5f, 1.0f, 2.0f, 8.0f, 32.0f, 128.0f, 1000.0f, 1e5f, 1e6f}) {
            const double exact = std::pow(double(x), double(y));
            const double t = std::abs(double(y) * std::log2(double(x)));
            if (exact < 1e-30) {
                EXPECT_LT(pow01(x, y), 1e-29f) << x << "^" << y;
                continue;
            }
            const double relative = std::abs(double(pow01(x, y)) - exact) / exact;
            worst = std::max(worst, relative / (1.0 + t));
            EXPECT_LT(relative, 1e-6 * (1.0 + t)) << x << "^" << y;
        }
    RecordProperty("worst_relative_error_per_unit_exponent", std::to_string(worst));
}

// Whole specular powers go by squaring in double: the exact power rounded once to float.
TEST(Pow01, WholePowersBySquaringAreTheExactPowerRoundedOnce) {
    const float xs[] = {0.0f, 1e-30f, 1e-6f,  0.01f,    0.1f,       0.3f, 0.5f,  0.7071f,
                        0.9f, 0.99f,  0.999f, 0.99999f, 0.9999999f, 1.0f, -2.0f, 3.0f};
    for (unsigned n : {1u, 2u, 3u, 5u, 8u, 31u, 40u, 127u, 1000u, 1024u}) {
        Lanes x{};
        for (float v : xs) {
            for (int i = 0; i < kLanes; ++i) x[i] = v * (1.0f - 0.01f * float(i));
            const Lanes got = pow01_whole(x, n);
            for (int i = 0; i < kLanes; ++i) {
                const double c = std::clamp(double(x[i]), 0.0, 1.0);
                const float exact = float(std::pow(c, double(n)));
                EXPECT_NEAR(got[i], exact, std::abs(exact) * 1.2e-7f) << x[i] << "^" << n;
            }
        }
    }
}

// Every lane of a packet gives what a one-lane evaluation of the same point gives.
TEST(ShadingPackets, EachLaneMatchesTheScalarModel) {
    LightSet set;
    set.directional.push_back({true, {-0.577f, -0.577f, 0.577f}, {0.75f, 0.75f, 0.94f}, 1.0f});
    set.point.push_back({true, {-1.0f, 0.5f, 1.0f}, {1, 1, 0}, 1.0f, 1.6f, Falloff::Quadratic, {}});
    set.spot.push_back(
        {true, {0, 2, 0}, {0, -1, 0}, {1, 1, 1}, 1.0f, 20.0f, 30.0f, 5.0f, Falloff::InverseSquare});
    const FrameLights lights = resolve_lights(set, 0.0f);
    const glm::vec3 camera(3.2f, 1.5f, 1.2f);
    SurfacePacket p;
    for (int i = 0; i < kLanes; ++i) {
        const glm::vec3 n = safe_normalize({std::sin(float(i)), 1.0f, std::cos(float(i) * 0.7f)});
        p.position.x[i] = -1.0f + 0.3f * i;
        p.position.y[i] = 0.1f * i;
        p.position.z[i] = 0.5f - 0.2f * i;
        p.normal.x[i] = n.x;
        p.normal.y[i] = n.y;
        p.normal.z[i] = n.z;
        p.baseColor.x[i] = 0.2f + 0.1f * i;
        p.baseColor.y[i] = 0.5f;
        p.baseColor.z[i] = 0.9f - 0.1f * i;
        p.metallic[i] = 0.1f * float(i);  // per lane, as a metallic-roughness texture gives
        p.roughness[i] = 0.9f - 0.1f * float(i);
    }
    p.specularIntensity = 0.7f;
    const float power = 24.0f;
    p.highlight = Highlight(power, false);
    Vec3Packet diffuse, specular, color, irradiance;
    shade_blinn_phong_packet(lights, p, camera, diffuse, specular);
    shade_pbr_packet(lights, p, camera, color, irradiance);
    for (int i = 0; i < kLanes; ++i) {
        const SurfaceSample s{{p.position.x[i], p.position.y[i], p.position.z[i]},
                              {p.normal.x[i], p.normal.y[i], p.normal.z[i]},
                              {p.baseColor.x[i], p.baseColor.y[i], p.baseColor.z[i]},
                              p.specularIntensity,
                              power,
                              p.metallic[i],
                              p.roughness[i]};
        const LightSample bp = shade_blinn_phong(lights, s, camera);
        glm::vec3 arriving;
        const glm::vec3 pbr = shade_pbr(lights, s, camera, &arriving);
        EXPECT_EQ(bp.diffuse, glm::vec3(diffuse.x[i], diffuse.y[i], diffuse.z[i])) << i;
        EXPECT_EQ(bp.specular, glm::vec3(specular.x[i], specular.y[i], specular.z[i])) << i;
        EXPECT_EQ(pbr, glm::vec3(color.x[i], color.y[i], color.z[i])) << i;
        EXPECT_EQ(arriving, glm::vec3(irradiance.x[i], irradiance.y[i], irradiance.z[i])) << i;
    }
}

// bits_of reads back every mask lanes_of makes, whichever lanes are set.
TEST(ShadingPackets, LaneMasksAndTheirBitsRoundTrip) {
    for (std::uint32_t bits = 0; bits < (1u << kLanes); ++bits) {
        const LaneInts mask = lanes_of(bits);
        EXPECT_EQ(bits_of(mask), bits) << bits;
        for (int i = 0; i < kLanes; ++i) EXPECT_EQ(mask[i] != 0, ((bits >> i) & 1u) != 0) << bits;
    }
    LaneInts ids{};  // a comparison's mask, as the pixel stage takes it
    ids[2] = 7;
    ids[5] = 3;
    EXPECT_EQ(bits_of(ids != 0), (1u << 2) | (1u << 5));
}

}  // namespace
}  // namespace stone
