// The OBJ + MTL reader: every failure DESIGN.md lists for OpenMesh and tinyobjloader, as fixtures.
#include <gtest/gtest.h>

#include <cstdio>
#include <glm/geometric.hpp>

#include "stone/assets/image_io.h"
#include "stone/assets/mesh_io.h"
#include "stone/model/error.h"
#include "temp_dir.h"

namespace stone {
namespace {

LoadedMesh obj(const std::string& text) {
    return parse_obj(text, "", "test.obj");
}

// The corner (position, uv) pairs of every triangle, in order.
std::vector<std::pair<glm::vec3, glm::vec2>> corners(const Mesh& m) {
    std::vector<std::pair<glm::vec3, glm::vec2>> out;
    for (std::uint32_t i : m.indices) out.push_back({m.positions[i], m.uvs[i]});
    return out;
}

bool has_warning(const LoadedMesh& m, const std::string& fragment) {
    for (const std::string& w : m.warnings)
        if (w.find(fragment) != std::string::npos) return true;
    return false;
}

const char* kQuad =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\n"
    "f 1/1/1 2/2/1 3/3/1 4/4/1\n";

TEST(ObjReader, QuadWithUvsKeepsUvsPerCorner) {
    const LoadedMesh m = obj(kQuad);
    ASSERT_EQ(m.mesh.triangle_count(), 2u);
    EXPECT_TRUE(m.mesh.uvsFromFile);
    EXPECT_TRUE(m.mesh.normalsFromFile);
    EXPECT_TRUE(m.warnings.empty());
    // Every corner's UV equals its position's x, y (that is how the quad was authored).
    for (const auto& [p, uv] : corners(m.mesh)) EXPECT_EQ(uv, glm::vec2(p.x, p.y));
}

float total_area(const Mesh& m) {
    float area = 0.0f;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                        c = m.positions[m.indices[3 * t + 2]];
        const glm::vec3 n = glm::cross(b - a, c - a);
        area += 0.5f * glm::length(n);
        EXPECT_GT(n.z, 0.0f) << "triangle " << t << " flipped";  // winding kept
    }
    return area;
}

TEST(ObjReader, ConcavePolygonIsEarClipped) {
    // An L shape (area 3) as one hexagon face, with per-corner UVs = positions.
    const LoadedMesh m =
        obj("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
            "vt 0 0\nvt 2 0\nvt 2 1\nvt 1 1\nvt 1 2\nvt 0 2\n"
            "f 1/1 2/2 3/3 4/4 5/5 6/6\n");
    ASSERT_EQ(m.mesh.triangle_count(), 4u);
    EXPECT_NEAR(total_area(m.mesh), 3.0f, 1e-5f);
    for (const auto& [p, uv] : corners(m.mesh)) EXPECT_EQ(uv, glm::vec2(p.x, p.y));
}

// Work bounded by the input: a face of 4,000 corners (a circle) is made a fan at once, with a
// warning, instead of ear clipping's cube of the corner count; all its area is kept.
TEST(ObjReader, AHugeFaceIsAFanWithAWarning) {
    constexpr int n = 4000;
    std::string text;
    for (int i = 0; i < n; ++i) {
        const double a = 6.283185307179586 * i / n;
        char line[96];
        std::snprintf(line, sizeof line, "v %.9g %.9g 0\n", std::cos(a), std::sin(a));
        text += line;
    }
    text += "f";
    for (int i = 1; i <= n; ++i) {
        text += ' ';
        text += std::to_string(i);
    }
    text += "\n";
    const LoadedMesh m = obj(text);
    EXPECT_GT(m.mesh.triangle_count(), std::size_t(n - 40));  // a few slivers round to no area
    EXPECT_NEAR(total_area(m.mesh), 3.14159f, 1e-3f);
    EXPECT_TRUE(has_warning(m, "1 faces of more than 256 corners triangulated as fans"));
    // Below the limit a concave face is still ear clipped (see ConcavePolygonIsEarClipped), with
    // no such warning.
    EXPECT_FALSE(has_warning(obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"), "fans"));
}

TEST(ObjReader, ConvexNgonAndNegativeIndices) {
    const LoadedMesh m =
        obj("v 0 0 0\nv 1 0 0\nv 1.5 0.8 0\nv 0.5 1.4 0\nv -0.5 0.8 0\n"
            "f -5 -4 -3 -2 -1\n");
    EXPECT_EQ(m.mesh.triangle_count(), 3u);
    EXPECT_FALSE(m.mesh.uvsFromFile);
    EXPECT_FALSE(m.mesh.normalsFromFile);
}

TEST(ObjReader, MissingUvsAndNormalsAreDefinedNotUninitialised) {
    const LoadedMesh m = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    ASSERT_EQ(m.mesh.positions.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(m.mesh.uvs[i], glm::vec2(0.0f));
        EXPECT_NEAR(m.mesh.normals[i].z, 1.0f, 1e-6f);  // computed face normal
    }
}

TEST(ObjReader, NanVertexInTheMiddleDoesNotShiftLaterIndices) {
    const LoadedMesh m =
        obj("v 0 0 0\nv 1 0 0\nv nan 0 0\nv 0 1 0\nv 5 5 5\n"
            "f 1 2 4\n"    // fine: does not touch vertex 3
            "f 1 3 4\n"    // uses the nan vertex: skipped
            "f 2 5 4\n");  // indices after the bad line still mean what they say
    ASSERT_EQ(m.mesh.triangle_count(), 2u);
    EXPECT_TRUE(has_warning(m, "unusable vertex"));
    std::vector<glm::vec3> used;
    for (std::uint32_t i : m.mesh.indices) used.push_back(m.mesh.positions[i]);
    EXPECT_EQ(used[3], glm::vec3(1, 0, 0));
    EXPECT_EQ(used[4], glm::vec3(5, 5, 5));
    EXPECT_EQ(used[5], glm::vec3(0, 1, 0));
}

TEST(ObjReader, Utf8BomKeepsTheFirstVertex) {
    const LoadedMesh m = obj("\xEF\xBB\xBFv 7 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    ASSERT_EQ(m.mesh.triangle_count(), 1u);
    EXPECT_EQ(m.mesh.positions[m.mesh.indices[0]], glm::vec3(7, 0, 0));
}

TEST(ObjReader, CrLfAndCrOnlyLineEndings) {
    EXPECT_EQ(obj("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n").mesh.triangle_count(), 1u);
    EXPECT_EQ(obj("v 0 0 0\rv 1 0 0\rv 0 1 0\rv 1 1 0\rf 1 2 3\rf 2 4 3\r").mesh.triangle_count(),
              2u);
}

TEST(ObjReader, LineContinuations) {
    const LoadedMesh m = obj("v 0 0 0\nv 1 \\\n 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 \\\n3 4\n");
    EXPECT_EQ(m.mesh.triangle_count(), 2u);
    EXPECT_TRUE(m.warnings.empty());
}

TEST(ObjReader, BadFacesAreSkippedAndCountedTheRestLoads) {
    const LoadedMesh m =
        obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
            "f 1 2 3\n"
            "f 0 2 3\n"         // zero index
            "f 1 2 9\n"         // out of range
            "f 1 -9 3\n"        // negative out of range
            "f 1 x 3\n"         // malformed
            "f 1 2\n"           // too few corners
            "f 1//  2// 4//\n"  // "1//": empty uv and normal fields are allowed
            "f 1 1 2\n");       // degenerate
    EXPECT_EQ(m.mesh.triangle_count(), 2u);
    EXPECT_TRUE(has_warning(m, "1 faces skipped: index 0"));
    EXPECT_TRUE(has_warning(m, "2 faces skipped: index out of range"));
    EXPECT_TRUE(has_warning(m, "malformed index"));
    EXPECT_TRUE(has_warning(m, "fewer than 3 corners"));
    EXPECT_TRUE(has_warning(m, "degenerate"));
}

TEST(ObjReader, HardEdgedNormalsStayHard) {
    // Two faces of a cube sharing an edge, each with its own normal.
    const LoadedMesh m =
        obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 -1\nv 1 1 -1\n"
            "vn 0 0 1\nvn 1 0 0\n"
            "f 1//1 2//1 3//1 4//1\nf 2//2 5//2 6//2 3//2\n");
    ASSERT_EQ(m.mesh.triangle_count(), 4u);
    for (std::size_t t = 0; t < 4; ++t) {
        const glm::vec3 expected = t < 2 ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
        for (int k = 0; k < 3; ++k) EXPECT_EQ(m.mesh.normals[m.mesh.indices[3 * t + k]], expected);
    }
    EXPECT_EQ(m.mesh.positions.size(), 8u);  // the shared edge's two vertices are split
}

TEST(ObjReader, RefusesWhatIsNotAnObj) {
    EXPECT_THROW(obj(""), Error);
    EXPECT_THROW(obj("hello world\n"), Error);
    EXPECT_THROW(obj(std::string("v 0 0 0\0\x01\x02garbage", 17)), Error);
    // UTF-16LE "v 0 0 0".
    EXPECT_THROW(obj(std::string("\xFF\xFEv\0 \0"
                                 "0\0",
                                 8)),
                 Error);
    try {
        obj("v 0 0 0\nv 1 0 0\nf 1 2\n");  // a face, of too few corners
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no drawable faces"), std::string::npos);
    }
}

TEST(ObjReader, MtlMaterialsTexturesAndResolution) {
    test::TempDir dir;
    dir.write("tex/keep", "");
    write_png(dir.file("tex/stone.png"), Image8{2, 2, std::vector<std::uint8_t>(16, 200)});
    dir.write("scene.mtl",
              "newmtl rock\nKd 0.5 0.25 1\nKs 0.2 0.4 0.6\nNs 64\n"
              "map_Kd -s 2 2 1 -o 0.5 0.5 -bm 0.3 .\\tex\\stone.png\n"
              "newmtl moss\nKd 0.1 0.9 0.1\nmap_Kd missing.png\n");
    const std::string path =
        dir.write("scene.obj",
                  "mtllib scene.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                  "usemtl rock\nf 1 2 3\nusemtl moss\nf 2 4 3\nusemtl nowhere\nf 1 2 4\n");
    const LoadedMesh m = load_mesh(path);
    ASSERT_EQ(m.mesh.triangle_count(), 3u);
    ASSERT_EQ(m.mesh.groups.size(), 3u);
    const Material& rock = m.mesh.materials[m.mesh.groups[0].material];
    EXPECT_EQ(rock.name, "rock");
    EXPECT_EQ(rock.baseColor, glm::vec3(0.5f, 0.25f, 1.0f));
    EXPECT_NEAR(rock.specularIntensity, 0.4f, 1e-6f);
    EXPECT_EQ(rock.specularPower, 64.0f);
    EXPECT_EQ(rock.texturePath, dir.file("tex/stone.png"));
    ASSERT_TRUE(rock.texture);
    EXPECT_EQ(rock.texture->width, 2);
    EXPECT_FALSE(rock.textureMissing);
    const Material& moss = m.mesh.materials[m.mesh.groups[1].material];
    EXPECT_TRUE(moss.textureMissing);
    ASSERT_TRUE(moss.texture);  // the checker
    EXPECT_EQ(texel(*moss.texture, 0), glm::vec3(1, 0, 1));
    EXPECT_EQ(m.texturesMissing.size(), 1u);
    EXPECT_TRUE(has_warning(m, "missing.png"));
    EXPECT_TRUE(has_warning(m, "usemtl of a material no MTL defines"));
}

TEST(ObjReader, MissingMtlWarnsAndUsesTheDefaultMaterial) {
    test::TempDir dir;
    const std::string path =
        dir.write("a.obj", "mtllib nothere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const LoadedMesh m = load_mesh(path);
    EXPECT_EQ(m.mesh.triangle_count(), 1u);
    EXPECT_TRUE(has_warning(m, "nothere.mtl not found"));
}

TEST(MeshFiles, RefusesMissingEmptyDirectoryAndUnknownFormats) {
    test::TempDir dir;
    EXPECT_THROW(load_mesh(dir.file("none.obj")), Error);
    EXPECT_THROW(load_mesh(dir.write("empty.obj", "")), Error);
    EXPECT_THROW(load_mesh(dir.write("x.fbx", "v 0 0 0")), Error);
    std::filesystem::create_directories(dir.file("folder.obj"));
    EXPECT_THROW(load_mesh(dir.file("folder.obj")), Error);
}

// A load on another thread reports progress and stops when asked.
std::string many_triangles(int count) {
    std::string text;
    for (int i = 0; i < count; ++i) {
        const std::string x = std::to_string(i);
        text += "v " + x + " 0 0\nv " + x + " 1 0\nv " + x + " 0 1\nf -3 -2 -1\n";
    }
    return text;
}

TEST(ObjProgress, ReachesTheEndOfTheFile) {
    LoadProgress progress;
    const LoadedMesh m = parse_obj(many_triangles(5000), "", "big.obj", &progress);
    EXPECT_EQ(m.mesh.indices.size(), 15000u);
    EXPECT_GT(progress.fraction.load(), 0.9f);
    EXPECT_LE(progress.fraction.load(), 1.0f);
}

TEST(ObjProgress, CancelStopsTheLoadWithAMessage) {
    LoadProgress progress;
    progress.cancel = true;
    try {
        parse_obj(many_triangles(5000), "", "big.obj", &progress);
        FAIL() << "a cancelled load returned a mesh";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("big.obj: loading cancelled"), std::string::npos);
    }
}

}  // namespace
}  // namespace stone
