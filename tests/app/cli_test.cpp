// stonelab-cli and stone-circle-gen end to end, as a user runs them.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#if defined(__linux__)
#include <sched.h>
#endif

#include "stone/assets/image_io.h"
#include "temp_dir.h"

namespace {

struct CliResult {
    int status;
    std::string out;
    std::string err;
};

CliResult run(const std::string& args) {
    stone::test::TempDir dir;
    const std::string cmd =
        std::string(STONE_CLI) + " " + args + " >" + dir.file("out") + " 2>" + dir.file("err");
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, stone::test::read_file(dir.file("out")),
            stone::test::read_file(dir.file("err"))};
}

TEST(Cli, RendersTheBuiltinSceneToAPngOfTheRightSize) {
    stone::test::TempDir dir;
    const CliResult r = run("render --size 320x200 --out " + dir.file("a.png"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("triangles in"), std::string::npos);
    const stone::Texture t = stone::load_texture(dir.file("a.png"));
    EXPECT_EQ(t.width, 320);
    EXPECT_EQ(t.height, 200);
    // Not a blank image: the stones are brighter than the sky.
    float brightest = 0.0f;
    for (std::size_t i = 0; i < t.texels.size(); ++i) {
        const glm::vec3 c = stone::texel(t, i);
        brightest = std::max(brightest, c.x + c.y + c.z);
    }
    EXPECT_GT(brightest, 1.0f);
}

TEST(Cli, EveryViewAndShadingModelRenders) {
    stone::test::TempDir dir;
    for (const char* view :
         {"color", "normals", "depth", "overdraw", "lighting", "uv", "setup", "bins"}) {
        const CliResult r =
            run(std::string("render --size 64x48 --view ") + view + " --out " + dir.file("v.png"));
        EXPECT_EQ(r.status, 0) << view << ": " << r.err;
    }
    for (const char* model : {"flat", "gouraud", "phong", "pbr"}) {
        const CliResult r = run(std::string("render --size 64x48 --shading ") + model + " --out " +
                                dir.file("m.png"));
        EXPECT_EQ(r.status, 0) << model << ": " << r.err;
    }
}

// A usage error (a malformed, missing or unknown option or command) exits 2, a failure while
// running (a file that cannot be read or written, a camera the renderer refuses) 1.
TEST(Cli, FailsCleanlyOnBadArguments) {
    stone::test::TempDir dir;
    const std::string out = " --out " + dir.file("x.png");
    for (const auto& [args, status] :
         std::vector<std::pair<std::string, int>>{{"render", 2},
                                                  {"render --size 0x10" + out, 2},
                                                  {"render --size axb" + out, 2},
                                                  {"render --shading toon" + out, 2},
                                                  {"render --view sideways" + out, 2},
                                                  {"render --fov" + out, 2},
                                                  {"render --eye 1,2" + out, 2},
                                                  {"render --fov nan" + out, 2},
                                                  {"render --bogus" + out, 2},
                                                  {"frobnicate", 2},
                                                  {"info", 2},
                                                  {"compare " + dir.file("x.png"), 2},
                                                  {"render --near -1" + out, 1},
                                                  {"render --mesh /nonexistent.obj" + out, 1},
                                                  {"render --scene /nonexistent.json" + out, 1},
                                                  {"info /nonexistent.obj", 1},
                                                  {"render --out /nonexistent-dir/x.png", 1},
                                                  {"render --gl --view depth" + out, 2}}) {
        const CliResult r = run(args);
        EXPECT_EQ(r.status, status) << args << " -> " << r.err;
        EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << " -> " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << " -> " << r.err;
    }
}

// --gl draws through OpenGL, which needs an X display: without one it says so and writes
// nothing (a DISPLAY that names no server: gl_tests).
TEST(Cli, GlWithoutADisplayIsAClearError) {
    stone::test::TempDir dir;
    const std::string cmd = std::string("env -u DISPLAY ") + STONE_CLI + " render --gl --out " +
                            dir.file("x.png") + " 2>" + dir.file("err");
    const int raw = std::system(cmd.c_str());
    EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 1);
    const std::string err = stone::test::read_file(dir.file("err"));
    EXPECT_EQ(err.rfind("error: OpenGL needs a display: DISPLAY is not set", 0), 0u) << err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}

TEST(Cli, InfoDescribesAMesh) {
    const CliResult r = run(std::string("info --json ") + STONE_ASSETS + "/stone_circle.obj");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["triangles"].get<int>(), 500);
    EXPECT_GT(j["vertices"].get<int>(), 500);
    EXPECT_EQ(j["materials"].size(), 2u);
    EXPECT_TRUE(j["textures"][0]["found"].get<bool>());
    EXPECT_TRUE(j["warnings"].empty());
    EXPECT_TRUE(j["normals_from_file"].get<bool>());
    EXPECT_NEAR(j["bounds"]["max"][1].get<double>(), 0.92, 0.05);
}

// glTF reads wherever a mesh does: info, and render --mesh (Debian's assimp-testmodels).
TEST(Cli, InfoAndRenderReadGltf) {
    const std::string glb =
        "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
    const CliResult info = run("info --json " + glb);
    ASSERT_EQ(info.status, 0) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    EXPECT_EQ(j["triangles"], 12);
    EXPECT_TRUE(j["textures"][0]["found"].get<bool>());
    stone::test::TempDir dir;
    const CliResult r =
        run("render --size 160x120 --mesh " + glb + " --out " + dir.file("box.png"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(stone::load_texture(dir.file("box.png")).width, 160);
    const CliResult bad =
        run("info /usr/share/assimp/models/glTF2/RecursiveNodes/RecursiveNodes.gltf");
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err.rfind("error: ", 0), 0u) << bad.err;
}

// A point cloud (MeshLab's, vertices and normals, no faces) renders, its points as big as asked.
TEST(Cli, PointCloudsRenderWithThePointSize) {
    const std::string cloud = "/usr/share/assimp/models/OBJ/point_cloud.obj";
    const CliResult info = run("info --json " + cloud);
    ASSERT_EQ(info.status, 0) << info.err;
    EXPECT_EQ(nlohmann::json::parse(info.out)["points"], 3);
    stone::test::TempDir dir;
    std::size_t lit[2] = {0, 0};
    int k = 0;
    for (const char* size : {"2", "12"}) {
        const std::string out = dir.file(std::string("p") + size + ".png");
        const CliResult r = run(std::string("render --size 320x200 --no-stars --point-size ") +
                                size + " --mesh " + cloud + " --out " + out);
        ASSERT_EQ(r.status, 0) << r.err;
        const stone::Texture t = stone::load_texture(out);
        for (std::size_t i = 0; i < t.texels.size(); ++i) {
            const glm::vec3 c = stone::texel(t, i);
            lit[k] += c.x + c.y + c.z > 0.3f;
        }
        ++k;
    }
    EXPECT_GT(lit[0], 0u);
    EXPECT_GT(lit[1], lit[0] * 10);
    EXPECT_EQ(run("render --point-size 0 --out x.png").status, 2);
}

TEST(Cli, InspectExplainsThePixelRenderWrites) {
    stone::test::TempDir dir;
    for (const char* model : {"flat", "gouraud", "phong", "pbr"}) {
        const std::string options = std::string(" --size 320x180 --shading ") + model;
        ASSERT_EQ(run("render" + options + " --out " + dir.file("m.png")).status, 0);
        const stone::Texture image = stone::load_texture(dir.file("m.png"));
        int surfaces = 0;
        for (const auto& [x, y] : {std::pair{160, 120}, {40, 150}, {250, 100}, {5, 5}}) {
            const CliResult r = run("inspect --json --x " + std::to_string(x) + " --y " +
                                    std::to_string(y) + options);
            ASSERT_EQ(r.status, 0) << r.err;
            const nlohmann::json j = nlohmann::json::parse(r.out);
            const std::size_t i = std::size_t(y) * 320 + std::size_t(x);
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(j["color"][c].get<int>(), int(image.texels[i] >> (8 * c) & 0xFF))
                    << model << " " << x;
            if (!j["surface"].get<bool>()) {
                EXPECT_FALSE(j.contains("position"));
                continue;
            }
            ++surfaces;
            EXPECT_EQ(j["fragment_color"], j["color"]);
            const glm::vec3 n(j["normal"][0], j["normal"][1], j["normal"][2]);
            EXPECT_NEAR(glm::length(n), 1.0f, 1e-4f);
            ASSERT_FALSE(j["lights"].empty());
            for (const auto& l : j["lights"]) {
                for (const char* key :
                     {"type", "n_dot_l", "attenuation", "cone", "n_dot_h", "diffuse", "specular"})
                    EXPECT_TRUE(l.contains(key)) << key;
                EXPECT_GE(l["n_dot_l"].get<float>(), 0.0f);
                EXPECT_LE(l["n_dot_l"].get<float>(), 1.0f);
            }
        }
        EXPECT_GE(surfaces, 2) << model;
    }
    const CliResult text = run("inspect --size 320x180 --x 160 --y 120");
    ASSERT_EQ(text.status, 0) << text.err;
    EXPECT_NE(text.out.find("N.L"), std::string::npos);
    for (const std::string& args :
         {std::string("inspect --x 10"), std::string("inspect --y 3"),
          std::string("inspect --size 64x48 --x 64 --y 0"), std::string("inspect --x -1 --y 0")}) {
        const CliResult r = run(args);
        EXPECT_NE(r.status, 0) << args;
        EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << " -> " << r.err;
    }
}

// cmake --install puts the binaries and the assets under a prefix; the installed binaries find
// the assets beside themselves, from any working folder.
TEST(Install, TheInstalledBinariesFindTheirAssetsFromAnywhere) {
    stone::test::TempDir dir;
    const std::string prefix = dir.file("prefix");
    const std::string install = std::string(STONE_CMAKE) + " --install " + STONE_BUILD_DIR +
                                " --prefix " + prefix + " >" + dir.file("log") + " 2>&1";
    ASSERT_EQ(std::system(install.c_str()), 0) << stone::test::read_file(dir.file("log"));
    const std::string assets = prefix + "/share/raster-surface-stone/assets";
    EXPECT_TRUE(std::filesystem::is_regular_file(assets + "/stone_circle.json"));
    const std::string cli = prefix + "/bin/stonelab-cli";
    const auto run_installed = [&](const std::string& args) {
        const std::string cmd = "cd / && " + cli + " " + args + " >" + dir.file("out") + " 2>&1";
        const int raw = std::system(cmd.c_str());
        return std::pair{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1,
                         stone::test::read_file(dir.file("out"))};
    };
    const auto [status, version] = run_installed("--version");
    ASSERT_EQ(status, 0) << version;
    EXPECT_NE(version.find("assets: " + assets), std::string::npos) << version;
    const auto [rendered, out] = run_installed("render --size 64x48 --out " + dir.file("a.png"));
    EXPECT_EQ(rendered, 0) << out;
    EXPECT_EQ(stone::load_texture(dir.file("a.png")).width, 64);
    // The build tree's own binary uses the source tree's assets.
    const CliResult own = run("--version");
    EXPECT_NE(own.out.find(std::string("assets: ") + STONE_ASSETS), std::string::npos) << own.out;
}

TEST(StoneCircleGenerator, CommittedAssetsAreItsOutput) {
    stone::test::TempDir dir;
    const std::string cmd = std::string(STONE_GEN) + " " + dir.path() + " >/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    for (const char* name :
         {"stone_circle.obj", "stone_circle.mtl", "stone_circle.json", "stone.png"}) {
        EXPECT_EQ(stone::test::read_file(dir.file(name)),
                  stone::test::read_file(std::string(STONE_ASSETS) + "/" + name))
            << name << " differs: rerun build/bin/stone-circle-gen assets";
    }
}

}  // namespace

// Nothing lost on write: an output that cannot be written whole is an error, and an existing
// file is left as it was (a file size limit stands in for a full disk).
TEST(Cli, AFailedWriteIsAnErrorAndKeepsTheOldImage) {
    stone::test::TempDir dir;
    const std::string png = dir.file("old.png");
    ASSERT_EQ(run("render --size 32x32 --out " + png).status, 0);
    const std::string before = stone::test::read_file(png);
    const CliResult full = run("render --size 32x32 --out /dev/full");
    EXPECT_EQ(full.status, 1);
    EXPECT_EQ(full.err, "error: cannot write /dev/full: not a regular file\n");
    const std::string cmd = "sh -c 'ulimit -f 4; exec " + std::string(STONE_CLI) +
                            " render --size 640x360 --out " + png + "' 2>" + dir.file("err");
    const int raw = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 1) << raw;
    EXPECT_NE(stone::test::read_file(dir.file("err")).find("error: cannot write " + png),
              std::string::npos);
    EXPECT_EQ(stone::test::read_file(png), before);
}

TEST(Cli, BenchPrintsTheDocumentedJson) {
    const CliResult r = run("bench --size 160x90 --frames 3 --warmup 1 --threads 2 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* key : {"median_ms", "min_ms", "max_ms", "frames", "threads", "triangles",
                            "size", "stages_median_ms", "peak_rss_mb", "cpu", "vendor", "compiler",
                            "memset_ms", "core_round_trip_ns", "cpu_probe_ms"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_NE(j["cpu"].get<std::string>().find("family"), std::string::npos) << j["cpu"];
    EXPECT_NE(j["compiler"].get<std::string>(), "unknown");
    // The floor is timed: 16 bytes a pixel cost more than the 4 of the 8-bit image.
    EXPECT_GT(j["memset_ms"]["image"].get<double>(), 0.0);
    EXPECT_GT(j["memset_ms"]["floats"].get<double>(), j["memset_ms"]["image"].get<double>());
    // And on both threads at once (timed: the host's noise makes its ratio to one thread's
    // anything from about 1 to 2).
    EXPECT_GT(j["memset_ms"]["floats_all_threads"].get<double>(), 0.0);
    EXPECT_LT(j["memset_ms"]["floats_all_threads"].get<double>(), 1000.0);
    // A cache line between two CPUs takes tens to hundreds of nanoseconds each way; 0 says the
    // probe got no answer (one CPU, or the other thread starved by a busy machine).
    const double trip = j["core_round_trip_ns"];
    EXPECT_TRUE(trip == 0.0 || (trip > 10.0 && trip < 1e7)) << trip;
    // One timing per CPU this process may run on (Linux pins a thread to each), none twice.
    std::set<int> cpus;
    for (const nlohmann::json& c : j["cpu_probe_ms"]) {
        EXPECT_TRUE(cpus.insert(c["cpu"].get<int>()).second) << c;
        EXPECT_GT(c["ms"].get<double>(), 0.0) << c;
        EXPECT_LT(c["ms"].get<double>(), 1000.0) << c;
    }
#if defined(__linux__)
    // As many as a thread here can be pinned to (all of the affinity mask, unless refused).
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
    std::size_t pinnable = 0;
    std::thread([&] {
        for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
            if (!CPU_ISSET(cpu, &allowed)) continue;
            cpu_set_t one;
            CPU_ZERO(&one);
            CPU_SET(cpu, &one);
            if (sched_setaffinity(0, sizeof one, &one) == 0) ++pinnable;
        }
    }).join();
    EXPECT_EQ(cpus.size(), pinnable);
#endif
    EXPECT_EQ(j["frames"], 3);
    EXPECT_EQ(j["threads"], 2);
    EXPECT_EQ(j["triangles"], 1132);
    EXPECT_EQ(j["size"], nlohmann::json::array({160, 90}));
    EXPECT_LE(j["min_ms"].get<double>(), j["median_ms"].get<double>());
    EXPECT_LE(j["median_ms"].get<double>(), j["max_ms"].get<double>());
    EXPECT_GT(j["stages_median_ms"]["raster"].get<double>(), 0.0);
}

TEST(Cli, BenchSphereHasTheAskedTriangleCount) {
    const CliResult r = run("bench --sphere 20000 --size 160x90 --frames 1 --warmup 0 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto triangles = nlohmann::json::parse(r.out)["triangles"].get<double>();
    EXPECT_NEAR(triangles, 20000.0, 1000.0);
    EXPECT_EQ(run("bench --sphere 3").status, 2);
    // The fast preset draws a quarter of the triangles (decimated) where that leaves at least 4
    // drawn pixels a triangle (here 640x360 of them), a sixteenth at the most in a small image
    // (80x45), unless --lod says otherwise.
    const auto triangles_of = [](const std::string& options) {
        const CliResult b =
            run("bench --sphere 20000 --size 160x90 --frames 1 --warmup 0 --json " + options);
        EXPECT_EQ(b.status, 0) << options << ": " << b.err;
        return nlohmann::json::parse(b.out)["triangles"].get<double>();
    };
    EXPECT_NEAR(triangles_of("--preset fast --size 1280x720"), 5000.0, 500.0);
    EXPECT_NEAR(triangles_of("--preset fast"), 1250.0, 150.0);
    EXPECT_NEAR(triangles_of("--preset fast --lod 1"), triangles, 1.0);
    EXPECT_NEAR(triangles_of("--lod 0.5 --preset fast"), 10000.0, 1000.0);
}

// Determinism: the same scene gives the same bytes run after run, whatever the thread count.
TEST(Cli, SameBytesRunAfterRunAndForAnyThreadCount) {
    stone::test::TempDir dir;
    std::string first;
    for (const char* threads : {"1", "2", "2", "5"}) {
        const std::string out = dir.file(std::string("t") + threads + ".png");
        ASSERT_EQ(run(std::string("render --size 320x180 --shading pbr --time 1.3 --threads ") +
                      threads + " --out " + out)
                      .status,
                  0);
        const std::string bytes = stone::test::read_file(out);
        ASSERT_GT(bytes.size(), 1000u);
        if (first.empty()) first = bytes;
        EXPECT_EQ(bytes, first) << threads << " threads";
    }
}

// A scene file's settings section is how render draws it; an option given on the command line
// wins over the file.
TEST(Cli, RenderTakesTheScenesSettingsAndOptionsOverrideThem) {
    stone::test::TempDir dir;
    nlohmann::json scene = nlohmann::json::parse(
        stone::test::read_file(std::string(STONE_ASSETS) + "/stone_circle.json"));
    scene["mesh"] = std::string(STONE_ASSETS) + "/stone_circle.obj";
    scene["settings"] = {{"render_scale", 0.25}, {"filter", "nearest"}};
    const std::string file = dir.file("scene.json");
    std::ofstream(file) << scene.dump();
    auto render = [&](const std::string& options, const std::string& name) {
        const CliResult r = run("render --size 320x180 " + options + " --out " + dir.file(name));
        EXPECT_EQ(r.status, 0) << options << ": " << r.err;
        return stone::test::read_file(dir.file(name));
    };
    const std::string fromFile = render("--scene " + file, "file.png");
    EXPECT_EQ(fromFile, render("--render-scale 0.25 --filter nearest", "flags.png"));
    EXPECT_NE(fromFile, render("", "plain.png"));
    EXPECT_EQ(render("--scene " + file + " --render-scale 1 --filter bilinear", "over.png"),
              stone::test::read_file(dir.file("plain.png")));
}

TEST(Cli, CompareScoresTwoRendersAndRefusesMismatchedSizes) {
    stone::test::TempDir dir;
    ASSERT_EQ(run("render --size 160x90 --out " + dir.file("a.png")).status, 0);
    ASSERT_EQ(run("render --size 160x90 --filter nearest --out " + dir.file("b.png")).status, 0);
    ASSERT_EQ(run("render --size 90x90 --out " + dir.file("c.png")).status, 0);
    const CliResult same = run("compare --json " + dir.file("a.png") + " " + dir.file("a.png"));
    ASSERT_EQ(same.status, 0) << same.err;
    EXPECT_TRUE(nlohmann::json::parse(same.out)["psnr_db"].is_null());
    const CliResult differ = run("compare --json --heatmap " + dir.file("h.png") + " " +
                                 dir.file("a.png") + " " + dir.file("b.png"));
    ASSERT_EQ(differ.status, 0) << differ.err;
    const nlohmann::json j = nlohmann::json::parse(differ.out);
    EXPECT_GT(j["max_abs_error"].get<double>(), 0.0);
    EXPECT_GT(j["psnr_db"].get<double>(), 20.0);
    EXPECT_GT(j["flip_mean"].get<double>(), 0.0);
    EXPECT_EQ(stone::load_texture(dir.file("h.png")).width, 160);
    const CliResult mismatch = run("compare " + dir.file("a.png") + " " + dir.file("c.png"));
    EXPECT_EQ(mismatch.status, 1);
    EXPECT_NE(mismatch.err.find("error: images differ in size"), std::string::npos);

    // Bounds: the figures still print; an image outside a bound exits 1 naming it, inside 0.
    const double flip = j["flip_mean"].get<double>(), psnr = j["psnr_db"].get<double>();
    const std::string ab = " " + dir.file("a.png") + " " + dir.file("b.png");
    const auto bounded = [&](const std::string& bounds) { return run("compare" + bounds + ab); };
    const CliResult tooBlurry = bounded(" --max-flip " + std::to_string(flip * 0.5));
    EXPECT_EQ(tooBlurry.status, 1);
    EXPECT_NE(tooBlurry.out.find("mean FLIP"), std::string::npos);
    EXPECT_NE(tooBlurry.err.find("above --max-flip"), std::string::npos) << tooBlurry.err;
    const CliResult tooNoisy = bounded(" --min-psnr " + std::to_string(psnr + 1.0));
    EXPECT_EQ(tooNoisy.status, 1);
    EXPECT_NE(tooNoisy.err.find("below --min-psnr"), std::string::npos) << tooNoisy.err;
    EXPECT_EQ(bounded(" --max-flip " + std::to_string(flip * 2.0) + " --min-psnr " +
                      std::to_string(psnr - 1.0))
                  .status,
              0);
    EXPECT_EQ(bounded(" --max-flip 2").status, 2);
    EXPECT_EQ(bounded(" --min-psnr abc").status, 2);
}

// Every subcommand explains itself: --help prints its own options on stdout and exits 0.
TEST(Cli, EverySubcommandHasItsOwnHelp) {
    for (const auto& [command, option] :
         std::vector<std::pair<std::string, std::string>>{{"render", "--view"},
                                                          {"inspect", "--x"},
                                                          {"bench", "--warmup"},
                                                          {"bench-suite", "--quick"},
                                                          {"soak", "--no-memory-check"},
                                                          {"compare", "--max-flip"},
                                                          {"accuracy", "--rounds"},
                                                          {"info", "--json"}}) {
        const CliResult r = run(command + " --help");
        EXPECT_EQ(r.status, 0) << command << ": " << r.err;
        EXPECT_NE(r.out.find("stonelab-cli " + command), std::string::npos) << r.out;
        EXPECT_NE(r.out.find(option), std::string::npos) << command << ": " << r.out;
    }
    const CliResult top = run("--help");
    EXPECT_EQ(top.status, 0);
    EXPECT_NE(top.out.find("bench-suite"), std::string::npos) << top.out;
    const CliResult bare = run("");
    EXPECT_EQ(bare.status, 2);
    EXPECT_NE(bare.err.find("render"), std::string::npos) << bare.err;
}

// Options apply in the order given: a later one overrides an earlier one and a preset.
TEST(Cli, ALaterOptionOverridesAnEarlierOneAndAPreset) {
    stone::test::TempDir dir;
    const auto render = [&](const std::string& options, const std::string& name) {
        const CliResult r = run("render " + options + " --out " + dir.file(name));
        EXPECT_EQ(r.status, 0) << options << ": " << r.err;
        return stone::test::read_file(dir.file(name));
    };
    EXPECT_EQ(render("--size 32x16 --size 64x36", "a.png"), render("--size 64x36", "b.png"));
    const std::string preset = render("--size 64x36 --preset balanced", "c.png");
    EXPECT_EQ(render("--size 64x36 --filter nearest --preset balanced", "d.png"), preset);
    EXPECT_NE(render("--size 64x36 --preset balanced --filter nearest", "e.png"), preset);
    const std::string fast = render("--size 64x36 --preset fast", "f.png");
    EXPECT_EQ(render("--size 64x36 --shading phong --preset fast", "g.png"), fast);
    EXPECT_NE(render("--size 64x36 --preset fast --shading phong", "h.png"), fast);
}

// The ladder end to end at a small size: every rung of every scene in the JSON with the
// documented keys, the exact preset within its bar, and the plot and heatmaps on disk.
TEST(Cli, AccuracyWritesTheTablePlotsAndHeatmaps) {
    stone::test::TempDir dir;
    const CliResult r =
        run("accuracy --json --size 128x72 --frames 1 --rounds 3 --out " + dir.path());
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["rungs"].size(), 45u);  // 15 rungs on 3 scenes
    EXPECT_EQ(j["rounds"], 3);
    // Where it was timed, as bench says it.
    EXPECT_NE(j["cpu"].get<std::string>().find("family"), std::string::npos) << j["cpu"];
    EXPECT_FALSE(j["compiler"].get<std::string>().empty());
    EXPECT_EQ(j["threads"].get<int>(), int(std::max(1u, std::thread::hardware_concurrency())));
    EXPECT_GE(j["core_round_trip_ns"].get<double>(), 0.0);
    EXPECT_TRUE(j["cpu_probe_ms"].is_array());
    int exact = 0;
    for (const nlohmann::json& rung : j["rungs"]) {
        for (const char* key : {"name", "median_ms", "p25_ms", "p75_ms", "psnr_db", "max_abs_error",
                                "flip_mean", "within_noise_of", "triangles"})
            EXPECT_TRUE(rung.contains(key)) << key;
        // The interval holds the median.
        EXPECT_LE(rung["p25_ms"].get<double>(), rung["median_ms"].get<double>());
        EXPECT_LE(rung["median_ms"].get<double>(), rung["p75_ms"].get<double>());
        const std::string stem =
            dir.file(rung["scene"].get<std::string>() + "-" + rung["name"].get<std::string>());
        EXPECT_TRUE(std::filesystem::exists(stem + "-flip.png")) << stem;
        // The speed-up is balanced's time over this rung's, round by round.
        const nlohmann::json& up = rung["speedup_vs_balanced"];
        EXPECT_LE(up["p25"].get<double>(), up["median"].get<double>());
        EXPECT_LE(up["median"].get<double>(), up["p75"].get<double>());
        if (rung["name"] == "balanced") {
            EXPECT_EQ(up["median"].get<double>(), 1.0);
        }
        if (rung["name"] == "exact") {
            ++exact;
            EXPECT_TRUE(rung["psnr_db"].is_null() || rung["psnr_db"].get<double>() >= 48.0);
            EXPECT_LE(rung["flip_mean"].get<double>(), 0.01);
        }
    }
    EXPECT_EQ(exact, 3);
    // A rung is dominated only by a more accurate one faster beyond both intervals; "within
    // noise" names a more accurate one whose interval reaches its own.
    const auto find = [&](const nlohmann::json& of, const nlohmann::json& name) {
        for (const nlohmann::json& rung : j["rungs"])
            if (rung["scene"] == of["scene"] && rung["name"] == name) return rung;
        ADD_FAILURE() << "no rung " << name;
        return nlohmann::json{};
    };
    for (const nlohmann::json& a : j["rungs"]) {
        if (!a["dominated_by"].is_null()) {
            const nlohmann::json b = find(a, a["dominated_by"]);
            EXPECT_LT(b["flip_mean_vs_supersampled"].get<double>(),
                      a["flip_mean_vs_supersampled"].get<double>());
            EXPECT_LT(b["p75_ms"].get<double>(), a["p25_ms"].get<double>());
        }
        if (!a["within_noise_of"].is_null()) {
            const nlohmann::json b = find(a, a["within_noise_of"]);
            EXPECT_LT(b["flip_mean_vs_supersampled"].get<double>(),
                      a["flip_mean_vs_supersampled"].get<double>());
            EXPECT_GE(b["p75_ms"].get<double>(), a["p25_ms"].get<double>());
        }
    }
    for (const char* scene : {"stone-circle", "sphere-close-light", "textured-model"})
        EXPECT_EQ(stone::load_texture(dir.file(std::string(scene) + "-pareto.png")).width, 720);
    // The triangles each rung drew: fast the mesh decimated to a quarter (as far as its seams let
    // it), or a sixteenth for the 80k sphere, whose quarter would be under a pixel each in fast's
    // 64x36.
    const auto triangles = [&](const char* scene, const char* name) {
        return find(nlohmann::json{{"scene", scene}}, name)["triangles"].get<double>();
    };
    for (const char* scene : {"stone-circle", "textured-model"}) {
        EXPECT_LT(triangles(scene, "fast"), triangles(scene, "balanced")) << scene;
        EXPECT_EQ(triangles(scene, "fast"), triangles(scene, "lod-25%")) << scene;
    }
    EXPECT_NEAR(triangles("sphere-close-light", "fast"),
                triangles("sphere-close-light", "balanced") / 16.0, 1000.0);
    const std::string md = stone::test::read_file(dir.file("accuracy.md"));
    EXPECT_NE(md.find("| gouraud |"), std::string::npos);
    EXPECT_NE(md.find("| scale-25% |"), std::string::npos);
    EXPECT_NE(md.find("| balanced | "), std::string::npos);
    EXPECT_NE(md.find(" | 1.00x (1.00-1.00) | "), std::string::npos);
    EXPECT_NE(md.find("CPU: " + j["cpu"].get<std::string>()), std::string::npos);
}

TEST(Cli, PresetsAndLadderOptionsRender) {
    stone::test::TempDir dir;
    for (const char* opts : {"--preset fast", "--preset exact", "--subpixel-bits 4",
                             "--supersample 2", "--lod 0.5", "--fast-math"}) {
        const CliResult r =
            run(std::string("render --size 64x36 ") + opts + " --out " + dir.file("p.png"));
        EXPECT_EQ(r.status, 0) << opts << r.err;
        EXPECT_EQ(stone::load_texture(dir.file("p.png")).width, 64) << opts;
    }
    for (const char* bad :
         {"--preset turbo", "--subpixel-bits 6", "--supersample 3", "--lod 0", "--lod 2"}) {
        const CliResult r =
            run(std::string("render --size 64x36 ") + bad + " --out " + dir.file("q.png"));
        EXPECT_EQ(r.status, 2) << bad;
        EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << bad << r.err;
    }
}
