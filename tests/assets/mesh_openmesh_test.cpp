// PLY, OFF and STL through OpenMesh, with our checks around it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "stone/assets/mesh_io.h"
#include "stone/model/error.h"
#include "temp_dir.h"

namespace stone {
namespace {

const char* kCubeOff =
    "OFF\n8 6 0\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

TEST(OpenMeshFormats, OffCubeWithHardEdges) {
    test::TempDir dir;
    const LoadedMesh m = load_mesh(dir.write("cube.off", kCubeOff));
    EXPECT_EQ(m.mesh.triangle_count(), 12u);
    // 90-degree edges are beyond the crease angle: 4 vertices per face, each with the face normal.
    EXPECT_EQ(m.mesh.positions.size(), 24u);
    for (std::size_t t = 0; t < 12; ++t) {
        const glm::vec3 n0 = m.mesh.normals[m.mesh.indices[3 * t]];
        for (int k = 1; k < 3; ++k) EXPECT_EQ(m.mesh.normals[m.mesh.indices[3 * t + k]], n0);
        EXPECT_NEAR(std::fabs(n0.x) + std::fabs(n0.y) + std::fabs(n0.z), 1.0f, 1e-5f);
    }
    EXPECT_FALSE(m.mesh.normalsFromFile);
}

TEST(OpenMeshFormats, AsciiPly) {
    test::TempDir dir;
    const LoadedMesh m = load_mesh(dir.write(
        "tri.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"));
    EXPECT_EQ(m.mesh.triangle_count(), 2u);
    EXPECT_TRUE(m.warnings.empty());
}

TEST(OpenMeshFormats, BinaryAndAsciiStl) {
    test::TempDir dir;
    std::string bin(80, ' ');
    const std::uint32_t count = 1;
    bin.append(reinterpret_cast<const char*>(&count), 4);
    const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
    bin.append(reinterpret_cast<const char*>(tri), sizeof tri);
    bin.append(2, '\0');
    EXPECT_EQ(load_mesh(dir.write("one.stl", bin)).mesh.triangle_count(), 1u);
    EXPECT_EQ(load_mesh(dir.write("a.stl",
                                  "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                  "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\n"))
                  .mesh.triangle_count(),
              1u);
}

TEST(OpenMeshFormats, RefusesLiesAndTruncation) {
    test::TempDir dir;
    // A header that claims far more than the file holds: refused before any allocation.
    EXPECT_THROW(load_mesh(dir.write("huge.off", "OFF\n2000000000 2000000000 0\n0 0 0\n")), Error);
    // Binary STL claiming 1000 triangles with data for 1.
    std::string bin(80, ' ');
    const std::uint32_t count = 1000;
    bin.append(reinterpret_cast<const char*>(&count), 4);
    bin.append(50, '\0');
    EXPECT_THROW(load_mesh(dir.write("short.stl", bin)), Error);
    // Fewer vertices than declared.
    EXPECT_THROW(load_mesh(dir.write("cut.off", "OFF\n8 1 0\n0 0 0\n1 0 0\n1 1 0\n")), Error);
    EXPECT_THROW(load_mesh(dir.write("garbage.ply", std::string(300, '\x7f'))), Error);
    EXPECT_THROW(load_mesh(dir.write("noheader.ply", "ply\nformat ascii 1.0\n")), Error);
}

// Found by fuzzing: OpenMesh's OFF reader never returned on these; ours refuses or skips with a
// count, and the rest of a file with a few bad face lines loads.
TEST(OffReader, RefusesMalformedHeadersAndVerticesSkipsBadFaces) {
    test::TempDir dir;
    EXPECT_THROW(load_mesh(dir.write("a.off", "OFF\n3 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0-3 0 1 2\n")),
                 Error);
    EXPECT_THROW(load_mesh(dir.write("b.off", "OFF 1 2 4\n0 0 0\n")), Error);
    EXPECT_THROW(load_mesh(dir.write("c.off", "OFF$4\n2 0 0\n")), Error);
    EXPECT_THROW(load_mesh(dir.write("d.off", "OFF\n2 1\n0 0 0\n1 0 0\n3 0 1 0\n")), Error);
    const LoadedMesh m = load_mesh(dir.write("e.off",
                                             "OFF # comment\n# a cube face and junk\n4 4 0\n"
                                             "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                                             "4 0 1 2 3 255 0 0\n3 0 1 9\n2 0 1\nx y z\n"));
    EXPECT_EQ(m.mesh.triangle_count(), 2u);
    ASSERT_FALSE(m.warnings.empty());
    EXPECT_NE(m.warnings[0].find("3 of 4 face lines skipped"), std::string::npos) << m.warnings[0];
}

// Found by fuzzing: OpenMesh's PLY reader never returns on a property of an unknown type; the
// header check refuses it first, naming the line.
TEST(OpenMeshFormats, RefusesUnknownPlyPropertyTypesInsteadOfHanging) {
    test::TempDir dir;
    const std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar bogus vertex_indices\n"
        "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    try {
        load_mesh(dir.write("bad.ply", ply));
        FAIL() << "loaded a PLY with an unknown property type";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("line 8"), std::string::npos) << e.what();
    }
    std::string fixed = ply;
    fixed.replace(fixed.find("bogus"), 5, "int");
    EXPECT_EQ(load_mesh(dir.write("good.ply", fixed)).mesh.triangle_count(), 1u);
}

// Found by fuzzing in CI: OpenMesh reads the PLY header word by word, so "property" inside a
// free-text line before any element crashed it. A free-text line may not hold a keyword; one
// without keywords (as Blender 2.4 writes) still loads.
TEST(OpenMeshFormats, RefusesKeywordsInsideFreeTextPlyHeaderLines) {
    test::TempDir dir;
    const std::string body = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const std::string elements =
        "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\n";
    try {
        load_mesh(dir.write("bad.ply",
                            "ply\nformat ascii 1.0\nelemdnt property list uchar int "
                            "vertex_indices\n" +
                                elements + body));
        FAIL() << "loaded a PLY whose free-text line holds 'property'";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("line 3: 'property'"), std::string::npos) << e.what();
    }
    const LoadedMesh m = load_mesh(
        dir.write("ok.ply", "ply\nformat ascii 1.0\nexported by some tool\n" + elements + body));
    EXPECT_EQ(m.mesh.triangle_count(), 1u);
}

// Found by fuzzing: a list count beyond its type ran OpenMesh's reader for minutes; the body
// walk refuses it, and a binary body that ends early, naming the element, row and line.
TEST(OpenMeshFormats, PlyBodyIsWalkedAgainstTheHeader) {
    test::TempDir dir;
    const std::string header =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const auto error_of = [&](const std::string& name, const std::string& text) {
        try {
            load_mesh(dir.write(name, text));
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(error_of("a.ply", header + "0 0 0\n1 0 0\n0 1 0\n399999999999 0 1 2\n")
                  .find("element 'face' row 0 (line 13): '399999999999' is not a uchar"),
              std::string::npos);
    EXPECT_NE(error_of("b.ply", header + "0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n")
                  .find("element 'vertex' row 1 (line 11): 'x' is not a number"),
              std::string::npos);
    EXPECT_NE(error_of("c.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n").find("truncated"),
              std::string::npos);
    std::string binary =
        "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nend_header\n";
    binary.append(7, '\0');  // one float and three bytes of the next
    EXPECT_NE(error_of("d.ply", binary).find("element 'vertex' row 1: the file ends early"),
              std::string::npos);
    EXPECT_EQ(load_mesh(dir.write("ok.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"))
                  .mesh.triangle_count(),
              1u);
}

}  // namespace
}  // namespace stone
