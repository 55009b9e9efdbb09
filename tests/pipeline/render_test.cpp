// Whole-pipeline tests through the public Renderer.
#include "stone/pipeline/render.h"

#include <gtest/gtest.h>

#include <cstring>

#include <cmath>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <random>
#include <set>

#include "render_helpers.h"
#include "stone/assets/scene_io.h"
#include "stone/measure/image_metrics.h"
#include "stone/measure/reference_render.h"
#include "stone/model/color.h"
#include "stone/model/error.h"
#include "stone/model/math.h"
#include "stone/model/mesh_shapes.h"
#include "stone/pipeline/resolve.h"
#include "stone/pipeline/star_field.h"

namespace stone {
namespace {

// A ground quad y = 0, x in [-2, 2], z in [-1, -30], uv = (x, z).
std::shared_ptr<Mesh> ground_quad() {
    auto m = std::make_shared<Mesh>();
    m->positions = {{-2, 0, -1}, {2, 0, -1}, {2, 0, -30}, {-2, 0, -30}};
    m->normals.assign(4, {0, 1, 0});
    for (const glm::vec3& p : m->positions) m->uvs.push_back({p.x, p.z});
    m->indices = {0, 1, 2, 0, 2, 3};
    m->materials.push_back(Material{});
    m->groups.push_back({0, 2, 0});
    return m;
}

// Largest |uv - exact| over covered pixels, exact from a double-precision ray cast through each
// pixel centre onto the plane.
double max_uv_error(bool perspectiveCorrect, double nearPlane = 0.1, double farPlane = 100.0,
                    int minPixels = 4000) {
    Scene scene;
    scene.mesh = ground_quad();
    scene.camera.eye = {0.0f, 1.0f, 0.0f};
    scene.camera.target = {0.0f, 0.0f, -6.0f};
    scene.camera.fovYDegrees = 60.0f;
    scene.camera.nearPlane = float(nearPlane);
    scene.camera.farPlane = float(farPlane);
    scene.stars.enabled = false;
    RenderSettings settings{.width = 160, .height = 120, .perspectiveCorrect = perspectiveCorrect};
    Renderer renderer;
    const Framebuffer fb = test::render_floats(renderer, scene, settings, view_bit(View::Uv));

    const glm::dmat4 view =
        glm::lookAt(glm::dvec3(0, 1, 0), glm::dvec3(0, 0, -6), glm::dvec3(0, 1, 0));
    const glm::dmat4 proj = glm::perspective(glm::radians(60.0), 160.0 / 120.0,
                                             double(float(nearPlane)), double(float(farPlane)));
    const glm::dmat4 inv = glm::inverse(proj * view);
    double worst = 0.0;
    int pixels = 0;
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            const std::size_t i = std::size_t(y) * fb.width + x;
            if (fb.depth[i] >= 1.0f) continue;
            const double nx = (x + 0.5) / fb.width * 2.0 - 1.0,
                         ny = 1.0 - (y + 0.5) / fb.height * 2.0;
            glm::dvec4 a = inv * glm::dvec4(nx, ny, -1.0, 1.0),
                       b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
            const glm::dvec3 p0 = glm::dvec3(a) / a.w, p1 = glm::dvec3(b) / b.w;
            const double t = p0.y / (p0.y - p1.y);
            const glm::dvec3 hit = p0 + (p1 - p0) * t;
            // Only where the exact hit lies well inside the quad (edge pixels can round either
            // way).
            if (std::fabs(hit.x) > 1.9 || hit.z > -1.1 || hit.z < -29.0) continue;
            worst = std::fmax(worst, std::fabs(fb.uv[i].x - hit.x));
            worst = std::fmax(worst, std::fabs(fb.uv[i].y - hit.z));
            ++pixels;
        }
    EXPECT_GT(pixels, minPixels);
    return worst;
}

TEST(Render, PerspectiveCorrectInterpolationMatchesDoublePrecision) {
    const double correct = max_uv_error(true);
    const double affine = max_uv_error(false);
    // uv spans ~30 units; float interpolation keeps well under a thousandth of a unit per unit.
    EXPECT_LT(correct, 0.02);
    EXPECT_GT(affine, 1.0);  // affine interpolation is visibly wrong on this plane
}

// The same plane with the near/far ratio from 10 to 1e4 (the far plane beyond the quad): the
// interpolation error against double precision stays bounded, and is recorded.
TEST(Render, InterpolationErrorStaysBoundedForEveryNearFarRatio) {
    for (double ratio : {10.0, 100.0, 1e3, 1e4}) {
        const double nearPlane = 40.0 / ratio;  // far = 40, past the quad's far end at z = -30
        const double error = max_uv_error(true, nearPlane, 40.0, 1000);  // near 4 clips a part
        EXPECT_LT(error, 0.02) << ratio;
        RecordProperty("max_uv_error_ratio_" + std::to_string(int(ratio)), std::to_string(error));
    }
}

// A small triangle ten thousand units from the origin: world positions interpolated in float
// stay within float's own resolution there (1e4 * 2^-23 ~ 0.001) of the exact values.
TEST(Render, SmallTriangleFarFromTheOriginInterpolatesToFloatResolution) {
    Scene scene;
    auto m = std::make_shared<Mesh>();
    const glm::vec3 o(1e4f, 0.0f, -1e4f);
    m->positions = {o + glm::vec3(-0.5f, -0.5f, 0), o + glm::vec3(0.5f, -0.5f, 0),
                    o + glm::vec3(0.0f, 0.5f, 0)};
    m->normals.assign(3, {0, 0, 1});
    m->uvs.assign(3, {0, 0});
    m->indices = {0, 1, 2};
    m->materials.push_back(Material{});
    m->groups.push_back({0, 1, 0});
    scene.mesh = m;
    scene.camera.eye = o + glm::vec3(0, 0, 2);
    scene.camera.target = o;
    scene.camera.nearPlane = 0.5f;
    scene.camera.farPlane = 10.0f;
    scene.stars.enabled = false;
    // Shade with the lighting view off and read back the world position through a point light at
    // the triangle: the reference renderer is the double-precision yardstick.
    scene.lights.point.push_back(
        {true, o + glm::vec3(0.1f, 0.0f, 0.3f), {1, 1, 1}, 1.0f, 1.0f, Falloff::Linear, {}});
    scene.lights.ambient.strength = 0.0f;
    const RenderSettings settings{.width = 96, .height = 96};
    Renderer renderer;
    const Image8 fast = test::render_color(renderer, scene, settings);
    const Image8 exact = render_reference(scene, settings, 1);
    const ImageError e = compare_images(exact, fast);
    EXPECT_GT(e.psnrDb, 40.0);
    EXPECT_LE(e.maxAbsError, 8.0 / 255.0);
    RecordProperty("psnr_db", std::to_string(e.psnrDb));
}

// Depth resolution: window depth z(d) = f / (f - n) (1 - n / d) is stored as a float, so two
// surfaces at view distances d and d + delta separate when z changes by one float step there:
// delta ~ 2^-24 (f - n) d^2 / (f n). Two screen-filling quads, the far one drawn first: the
// smallest delta (in powers of two of that estimate) at which the near one wins every pixel is
// within a factor 8 of it at each distance (measured: 2x at d = 1, 4x at 10 and 100, the
// float interpolation of z costing a step or two). Standard depth only; reversed-Z is not
// offered.
TEST(Render, SmallestSeparableDepthMatchesTheAnalyticStep) {
    const double n = 0.1, f = 1000.0;
    for (double d : {1.0, 10.0, 100.0}) {
        const double analytic = std::ldexp(1.0, -24) * (f - n) * d * d / (f * n);
        double smallest = 0.0;
        for (int e = -4; e <= 4 && smallest == 0.0; ++e) {
            const double delta = std::ldexp(analytic, e);
            auto m = std::make_shared<Mesh>();
            const float s = float(d);  // half size: fills the 90-degree view at distance d
            for (float z : {float(-(d + delta)), float(-d)})
                for (glm::vec2 c :
                     {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
                    m->positions.push_back({c.x * s * 2.0f, c.y * s * 2.0f, z});
            m->normals.assign(8, {0, 0, 1});
            m->uvs.assign(8, {0, 0});
            m->indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
            Material far, near;
            far.baseColor = {0, 1, 0};
            near.baseColor = {1, 0, 0};
            m->materials = {far, near};
            m->groups = {{0, 2, 0}, {2, 2, 1}};
            Scene scene;
            scene.mesh = m;
            scene.camera.eye = {0, 0, 0};
            scene.camera.target = {0, 0, -1};
            scene.camera.fovYDegrees = 90.0f;
            scene.camera.nearPlane = float(n);
            scene.camera.farPlane = float(f);
            scene.stars.enabled = false;
            scene.lights.ambient = {{1, 1, 1}, 1.0f};
            Renderer renderer;
            const Framebuffer fb =
                test::render_floats(renderer, scene, RenderSettings{.width = 64, .height = 64});
            bool nearEverywhere = true;
            for (const glm::vec3& c : fb.color) nearEverywhere &= c.x > 0.5f && c.y < 0.5f;
            if (nearEverywhere) smallest = delta;
        }
        ASSERT_GT(smallest, 0.0) << d;
        EXPECT_LE(smallest, 8.0 * analytic) << d;
        EXPECT_GE(smallest, analytic / 4.0) << d;
        RecordProperty("separable_at_" + std::to_string(int(d)),
                       std::to_string(smallest) + " (analytic " + std::to_string(analytic) + ")");
    }
}

Scene builtin() {
    LoadedScene s = load_scene(builtin_scene_path());
    return s.scene;
}

// glTF's metallic-roughness texture scales the factors per pixel: green roughness, blue metallic,
// as data (byte / 255, not sRGB-decoded). A constant texture draws exactly what the factors it
// scales to draw, in the renderer and the reference; with textures off the factors alone.
TEST(Render, MetallicRoughnessTextureScalesTheFactorsPerPixel) {
    Scene scene = builtin();
    scene.mesh = std::make_shared<const Mesh>(make_uv_sphere(4000));
    scene.camera.eye = {0.0f, 0.0f, 3.0f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.stars.enabled = false;
    scene.shading = ShadingModel::Pbr;
    Mesh textured = *scene.mesh;
    textured.materials[0].metallic = 1.0f;
    textured.materials[0].roughness = 1.0f;
    // Red is neither (a texture read the wrong way round would pick it up).
    textured.materials[0].metallicRoughnessTexture = std::make_shared<const Texture>(make_texture(
        2, 2, std::vector<glm::vec3>(4, glm::vec3(0.0f, 64.0f / 255.0f, 200.0f / 255.0f))));
    Mesh factors = *scene.mesh;
    factors.materials[0].metallic = 200.0f / 255.0f;
    factors.materials[0].roughness = 64.0f / 255.0f;
    Mesh plain = *scene.mesh;
    plain.materials[0].metallic = 1.0f;
    plain.materials[0].roughness = 1.0f;
    Scene a = scene, b = scene, c = scene;
    a.mesh = std::make_shared<const Mesh>(textured);
    b.mesh = std::make_shared<const Mesh>(factors);
    c.mesh = std::make_shared<const Mesh>(plain);
    RenderSettings s{.width = 200, .height = 150};
    s.filter = TextureFilter::Nearest;
    Renderer renderer;
    const Image8 withTexture = test::render_color(renderer, a, s);
    EXPECT_EQ(withTexture.rgba, test::render_color(renderer, b, s).rgba);
    EXPECT_NE(withTexture.rgba, test::render_color(renderer, c, s).rgba);
    EXPECT_EQ(render_reference(a, s).rgba, render_reference(b, s).rgba);
    s.textures = false;
    EXPECT_EQ(test::render_color(renderer, a, s).rgba, test::render_color(renderer, c, s).rgba);
}

// The built-in scene is one setup chunk, which each thread of a pool sets up in its own copy
// and draws its tiles from: the images and counts are those of one thread.
TEST(Render, SameImageForAnyThreadCount) {
    const Scene scene = builtin();
    std::vector<std::uint8_t> reference;
    RenderStats first;
    for (int threads : {1, 2, 7}) {
        Renderer renderer;
        Frame frame;
        const RenderSettings settings{.width = 320, .height = 180, .threads = threads};
        const RenderStats stats = renderer.render(scene, settings, {.views = kAllViews}, frame);
        std::vector<std::uint8_t> bytes;
        for (const Image8& image : frame.views)
            bytes.insert(bytes.end(), image.rgba.begin(), image.rgba.end());
        if (reference.empty()) {
            reference = bytes;
            first = stats;
            continue;
        }
        EXPECT_EQ(bytes, reference) << threads << " threads";
        EXPECT_EQ(stats.trianglesCulled, first.trianglesCulled) << threads << " threads";
        EXPECT_EQ(stats.trianglesClipped, first.trianglesClipped) << threads << " threads";
        EXPECT_EQ(stats.trianglesDropped, first.trianglesDropped) << threads << " threads";
        EXPECT_EQ(stats.trianglesDrawn, first.trianglesDrawn) << threads << " threads";
        EXPECT_EQ(stats.pixelsShaded, first.pixelsShaded) << threads << " threads";
    }
    EXPECT_GT(first.trianglesDrawn, 0u);
}

// The built-in scene is the lab's first picture: each shading model must look different in it,
// Gouraud included (the point light's falloff and the highlights fall between vertices). A pixel
// counts as different when a channel moves by more than 8/255; each pair must differ in more than
// 0.5% of the frame (Gouraud against Phong differs in about 1%).
TEST(Render, EveryShadingModelLooksDifferentOnTheBuiltinScene) {
    Scene scene = builtin();
    std::vector<Image8> images;
    const ShadingModel models[] = {ShadingModel::Flat, ShadingModel::Gouraud, ShadingModel::Phong,
                                   ShadingModel::Pbr};
    for (ShadingModel model : models) {
        scene.shading = model;
        Renderer renderer;
        images.push_back(
            test::render_color(renderer, scene, RenderSettings{.width = 640, .height = 360}));
    }
    for (std::size_t a = 0; a < images.size(); ++a)
        for (std::size_t b = a + 1; b < images.size(); ++b) {
            int differing = 0;
            for (std::size_t i = 0; i < images[a].rgba.size(); i += 4)
                for (int c = 0; c < 3; ++c)
                    if (std::abs(images[a].rgba[i + c] - images[b].rgba[i + c]) > 8) {
                        ++differing;
                        break;
                    }
            const double percent = 100.0 * differing / (640.0 * 360.0);
            EXPECT_GT(percent, 0.5) << to_string(models[a]) << " vs " << to_string(models[b]);
            RecordProperty(std::string(to_string(models[a])) + "_vs_" + to_string(models[b]),
                           std::to_string(percent));
        }
}

// "Model only what a scene requires": the specialised pixel stages and the general one give the
// same bytes in every buffer, for every model, with and without textures and debug buffers.
TEST(Render, SpecialisedPixelStagesMatchTheGeneralOne) {
    Scene scene = builtin();
    for (ShadingModel model :
         {ShadingModel::Flat, ShadingModel::Gouraud, ShadingModel::Phong, ShadingModel::Pbr})
        for (bool textures : {true, false})
            for (std::uint32_t views : {view_bit(View::Color), kAllViews}) {
                scene.shading = model;
                std::vector<std::uint8_t> images[2];
                for (int general = 0; general < 2; ++general) {
                    RenderSettings settings{.width = 200, .height = 120, .textures = textures};
                    settings.specialisePixelStage = general == 0;
                    Renderer renderer;
                    Frame frame;
                    renderer.render(scene, settings, {.views = views}, frame);
                    for (const Image8& im : frame.views)
                        images[general].insert(images[general].end(), im.rgba.begin(),
                                               im.rgba.end());
                }
                EXPECT_EQ(images[0], images[1])
                    << to_string(model) << " textures " << textures << " views " << views;
            }
}

// Random overlapping triangles, more than one setup chunk (8192) of them: every float of every
// buffer is the same for 1, 2 and 7 threads (tiles draw their triangles in submission order).
TEST(Render, RandomTrianglesBitIdenticalForAnyThreadCount) {
    Mesh mesh;
    std::uint32_t state = 12345;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / 16777216.0f;
    };
    for (int t = 0; t < 20000; ++t) {
        const glm::vec3 centre(next() * 4 - 2, next() * 3 - 1.5f, next() * 4 - 2);
        for (int k = 0; k < 3; ++k) {
            mesh.positions.push_back(centre +
                                     glm::vec3(next() - 0.5f, next() - 0.5f, next() - 0.5f));
            mesh.normals.push_back(safe_normalize({next() - 0.5f, next() - 0.5f, next() - 0.5f}));
            mesh.uvs.push_back({next(), next()});
            mesh.indices.push_back(std::uint32_t(mesh.indices.size()));
        }
    }
    mesh.materials.push_back(Material{});
    mesh.groups.push_back({0, std::uint32_t(mesh.triangle_count()), 0});
    Scene scene = builtin();
    scene.mesh = std::make_shared<const Mesh>(std::move(mesh));
    scene.camera.eye = {0.0f, 0.5f, 5.0f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    for (ShadingModel model : {ShadingModel::Gouraud, ShadingModel::Pbr}) {
        scene.shading = model;
        Framebuffer reference;
        for (int threads : {1, 2, 7}) {
            Renderer renderer;
            const RenderSettings settings{
                .width = 300, .height = 200, .backfaceCulling = false, .threads = threads};
            const Framebuffer fb = test::render_floats(renderer, scene, settings, kAllViews);
            if (threads == 1) {
                reference = fb;
                continue;
            }
            EXPECT_EQ(0, std::memcmp(fb.color.data(), reference.color.data(),
                                     fb.color.size() * sizeof(glm::vec3)))
                << threads << " threads";
            EXPECT_EQ(fb.depth, reference.depth) << threads << " threads";
            EXPECT_EQ(fb.overdraw, reference.overdraw) << threads << " threads";
            EXPECT_EQ(0, std::memcmp(fb.normal.data(), reference.normal.data(),
                                     fb.normal.size() * sizeof(glm::vec3)))
                << threads << " threads";
        }
    }
}

// A renderer keeps what it worked out from the mesh and the star field between frames (the
// stars' places while the view stays); a new mesh (here the same geometry with its materials
// swapped), new star settings, a turned camera, another size or colour space, or the field
// turned off and on again must be drawn as a fresh renderer draws them, on 1 thread and on 2 (a
// copy of the geometry per thread).
TEST(Render, OneRendererFollowsAChangedMeshAndStarField) {
    for (int threads : {1, 2}) {
        Scene scene = builtin();
        scene.shading = ShadingModel::Gouraud;  // per-vertex materials too
        auto swapped = std::make_shared<Mesh>(*scene.mesh);
        ASSERT_GE(swapped->groups.size(), 2u);
        std::swap(swapped->groups.front().material, swapped->groups.back().material);
        RenderSettings settings{.width = 320, .height = 180, .threads = threads};
        Renderer kept;
        Framebuffer first = test::render_floats(kept, scene, settings);
        for (int change = 0; change < 7; ++change) {
            if (change == 0) scene.mesh = swapped;
            if (change == 1) scene.stars.seed = 7;
            if (change == 2) scene.camera.target += glm::vec3(0.0f, 2.0f, 0.0f);
            if (change == 3) settings.width = 400;
            if (change == 4) scene.shading = ShadingModel::Pbr;
            if (change == 5) scene.stars.enabled = false;
            if (change == 6) scene.stars.enabled = true;
            const Framebuffer fb = test::render_floats(kept, scene, settings);
            Renderer other;
            const Framebuffer fresh = test::render_floats(other, scene, settings);
            ASSERT_EQ(fb.color.size(), fresh.color.size());
            EXPECT_EQ(0, std::memcmp(fb.color.data(), fresh.color.data(),
                                     fb.color.size() * sizeof(glm::vec3)))
                << "change " << change << ", " << threads << " threads";
            if (fb.color.size() == first.color.size()) {
                EXPECT_NE(0, std::memcmp(fb.color.data(), first.color.data(),
                                         fb.color.size() * sizeof(glm::vec3)))
                    << "change " << change << " changed nothing";
            }
            first = fb;
        }
    }
}

// Each tile resolves its own pixels into the images asked for, skipping the rows and groups no
// triangle or star touched; resolving the frame's float values afterwards (every pixel held) gives
// the same bytes: every view at full size and as a thumbnail, the colour view alone (its fastest
// path), each kind of model, supersampled, at sizes that are not whole tiles.
TEST(Render, TilesResolveTheSameBytesAsTheWholeFrame) {
    Scene scene = builtin();
    for (ShadingModel model : {ShadingModel::Flat, ShadingModel::Phong, ShadingModel::Pbr})
        for (int k : {1, 2})
            for (glm::ivec2 size : {glm::ivec2(333, 77), glm::ivec2(130, 190)}) {
                scene.shading = model;
                const RenderSettings settings{.width = size.x, .height = size.y, .supersample = k};
                Renderer renderer;
                const Framebuffer floats =
                    test::render_floats(renderer, scene, settings, kAllViews);
                ASSERT_EQ(floats.width, size.x);
                Frame all, colour;
                renderer.render(scene, settings,
                                {.views = kAllViews,
                                 .thumbnails = kAllViews,
                                 .thumbnailWidth = 61,
                                 .thumbnailHeight = 29},
                                all);
                renderer.render(scene, settings, {}, colour);
                const std::string what = std::string(to_string(model)) + " " +
                                         std::to_string(size.x) + "x" + std::to_string(size.y) +
                                         " supersample " + std::to_string(k);
                EXPECT_TRUE(colour.floats.color.empty()) << "floats kept unasked";
                EXPECT_TRUE(colour.views[int(View::Normals)].rgba.empty());
                EXPECT_EQ(colour.view(View::Color).rgba, resolve(floats, View::Color).rgba) << what;
                for (int v = 0; v < kViewCount; ++v) {
                    // The binning view is the bins' counts, which no Framebuffer holds
                    // (StageViews.BinsShowTheTrianglesPerTile).
                    if (View(v) == View::Bins) continue;
                    EXPECT_EQ(all.views[v].rgba, resolve(floats, View(v)).rgba)
                        << what << " " << to_string(View(v));
                    EXPECT_EQ(all.thumbnails[v].rgba, resolve(floats, View(v), 61, 29).rgba)
                        << what << " thumbnail " << to_string(View(v));
                }
            }
}

// A mesh wholly beyond one plane of the view volume is skipped before the vertex stage; one that
// reaches a pixel past any plane is drawn. A small square (0.2 wide, facing the camera) is moved
// across each side, the far plane and the near plane (its size grows with its distance): just
// inside it shades pixels, just outside it is dropped, and then the image is the background.
TEST(Render, AMeshBeyondTheViewIsSkippedAndOneReachingItIsDrawn) {
    Scene scene;
    scene.camera.eye = {0, 0, 0};
    scene.camera.target = {0, 0, -1};
    scene.camera.fovYDegrees = 90.0f;
    scene.camera.nearPlane = 0.5f;
    scene.camera.farPlane = 10.0f;
    scene.stars.enabled = false;
    const RenderSettings settings{.width = 64, .height = 64, .backfaceCulling = false};
    // At depth 2 the frame's edges are at x, y = +-2 (fov 90) and the square spans +-0.1.
    struct Case {
        glm::vec3 centre;
        bool visible;
    };
    const Case cases[] = {{{2.05f, 0, -2}, true},  {{2.2f, 0, -2}, false},  {{-2.05f, 0, -2}, true},
                          {{-2.2f, 0, -2}, false}, {{0, 2.05f, -2}, true},  {{0, 2.2f, -2}, false},
                          {{0, -2.05f, -2}, true}, {{0, -2.2f, -2}, false}, {{0, 0, -9.9f}, true},
                          {{0, 0, -10.6f}, false}, {{0, 0, -0.6f}, true},   {{0, 0, -0.4f}, false},
                          {{0, 0, 0.5f}, false}};
    Renderer renderer;
    for (const Case& c : cases) {
        auto mesh = std::make_shared<Mesh>();
        for (glm::vec2 d : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
            mesh->positions.push_back(c.centre +
                                      glm::vec3(d * 0.05f * std::fabs(c.centre.z), 0.0f));
        mesh->normals.assign(4, {0, 0, 1});
        mesh->uvs.assign(4, {0, 0});
        mesh->indices = {0, 1, 2, 0, 2, 3};
        mesh->materials.push_back(Material{});
        mesh->groups.push_back({0, 2, 0});
        scene.mesh = mesh;
        Frame frame;
        const RenderStats stats = renderer.render(scene, settings, {}, frame);
        const std::string at = std::to_string(c.centre.x) + "," + std::to_string(c.centre.y) + "," +
                               std::to_string(c.centre.z);
        if (c.visible) {
            EXPECT_GT(stats.pixelsShaded, 0u) << at;
        } else {
            EXPECT_EQ(stats.trianglesDropped, 2u) << at;
            EXPECT_EQ(stats.pixelsShaded, 0u) << at;
            const Image8& image = frame.view(View::Color);
            const PackedColor background = pack_color(scene.background);
            for (std::size_t i = 0; i < image.rgba.size(); i += 4)
                ASSERT_EQ(PackedColor(0xFF000000u | image.rgba[i] << 16 | image.rgba[i + 1] << 8 |
                                      image.rgba[i + 2]),
                          background)
                    << at;
        }
    }
}

// Render scale draws a smaller frame and upscales its images: the same bytes as drawing that
// frame and upscaling it, every view and the thumbnails at their asked size. The smaller frame is
// drawn on 7 threads (its tiles in bands, in row order) and compared with one drawn on 1; the
// upscale has a stage time of its own, which a full-size frame leaves at 0. Twice over: the
// built-in scene at a size that does not halve evenly, and the same scene small in a starless
// frame that doubles exactly (most tiles and rows background, which the upscale fills from the
// rows' spans).
TEST(Render, RenderScaleIsTheSmallerFrameUpscaled) {
    Scene sparse = builtin();
    sparse.stars.enabled = false;
    sparse.camera.eye *= 3.0f;
    const struct {
        Scene scene;
        int width, height;
    } cases[] = {{builtin(), 333, 190}, {sparse, 320, 180}};
    for (const auto& c : cases) {
        RenderSettings settings{.width = c.width, .height = c.height, .threads = 7};
        settings.renderScale = 0.5f;
        Renderer renderer, alone;
        Frame scaled, small;
        const FrameRequest request{.views = kAllViews,
                                   .thumbnails = kAllViews,
                                   .thumbnailWidth = 120,
                                   .thumbnailHeight = 60};
        const RenderStats scaledStats = renderer.render(c.scene, settings, request, scaled);
        EXPECT_GT(scaledStats.times.upscaleMs, 0.0);
        EXPECT_LT(scaledStats.times.upscaleMs, scaledStats.times.totalMs);
        const RenderSettings half{.width = int(std::lround(c.width * 0.5)),
                                  .height = int(std::lround(c.height * 0.5)),
                                  .threads = 1};
        EXPECT_EQ(alone.render(c.scene, half, request, small).times.upscaleMs, 0.0);
        // `image` is `from` upscaled to w x h.
        const auto expect_upscaled = [](const Image8& image, const Image8& from, int w, int h,
                                        View v) {
            ASSERT_EQ(image.width, w);
            ASSERT_EQ(image.height, h);
            Image8 expected{w, h, std::vector<std::uint8_t>(image.rgba.size())};
            upscale_bilinear(from, expected, 0, h);
            EXPECT_EQ(image.rgba, expected.rgba) << to_string(v) << " at " << w << "x" << h;
        };
        for (int v = 0; v < kViewCount; ++v) {
            expect_upscaled(scaled.views[v], small.views[v], c.width, c.height, View(v));
            expect_upscaled(scaled.thumbnails[v], small.thumbnails[v], 120, 60, View(v));
        }
        for (float bad : {0.0f, 0.05f, 1.5f, NAN}) {
            settings.renderScale = bad;
            EXPECT_THROW(renderer.render(c.scene, settings, {}, scaled), Error) << bad;
        }
    }
}

// Bilinear upscaling: the identity at the same size, a flat image stays flat, and a black and a
// white pixel become a ramp between pixel centres, flat beyond them (edges clamped).
TEST(Resolve, UpscalingInterpolatesBetweenPixelCentres) {
    const auto grey = [](const Image8& im, int x, int y) {
        return int(im.rgba[4 * (std::size_t(y) * im.width + x)]);
    };
    Image8 two{2, 1, {0, 0, 0, 255, 255, 255, 255, 255}};
    Image8 same{2, 1, std::vector<std::uint8_t>(8)};
    upscale_bilinear(two, same, 0, 1);
    EXPECT_EQ(same.rgba, two.rgba);
    Image8 wide{8, 2, std::vector<std::uint8_t>(8 * 2 * 4)};
    upscale_bilinear(two, wide, 0, 2);
    // Output centres at source x = (o + 0.5) / 4 - 0.5: -0.375, -0.125, 0.125, ... 1.375.
    const int expected[8] = {0, 0, 32, 96, 159, 223, 255, 255};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 8; ++x) {
            EXPECT_NEAR(grey(wide, x, y), expected[x], 1) << x;
            EXPECT_EQ(wide.rgba[4 * (std::size_t(y) * 8 + x) + 3], 255);
        }
    Image8 flat{3, 3, std::vector<std::uint8_t>(36, 77)};
    Image8 big{10, 7, std::vector<std::uint8_t>(280)};
    upscale_bilinear(flat, big, 0, 7);
    for (std::uint8_t c : big.rgba) EXPECT_EQ(c, 77);
}

// Twice the size (render scale 1/2, the fast preset's) takes a path of its own that reads the
// source rows contiguously: its bytes are the rule's, output centre (o + 0.5) / 2 - 0.5 between
// two source pixels, an 8-bit weight, across then down, each step rounded.
TEST(Resolve, DoublingFollowsTheBilinearRule) {
    for (const auto& [w, h] : {std::pair{37, 5}, std::pair{80, 3}, std::pair{1, 2}, std::pair{9, 4},
                               std::pair{150, 7}, std::pair{10, 2}}) {
        // Noise, but in flat runs on the widest (runs of 23 pixels, rows in pairs), where the
        // rows and pixels agree.
        Image8 from{w, h, std::vector<std::uint8_t>(4 * std::size_t(w) * h)};
        std::uint32_t seed = 12345u + std::uint32_t(w);
        for (std::uint8_t& c : from.rgba)
            c = std::uint8_t((seed = seed * 1664525u + 1013904223u) >> 24);
        if (w == 150)
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    for (int c = 0; c < 4; ++c)
                        from.rgba[4 * (std::size_t(y) * w + x) + c] =
                            from.rgba[4 * (std::size_t(y / 2 * 2) * w + x / 23 * 23) + c];
        // In two bands, the first ending between the two output rows that lie between source
        // rows 0 and 1 (which the upscale draws in one pass where a band holds both).
        Image8 to{2 * w, 2 * h, std::vector<std::uint8_t>(16 * std::size_t(w) * h)};
        upscale_bilinear(from, to, 0, 2);
        upscale_bilinear(from, to, 2, to.height);
        const auto tap = [](int o, int size, int& a, int& b) {
            const double p = (o + 0.5) / 2.0 - 0.5;
            a = std::clamp(int(std::floor(p)), 0, size - 1);
            b = std::min(a + 1, size - 1);
            return p <= 0.0 ? 0 : int(std::lround((p - a) * 256.0));
        };
        const auto src = [&](int x, int y, int c) {
            return int(from.rgba[4 * (std::size_t(y) * w + x) + c]);
        };
        for (int y = 0; y < to.height; ++y)
            for (int x = 0; x < to.width; ++x)
                for (int c = 0; c < 4; ++c) {
                    int xa, xb, ya, yb;
                    const int wx = tap(x, w, xa, xb), wy = tap(y, h, ya, yb);
                    const auto across = [&](int row) {
                        return (src(xa, row, c) * (256 - wx) + src(xb, row, c) * wx + 128) >> 8;
                    };
                    const int expected = (across(ya) * (256 - wy) + across(yb) * wy + 128) >> 8;
                    ASSERT_EQ(int(to.rgba[4 * (std::size_t(y) * to.width + x) + c]), expected)
                        << w << "x" << h << " at " << x << "," << y << " channel " << c;
                }
    }
}

// Rows that hold one word on each side of a span: the upscale fills the output that reads only
// those words, and its bytes are the ones it gives without the spans. Random spans (some rows
// one word throughout, some with no word outside, some drawn in nowhere), random words inside
// them, a different word on each side; doubling and other sizes, whole images and bands.
TEST(Resolve, UpscalingWithSpansGivesTheSameBytes) {
    std::uint32_t seed = 777u;
    const auto next = [&](std::uint32_t range) {
        seed = seed * 1664525u + 1013904223u;
        return int((seed >> 8) % range);
    };
    const struct {
        int w, h, toW, toH;
    } sizes[] = {{37, 5, 74, 10},    {80, 6, 160, 12},  {1, 2, 2, 4},    {9, 4, 18, 8},
                 {150, 7, 300, 14},  {40, 9, 97, 20},   {64, 8, 64, 17}, {33, 5, 66, 11},
                 {450, 12, 900, 24}, {450, 12, 900, 25}};
    for (const auto& size : sizes) {
        const int w = size.w, h = size.h;
        Image8 from{w, h, std::vector<std::uint8_t>(4 * std::size_t(w) * h)};
        std::vector<RowSpan> spans(static_cast<std::size_t>(h));
        for (int y = 0; y < h; ++y) {
            RowSpan& span = spans[std::size_t(y)];
            span.begin = next(std::uint32_t(w + 1));
            span.end = y % 4 == 1 ? next(std::uint32_t(span.begin + 1)) : span.begin + next(w + 1);
            if (y % 5 == 3) span = {0, w};
            if (y % 3 == 2) span = {w, 0};  // as the renderer gives a row it drew nothing in
            const std::uint32_t leftWord = std::uint32_t(next(1u << 24)) * 131u;
            const std::uint32_t rightWord = std::uint32_t(next(1u << 24)) * 257u;
            for (int x = 0; x < w; ++x) {
                std::uint32_t word = std::uint32_t(next(1u << 24)) * 97u;
                if (x < span.begin) word = leftWord;
                if (x >= std::max(span.begin, span.end)) word = rightWord;
                if (span.end <= span.begin) word = leftWord;  // one word throughout
                std::memcpy(&from.rgba[4 * (std::size_t(y) * w + x)], &word, 4);
            }
        }
        const std::string what = std::to_string(w) + "x" + std::to_string(h) + " to " +
                                 std::to_string(size.toW) + "x" + std::to_string(size.toH);
        Image8 plain{size.toW, size.toH,
                     std::vector<std::uint8_t>(4 * std::size_t(size.toW) * size.toH)};
        upscale_bilinear(from, plain, 0, plain.height);
        Image8 spanned = plain;
        std::fill(spanned.rgba.begin(), spanned.rgba.end(), std::uint8_t(0));
        const int cut = size.toH / 3;
        upscale_bilinear(from, spanned, 0, cut, spans.data());
        upscale_bilinear(from, spanned, cut, size.toH, spans.data());
        EXPECT_EQ(spanned.rgba, plain.rgba) << what;
    }
}

TEST(Render, StarsStayBehindTheScene) {
    Scene scene = builtin();
    const RenderSettings settings{.width = 320, .height = 180};
    Renderer renderer;
    const Framebuffer withStars =
        test::render_floats(renderer, scene, settings, view_bit(View::Normals));
    scene.stars.enabled = false;
    const Framebuffer without =
        test::render_floats(renderer, scene, settings, view_bit(View::Normals));
    int starPixels = 0;
    for (std::size_t i = 0; i < withStars.color.size(); ++i) {
        if (withStars.color[i] == without.color[i]) continue;
        ++starPixels;
        EXPECT_GE(without.depth[i], 1.0f) << "a star drew over geometry at " << i;
    }
    EXPECT_GT(starPixels, 100);
}

// Each star lights the pixel its direction projects to, and no other: the frame's star pixels are
// the set worked out here star by star from the camera's matrices, for cameras turned every way,
// fields of view from narrow to very wide and sizes that are no multiple of a tile (the renderer
// first tests stars a packet at a time against the view, and must keep every one at its edges).
TEST(Render, StarsLandWhereTheirDirectionsProject) {
    Scene scene = builtin();
    scene.mesh = std::make_shared<const Mesh>(make_uv_sphere(40, 0.01f));
    scene.stars.count = 20000;
    const std::vector<Star> stars = generate_stars(scene.stars);
    std::mt19937 random(5);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    Renderer renderer;
    for (int view = 0; view < 12; ++view) {
        const RenderSettings settings{.width = 97 + 61 * (view % 4),
                                      .height = 53 + 37 * (view % 3)};
        // Looking away from the mesh at the origin.
        const glm::vec3 toward =
            glm::normalize(glm::vec3(unit(random), unit(random), unit(random)));
        scene.camera.eye = 50.0f * toward;
        scene.camera.target = scene.camera.eye + toward;
        scene.camera.fovYDegrees = 10.0f + 15.0f * float(view);  // 10 to 175 degrees
        const Framebuffer fb = test::render_floats(renderer, scene, settings);
        const glm::mat4 clipFromWorld =
            clip_from_view(scene.camera, float(settings.width) / float(settings.height)) *
            view_from_world(scene.camera);
        std::set<std::size_t> expected;
        for (const Star& star : stars) {
            const glm::vec4 clip = clipFromWorld * glm::vec4(star.direction, 0.0f);
            if (!(clip.w > 1e-6f)) continue;
            const float sx = (clip.x / clip.w * 0.5f + 0.5f) * float(settings.width);
            const float sy = (0.5f - clip.y / clip.w * 0.5f) * float(settings.height);
            if (sx >= 0.0f && sx < float(settings.width) && sy >= 0.0f &&
                sy < float(settings.height))
                expected.insert(std::size_t(int(sy)) * std::size_t(settings.width) +
                                std::size_t(int(sx)));
        }
        std::set<std::size_t> lit;
        for (std::size_t i = 0; i < fb.color.size(); ++i)
            if (fb.color[i] != scene.background) lit.insert(i);
        EXPECT_GT(expected.size(), 20u) << "view " << view;
        EXPECT_EQ(lit, expected) << "view " << view << ", fov " << scene.camera.fovYDegrees;
    }
}

// Stars are infinitely far: a camera thousands of units away (a model in millimetres, framed)
// sees them over the whole sky, at the same places as from near the origin. (On a sphere of 500
// around the origin they showed as a small disc round the model.)
TEST(Render, StarsAreASkyWhereverTheCameraIs) {
    Scene near = builtin();
    near.mesh = std::make_shared<const Mesh>(make_uv_sphere(200, 0.001f));
    near.camera.eye = {0.0f, 0.0f, 5.0f};
    near.camera.target = {0.0f, 0.0f, 0.0f};
    Scene far = near;
    far.camera.eye = {0.0f, 0.0f, 5000.0f};
    far.camera.farPlane = 1e5f;
    const RenderSettings settings{.width = 320, .height = 180};
    Renderer renderer;
    const Image8 fromNear = test::render_color(renderer, near, settings);
    const Image8 fromFar = test::render_color(renderer, far, settings);
    EXPECT_EQ(fromNear.rgba, fromFar.rgba);
    int outer = 0;  // star pixels in the outer half of the frame's height
    for (int y = 0; y < 180; ++y)
        for (int x = 0; x < 320; ++x) {
            const std::uint8_t* p = &fromFar.rgba[4 * (std::size_t(y) * 320 + x)];
            if (std::abs(y - 90) > 45 && p[0] + p[1] + p[2] > 60) ++outer;
        }
    EXPECT_GT(outer, 50);
}

TEST(Render, CullingCanBeSwitchedOff) {
    const Scene scene = builtin();
    Renderer renderer;
    Frame frame;
    RenderSettings on{.width = 320, .height = 180};
    RenderSettings off = on;
    off.backfaceCulling = false;
    const RenderStats a = renderer.render(scene, on, {}, frame);
    const RenderStats b = renderer.render(scene, off, {}, frame);
    EXPECT_GT(a.trianglesCulled, 0u);
    EXPECT_EQ(b.trianglesCulled, 0u);
    EXPECT_GT(b.trianglesDrawn, a.trianglesDrawn);
}

TEST(Render, RejectsAbsurdSettings) {
    const Scene scene = builtin();
    Renderer renderer;
    Frame frame;
    EXPECT_THROW(renderer.render(scene, RenderSettings{.width = 0, .height = 10}, {}, frame),
                 Error);
    EXPECT_THROW(renderer.render(scene, RenderSettings{.width = 100000, .height = 10}, {}, frame),
                 Error);
    Scene bad = scene;
    bad.camera.nearPlane = 0.0f;
    EXPECT_THROW(renderer.render(bad, RenderSettings{.width = 64, .height = 64}, {}, frame), Error);
    bad = scene;
    bad.camera.fovYDegrees = NAN;
    EXPECT_THROW(renderer.render(bad, RenderSettings{.width = 64, .height = 64}, {}, frame), Error);
}

TEST(Resolve, OverdrawPaletteIsTheDocumentedOne) {
    EXPECT_EQ(overdraw_color(0), 0xFF000000u);
    EXPECT_EQ(overdraw_color(1), 0xFF0000FFu);
    EXPECT_EQ(overdraw_color(2), 0xFF00FF00u);
    EXPECT_EQ(overdraw_color(3), 0xFFFFFF00u);
    EXPECT_EQ(overdraw_color(4), 0xFFFF0000u);
    EXPECT_EQ(overdraw_color(900), 0xFFFF0000u);
}

// The colour view is pack_color of every pixel, whatever the value (out of range, NaN, infinite)
// and on both the eight-at-a-time part of a row and its remainder (13 x 3 pixels).
TEST(Resolve, ColourIsEachPixelPackedAndRounded) {
    Framebuffer fb;
    fb.resize(13, 3, 0);
    const float values[] = {-1.0f, 0.0f, 0.001f,   0.5f,      0.50196f, 0.998f, 1.0f,
                            2.0f,  NAN,  INFINITY, -INFINITY, 0.25f,    0.75f};
    for (std::size_t i = 0; i < fb.color.size(); ++i)
        fb.color[i] = {values[i % 13], values[(i + 5) % 13], values[(i + 9) % 13]};
    const Image8 image = resolve(fb, View::Color);
    for (std::size_t i = 0; i < fb.color.size(); ++i) {
        const PackedColor p = pack_color(fb.color[i]);
        EXPECT_EQ(image.rgba[4 * i + 0], std::uint8_t(p >> 16)) << i;
        EXPECT_EQ(image.rgba[4 * i + 1], std::uint8_t(p >> 8)) << i;
        EXPECT_EQ(image.rgba[4 * i + 2], std::uint8_t(p)) << i;
        EXPECT_EQ(image.rgba[4 * i + 3], 255) << i;
    }
}

// A thumbnail is the full image sampled at pixel centres: 4x smaller, every 4th pixel (offset 2).
TEST(Resolve, ThumbnailsSampleTheFullImage) {
    Framebuffer fb;
    fb.resize(16, 8, kBufferNormals);
    for (std::size_t i = 0; i < fb.color.size(); ++i) {
        fb.color[i] = glm::vec3(float(i % 16) / 15.0f, float(i / 16) / 7.0f, 0.5f);
        fb.depth[i] = 0.5f;
        fb.normal[i] = glm::vec3(0.0f, 1.0f, 0.0f);
    }
    for (View view : {View::Color, View::Normals}) {
        const Image8 full = resolve(fb, view);
        const Image8 small = resolve(fb, view, 4, 2);
        ASSERT_EQ(small.width, 4);
        ASSERT_EQ(small.height, 2);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 4; ++x)
                for (int c = 0; c < 4; ++c)
                    EXPECT_EQ(small.rgba[(y * 4 + x) * 4 + c],
                              full.rgba[((4 * y + 2) * 16 + 4 * x + 2) * 4 + c]);
    }
    // Asking for more than the frame gives the frame.
    EXPECT_EQ(resolve(fb, View::Color, 64, 64).width, 16);
}

// The setup view codes each visible pixel by primitive setup's outcome: a floor running from
// behind a low camera is cut by the near plane (clipped, with the cut edge marked along the
// bottom), and from inside a sphere with culling off every face seen is a back face.
TEST(StageViews, SetupMarksClippedTrianglesTheNearPlanesEdgesAndBackFaces) {
    auto floor = std::make_shared<Mesh>();
    floor->positions = {{-3, 0, 2}, {3, 0, 2}, {3, 0, -30}, {-3, 0, -30}};
    floor->normals.assign(4, {0, 1, 0});
    floor->uvs.assign(4, {0, 0});
    floor->indices = {0, 1, 2, 0, 2, 3};
    floor->materials.push_back(Material{});
    floor->groups.push_back({0, 2, 0});
    Scene scene;
    scene.mesh = floor;
    scene.stars.enabled = false;
    scene.camera.eye = {0.0f, 0.01f, 0.0f};
    scene.camera.target = {0.0f, 0.01f, -5.0f};
    scene.camera.nearPlane = 0.05f;
    Renderer renderer;
    const RenderSettings settings{.width = 96, .height = 64};
    const Framebuffer fb = test::render_floats(renderer, scene, settings, view_bit(View::Setup));
    ASSERT_EQ(fb.setup.size(), 96u * 64u);
    // Below the line where the near plane cuts it, the floor would be nearer than the near plane:
    // the cut edge is the floor's lowest row on screen.
    int clipped = 0, nearEdge = 0, nearEdgeAtTheCut = 0;
    for (int x = 0; x < 96; ++x) {
        int lowest = -1;
        for (int y = 0; y < 64; ++y)
            if (fb.setup[std::size_t(y) * 96 + std::size_t(x)] & (kSetupFront | kSetupBack))
                lowest = y;
        for (int y = 0; y < 64; ++y) {
            const std::uint8_t code = fb.setup[std::size_t(y) * 96 + std::size_t(x)];
            if (!(code & (kSetupFront | kSetupBack))) continue;
            EXPECT_TRUE(code & kSetupFront);  // seen from above
            clipped += (code & kSetupClipped) != 0;
            nearEdge += (code & kSetupNearEdge) != 0;
            nearEdgeAtTheCut += (code & kSetupNearEdge) && y >= lowest - 2;
        }
    }
    EXPECT_GT(clipped, 96 * 8);  // every floor pixel: the floor's triangles reach behind the eye
    EXPECT_GE(nearEdge, 96);     // a line across the view
    EXPECT_EQ(nearEdgeAtTheCut, nearEdge);
    // Seen from above the near plane's reach, nothing is clipped or cut.
    scene.camera.eye.y = 1.0f;
    scene.camera.target = {0.0f, 0.0f, -8.0f};
    const Framebuffer high = test::render_floats(renderer, scene, settings, view_bit(View::Setup));
    for (std::uint8_t code : high.setup) EXPECT_FALSE(code & kSetupNearEdge);

    Scene sphere;
    sphere.mesh = std::make_shared<Mesh>(make_uv_sphere(2000));
    sphere.stars.enabled = false;
    sphere.camera.eye = {0.0f, 0.0f, 0.3f};
    sphere.camera.target = {0.0f, 0.0f, -1.0f};
    RenderSettings noCulling = settings;
    noCulling.backfaceCulling = false;
    const Framebuffer inside =
        test::render_floats(renderer, sphere, noCulling, view_bit(View::Setup));
    for (std::uint8_t code : inside.setup) {
        EXPECT_TRUE(code & kSetupBack);
        EXPECT_FALSE(code & kSetupFront);
    }
    // Their colours differ: the view shows them apart.
    Frame frame;
    renderer.render(sphere, noCulling, {.views = view_bit(View::Setup)}, frame);
    const Image8& image = frame.view(View::Setup);
    EXPECT_GT(image.rgba[0], 2 * image.rgba[2]);  // red
}

// The binning view: each tile is one colour, lighter where more triangles were binned.
TEST(StageViews, BinsShowTheTrianglesPerTile) {
    Scene scene;
    scene.mesh = std::make_shared<Mesh>(make_uv_sphere(20000));
    scene.stars.enabled = false;
    scene.camera.eye = {0.0f, 0.0f, 3.0f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    Renderer renderer;
    Frame frame;
    const RenderSettings settings{.width = 512, .height = 256};
    renderer.render(scene, settings, {.views = view_bit(View::Bins)}, frame);
    const Image8& image = frame.view(View::Bins);
    const auto at = [&](int x, int y) {
        const std::size_t i = 4 * (std::size_t(y) * 512 + std::size_t(x));
        return int(image.rgba[i]) + image.rgba[i + 1] + image.rgba[i + 2];
    };
    for (int ty = 0; ty < 4; ++ty)
        for (int tx = 0; tx < 8; ++tx)  // uniform inside a tile
            EXPECT_EQ(at(tx * 64 + 5, ty * 64 + 7), at(tx * 64 + 60, ty * 64 + 50));
    EXPECT_GT(at(256 + 10, 128 + 10), at(5, 5) + 200);  // the sphere's middle against a corner
    EXPECT_LE(at(5, 5), 12);                            // an empty tile: magma's black
    // A Framebuffer holds no bins: its binning view is black, as any view without its buffer.
    const Framebuffer fb = test::render_floats(renderer, scene, settings, view_bit(View::Bins));
    const Image8 resolved = resolve(fb, View::Bins);
    EXPECT_EQ(resolved.rgba[4 * (128 * 512 + 256)], 0);
}

}  // namespace
}  // namespace stone
