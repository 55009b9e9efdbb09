// The presets as the front ends apply them (app/common/presets.h): settings, shading model and
// the share of the mesh drawn.
#include "presets.h"

#include <gtest/gtest.h>

#include "stone/model/mesh_shapes.h"

namespace {

TEST(Presets, FastDrawsAQuarterOfTheTrianglesAndBalancedAll) {
    const auto sphere = std::make_shared<const stone::Mesh>(stone::make_uv_sphere(8000));
    for (const stone::QualityPreset& p : stone::quality_presets()) {
        stone::Scene scene;
        scene.mesh = sphere;
        stone::RenderSettings settings;
        app::apply_preset(p, scene, settings);
        EXPECT_EQ(scene.shading, p.shading) << p.name;
        EXPECT_EQ(settings.renderScale, p.renderScale) << p.name;
        if (p.meshShare < 1.0f) {
            EXPECT_NEAR(double(scene.mesh->triangle_count()),
                        double(p.meshShare) * double(sphere->triangle_count()),
                        0.05 * double(sphere->triangle_count()))
                << p.name;
        } else {
            EXPECT_EQ(scene.mesh, sphere) << p.name;  // the very mesh, not a copy
        }
    }
    EXPECT_LT(stone::find_quality_preset("fast")->meshShare, 1.0f);
}

// Fast draws fewer triangles where a quarter of them would be under 4 drawn pixels each: its
// image is drawn at half the size on each axis, so 1280x720 draws 230400 pixels.
TEST(Presets, FastHalvesItsShareWhereTrianglesWouldBeUnderFourPixels) {
    const stone::QualityPreset& fast = *stone::find_quality_preset("fast");
    const stone::QualityPreset& balanced = *stone::find_quality_preset("balanced");
    const stone::QualityPreset& exact = *stone::find_quality_preset("exact");
    EXPECT_EQ(stone::preset_mesh_share(fast, 230400, 1280, 720), 0.25f);  // 4 pixels each
    EXPECT_EQ(stone::preset_mesh_share(fast, 230404, 1280, 720), 0.125f);
    EXPECT_EQ(stone::preset_mesh_share(fast, 460800, 1280, 720), 0.125f);
    EXPECT_EQ(stone::preset_mesh_share(fast, 460804, 1280, 720), 0.0625f);
    EXPECT_EQ(stone::preset_mesh_share(fast, 100000000, 1280, 720), 0.0625f);  // at most twice
    EXPECT_EQ(stone::preset_mesh_share(fast, 80000, 640, 360), 0.125f);  // the accuracy sphere
    EXPECT_EQ(stone::preset_mesh_share(fast, 1132, 640, 360), 0.25f);    // the built-in circle
    EXPECT_EQ(stone::preset_mesh_share(fast, 0, 0, 0), 0.25f);
    for (std::size_t triangles : {std::size_t(0), std::size_t(100000000)}) {
        EXPECT_EQ(stone::preset_mesh_share(balanced, triangles, 16, 16), 1.0f);
        EXPECT_EQ(stone::preset_mesh_share(exact, triangles, 16, 16), 1.0f);
    }

    // The front ends pass the mesh and the image size.
    const auto sphere = std::make_shared<const stone::Mesh>(stone::make_uv_sphere(8000));
    stone::Scene scene;
    scene.mesh = sphere;
    stone::RenderSettings settings;
    settings.width = 200;  // 100x50 drawn: 5000 pixels, 4 for each of 1250 triangles
    settings.height = 100;
    app::apply_preset(fast, scene, settings);
    EXPECT_NEAR(double(scene.mesh->triangle_count()), 0.125 * double(sphere->triangle_count()),
                0.02 * double(sphere->triangle_count()));
}

// The lab's cache: one decimation per mesh and share, dropped when the mesh changes.
TEST(Presets, MeshSharesKeepsOneCopyPerShareOfTheMeshAskedFor) {
    app::MeshShares shares;
    auto a = std::make_shared<const stone::Mesh>(stone::make_uv_sphere(2000));
    EXPECT_EQ(shares.get(a, 1.0f), a);
    const auto quarter = shares.get(a, 0.25f);
    ASSERT_NE(quarter, a);
    EXPECT_LT(quarter->triangle_count(), a->triangle_count() / 3);
    EXPECT_EQ(shares.get(a, 0.25f), quarter);  // kept
    const auto half = shares.get(a, 0.5f);
    EXPECT_GT(half->triangle_count(), quarter->triangle_count());
    EXPECT_EQ(shares.get(a, 0.25f), quarter);  // both kept
    auto b = std::make_shared<const stone::Mesh>(stone::make_uv_sphere(3000));
    const auto other = shares.get(b, 0.25f);
    EXPECT_NE(other, quarter);
    EXPECT_GT(other->triangle_count(), quarter->triangle_count());
    stone::Mesh cloud;
    cloud.positions = {{0, 0, 0}, {1, 0, 0}};
    cloud.normals = {{0, 0, 1}, {0, 0, 1}};
    cloud.uvs = {{0, 0}, {0, 0}};
    cloud.points = {0, 1};
    cloud.materials.emplace_back();
    const auto points = std::make_shared<const stone::Mesh>(cloud);
    EXPECT_EQ(shares.get(points, 0.25f), points);  // nothing to decimate
}

}  // namespace
