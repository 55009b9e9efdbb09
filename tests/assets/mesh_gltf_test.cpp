// glTF 2.0: real files from Debian's assimp-testmodels (the Khronos samples and the package's
// broken ones), and small files written here for what those do not cover (node transforms,
// mirrored nodes, material factors, inputs that are not files).
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <cstring>
#include <glm/geometric.hpp>

#include "stone/assets/mesh_io.h"
#include "stone/model/color.h"
#include "stone/model/error.h"
#include "temp_dir.h"

namespace stone {
namespace {

const std::string kGltf = "/usr/share/assimp/models/glTF2/";

std::string error_of(const std::string& path) {
    try {
        load_mesh(path);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

bool any_warning_has(const LoadedMesh& m, const std::string& text) {
    for (const std::string& w : m.warnings)
        if (w.find(text) != std::string::npos) return true;
    return false;
}

// The same textured box as .gltf with a .bin and a .png beside it, as .gltf with both embedded
// (data URIs) and as .glb: one mesh, its texture found every time.
TEST(Gltf, TheTexturedBoxIsTheSameInEveryEncoding) {
    for (const char* file :
         {"BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-glTF-Embedded/BoxTextured.gltf",
          "BoxTextured-glTF-Binary/BoxTextured.glb"}) {
        const LoadedMesh m = load_mesh(kGltf + file);
        EXPECT_EQ(m.mesh.triangle_count(), 12u) << file;
        EXPECT_TRUE(m.mesh.normalsFromFile) << file;
        EXPECT_TRUE(m.mesh.uvsFromFile) << file;
        const Bounds b = compute_bounds(m.mesh);
        EXPECT_NEAR(b.min.x, -0.5f, 1e-6f) << file;
        EXPECT_NEAR(b.max.y, 0.5f, 1e-6f) << file;
        ASSERT_EQ(m.mesh.materials.size(), 1u) << file;
        const Material& mat = m.mesh.materials[0];
        ASSERT_TRUE(mat.texture) << file;
        EXPECT_FALSE(mat.textureMissing) << file;
        EXPECT_EQ(mat.texture->width, 211) << file;  // CesiumLogoFlat.png
        // Its factors: metallic 0, roughness 1 (a dielectric); glTF's v runs down the image.
        EXPECT_EQ(mat.metallic, 0.0f) << file;
        EXPECT_EQ(mat.roughness, 1.0f) << file;
        for (const glm::vec2& uv : m.mesh.uvs) {
            EXPECT_GE(uv.y, 0.0f) << file;
            EXPECT_LE(uv.y, 1.0f) << file;
        }
        EXPECT_NO_THROW(validate_mesh(m.mesh)) << file;
    }
}

TEST(Gltf, MetallicRoughnessTexturesAreRead) {
    const LoadedMesh m = load_mesh(kGltf + "BoxTexcoords-glTF/boxTexcoords.gltf");
    ASSERT_FALSE(m.mesh.materials.empty());
    EXPECT_TRUE(m.mesh.materials[0].metallicRoughnessTexture);
}

// A file of POINTS primitives is a point cloud (the Khronos asset generator's points sample).
TEST(Gltf, PointPrimitivesAloneAreAPointCloud) {
    const LoadedMesh m =
        load_mesh(kGltf + "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf");
    EXPECT_EQ(m.mesh.triangle_count(), 0u);
    EXPECT_GT(m.mesh.points.size(), 100u);
    EXPECT_NO_THROW(validate_mesh(m.mesh));
}

TEST(Gltf, TheEngineSampleKeepsItsNodeTransformsAndMaterials) {
    const LoadedMesh m = load_mesh(kGltf + "2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
    EXPECT_EQ(m.mesh.triangle_count(), 121496u);
    EXPECT_GE(m.mesh.materials.size(), 30u);
    EXPECT_GE(m.mesh.groups.size(), 30u);
}

// The package's broken files: each one a clear error or a warning with what was dropped.
TEST(Gltf, BrokenFilesAreRefusedOrRepairedWithAMessage) {
    const LoadedMesh partial = load_mesh(kGltf + "IndexOutOfRange/IndexOutOfRange.gltf");
    EXPECT_EQ(partial.mesh.triangle_count(), 11u);
    EXPECT_TRUE(any_warning_has(partial, "1 triangles with out-of-range indices dropped"));
    EXPECT_NE(error_of(kGltf + "IndexOutOfRange/AllIndicesOutOfRange.gltf").find("no drawable"),
              std::string::npos);
    EXPECT_NE(error_of(kGltf + "MissingBin/BoxTextured.gltf").find("BoxTextured0.bin"),
              std::string::npos);
    EXPECT_NE(error_of(kGltf + "RecursiveNodes/RecursiveNodes.gltf").find("nest deeper"),
              std::string::npos);
    EXPECT_NE(
        error_of(kGltf + "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb").find("not finite"),
        std::string::npos);
    EXPECT_NE(error_of(kGltf + "draco/2CylinderEngine.gltf").find("not a readable glTF file"),
              std::string::npos);
}

// Three positions of one triangle, as a little-endian float buffer.
std::string triangle_buffer() {
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::string bytes(sizeof v, '\0');
    std::memcpy(bytes.data(), v, sizeof v);
    return bytes;
}

std::string triangle_gltf(const std::string& nodes, const std::string& sceneNodes,
                          const std::string& uri = "tri.bin") {
    return R"({"asset": {"version": "2.0"}, "scene": 0,
      "scenes": [{"nodes": )" +
           sceneNodes + R"(}], "nodes": )" + nodes + R"(,
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 1],
                     "metallicFactor": 0.7, "roughnessFactor": 0.3}}],
      "buffers": [{"uri": ")" +
           uri + R"(", "byteLength": 36}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                     "min": [0, 0, 0], "max": [1, 1, 0]}]})";
}

// Node transforms are baked into the positions (parent times child); a mirrored node keeps its
// triangles facing the way they did (the winding is flipped back).
TEST(Gltf, NodeTransformsAreAppliedAndMirroredNodesKeepTheirFront) {
    test::TempDir dir;
    dir.write("tri.bin", triangle_buffer());
    const std::string path =
        dir.write("scene.gltf", triangle_gltf(R"([{"translation": [10, 0, 0], "children": [1]},
                          {"scale": [2, 2, 2], "mesh": 0},
                          {"scale": [-1, 1, 1], "mesh": 0},
                          {"rotation": [0, 0, 0.7071068, 0.7071068], "mesh": 0}])",
                                              "[0, 2, 3]"));
    const LoadedMesh m = load_mesh(path);
    ASSERT_EQ(m.mesh.triangle_count(), 3u);
    auto corner = [&](std::size_t t, int k) {
        return m.mesh.positions[m.mesh.indices[3 * t + std::size_t(k)]];
    };
    EXPECT_EQ(corner(0, 0), glm::vec3(10, 0, 0));
    EXPECT_EQ(corner(0, 1), glm::vec3(12, 0, 0));
    EXPECT_EQ(corner(0, 2), glm::vec3(10, 2, 0));
    // 90 degrees about z: x goes to y.
    EXPECT_LT(glm::length(corner(2, 1) - glm::vec3(0, 1, 0)), 1e-5f);
    for (std::size_t t = 0; t < 3; ++t) {
        const glm::vec3 n = glm::cross(corner(t, 1) - corner(t, 0), corner(t, 2) - corner(t, 0));
        EXPECT_GT(n.z, 0.0f) << "triangle " << t;  // counter-clockwise seen from +z
        EXPECT_GT(m.mesh.normals[m.mesh.indices[3 * t]].z, 0.99f) << "triangle " << t;
    }
    // The material: the linear base colour factor as a display value, the factors as given, and
    // Blinn-Phong terms that follow them.
    ASSERT_EQ(m.mesh.materials.size(), 1u);
    const Material& mat = m.mesh.materials[0];
    EXPECT_NEAR(mat.baseColor.x, linear_to_srgb(0.5f), 1e-6f);
    EXPECT_NEAR(mat.baseColor.y, linear_to_srgb(0.25f), 1e-6f);
    EXPECT_NEAR(mat.metallic, 0.7f, 1e-6f);
    EXPECT_NEAR(mat.roughness, 0.3f, 1e-6f);
    EXPECT_GT(mat.specularPower, 100.0f);  // a smooth surface: a tight highlight
    EXPECT_GT(mat.specularIntensity, 0.5f);
}

TEST(Gltf, AccessorsOutsideTheirBufferAndBuffersThatAreNotFilesAreRefused) {
    test::TempDir dir;
    dir.write("short.bin", triangle_buffer().substr(0, 20));
    dir.write("tri.bin", triangle_buffer());
    std::string text = triangle_gltf(R"([{"mesh": 0}])", "[0]", "short.bin");
    const std::string shortPath = dir.write("short.gltf", text);
    const std::string shortError = error_of(shortPath);
    EXPECT_NE(shortError.find("short.gltf"), std::string::npos) << shortError;
    EXPECT_NE(
        error_of(dir.write("nonode.gltf", triangle_gltf(R"([{"mesh": 5}])", "[0]"))).find("mesh 5"),
        std::string::npos);
    // A FIFO named as the buffer is refused at once instead of waiting for a writer.
    ASSERT_EQ(mkfifo(dir.file("pipe.bin").c_str(), 0600), 0);
    const std::string fifo =
        error_of(dir.write("fifo.gltf", triangle_gltf(R"([{"mesh": 0}])", "[0]", "pipe.bin")));
    EXPECT_NE(fifo.find("pipe.bin"), std::string::npos) << fifo;
    // Lines alone: nothing to draw.
    EXPECT_NE(error_of(kGltf + "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf")
                  .find("no drawable faces"),
              std::string::npos);
}

}  // namespace
}  // namespace stone
