// Real models from Debian's assimp-testmodels (installed by scripts/install-deps.sh): exported by
// real tools, in every format we read, including the package's own broken files.
#include <gtest/gtest.h>

#include "stone/assets/mesh_io.h"
#include "stone/model/error.h"

namespace stone {
namespace {

const std::string kModels = "/usr/share/assimp/models/";

std::string error_of(const std::string& file) {
    try {
        load_mesh(kModels + file);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// The same model (Wuson) exported to four formats: one mesh, whatever the file.
TEST(RealModels, WusonIsTheSameInEveryFormat) {
    for (const char* file :
         {"OBJ/WusonOBJ.obj", "OFF/Wuson.off", "PLY/Wuson.ply", "STL/Wuson.stl"}) {
        const LoadedMesh m = load_mesh(kModels + file);
        EXPECT_EQ(m.mesh.triangle_count(), 3732u) << file;
        const Bounds b = compute_bounds(m.mesh);
        EXPECT_NEAR(b.min.x, -0.459976f, 1e-5f) << file;
        EXPECT_NEAR(b.max.y, 1.51525f, 1e-5f) << file;
        EXPECT_NEAR(b.max.z, 1.62224f, 1e-5f) << file;
        EXPECT_NO_THROW(validate_mesh(m.mesh)) << file;
    }
    const LoadedMesh obj = load_mesh(kModels + "OBJ/WusonOBJ.obj");
    EXPECT_TRUE(obj.mesh.uvsFromFile);
    EXPECT_TRUE(obj.mesh.normalsFromFile);
    EXPECT_TRUE(obj.warnings.empty());
}

TEST(RealModels, TexturedSpiderFindsItsTexturesAndCountsItsRepairs) {
    const LoadedMesh m = load_mesh(kModels + "OBJ/spider.obj");
    EXPECT_EQ(m.mesh.triangle_count(), 1312u);
    EXPECT_TRUE(m.mesh.uvsFromFile);
    EXPECT_GE(m.mesh.materials.size(), 4u);
    std::size_t textured = 0;
    for (const Material& mat : m.mesh.materials) {
        if (mat.texturePath.empty()) continue;
        ++textured;
        EXPECT_FALSE(mat.textureMissing) << mat.texturePath;
        ASSERT_TRUE(mat.texture);
        EXPECT_GT(mat.texture->width, 0);
    }
    EXPECT_GE(textured, 3u);
    bool degenerateCounted = false;
    for (const std::string& w : m.warnings)
        degenerateCounted |= w.find("56 degenerate") != std::string::npos;
    EXPECT_TRUE(degenerateCounted);
    // The same spider as ASCII and binary STL.
    EXPECT_EQ(load_mesh(kModels + "STL/Spider_ascii.stl").mesh.triangle_count(), 1312u);
    EXPECT_EQ(load_mesh(kModels + "STL/Spider_binary.stl").mesh.triangle_count(), 1312u);
}

TEST(RealModels, SmallFilesOfEveryFormat) {
    EXPECT_EQ(load_mesh(kModels + "OBJ/concave_polygon.obj").mesh.triangle_count(), 64u);
    EXPECT_EQ(load_mesh(kModels + "OBJ/box_without_lineending.obj").mesh.triangle_count(), 12u);
    EXPECT_EQ(load_mesh(kModels + "OFF/Cube.off").mesh.triangle_count(), 12u);
    EXPECT_EQ(load_mesh(kModels + "PLY/cube.ply").mesh.triangle_count(), 12u);
    EXPECT_EQ(load_mesh(kModels + "PLY/cube_binary.ply").mesh.triangle_count(), 12u);
    EXPECT_EQ(load_mesh(kModels + "STL/sphereWithHole.stl").mesh.triangle_count(), 285u);
    EXPECT_EQ(load_mesh(kModels + "STL/triangle_with_two_solids.stl").mesh.triangle_count(), 2u);
    // A file with some bad lines loads the rest and says what it skipped.
    const LoadedMesh malformed = load_mesh(kModels + "invalid/malformed.obj");
    EXPECT_EQ(malformed.mesh.triangle_count(), 7u);
    EXPECT_FALSE(malformed.warnings.empty());
}

TEST(RealModels, TheBrokenOnesAreRefusedWithTheReason) {
    EXPECT_NE(error_of("OBJ/box_UTF16BE.obj").find("UTF-16"), std::string::npos);
    EXPECT_NE(error_of("invalid/OutOfMemory.off").find("more than a 309-byte file can hold"),
              std::string::npos);
    EXPECT_NE(error_of("invalid/empty.obj").find("file is empty"), std::string::npos);
    EXPECT_NE(error_of("invalid/empty.ply").find("file is empty"), std::string::npos);
    // Its vertex element ends in a list property: the first row has no valid list count.
    EXPECT_NE(error_of("PLY/issue623.ply").find("row 0 (line 14): '7.941797' is not a uchar"),
              std::string::npos);
}

}  // namespace
}  // namespace stone
