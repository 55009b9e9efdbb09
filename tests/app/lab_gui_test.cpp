// The lab window end to end, as a person uses it: under its own Xvfb, driven by xdotool, checked
// on screenshots the lab writes (a PNG of the window plus a .json of its layout and state).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/common.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <vector>

#include "stone/assets/image_io.h"
#include "stone/assets/scene_io.h"
#include "temp_dir.h"
#include "xvfb.h"

namespace {

using namespace std::chrono_literals;
using test::spawn;
using test::wait_for;
using test::Xvfb;

struct Shot {
    stone::Texture image;
    nlohmann::json state;

    std::vector<float> rect(const std::string& name) const {
        return state.at("rects").at(name).get<std::vector<float>>();
    }
    glm::vec3 at(int x, int y) const {
        return stone::texel(image, std::size_t(y) * image.width + x);
    }
};

Shot read_shot(const std::string& png) {
    Shot s;
    s.image = stone::load_texture(png);
    std::ifstream in(png + ".json");
    s.state = nlohmann::json::parse(in);
    return s;
}

// Pixels of a named rect (shrunk by 2 px against rounding), for comparisons.
std::vector<glm::vec3> region(const Shot& s, const std::string& name) {
    const std::vector<float> r = s.rect(name);
    std::vector<glm::vec3> out;
    for (int y = int(r[1]) + 2; y < int(r[1] + r[3]) - 2; ++y)
        for (int x = int(r[0]) + 2; x < int(r[0] + r[2]) - 2; ++x) out.push_back(s.at(x, y));
    return out;
}

// The mean of the pixels' channel sums.
double brightness(const std::vector<glm::vec3>& pixels) {
    double sum = 0.0;
    for (const glm::vec3& p : pixels) sum += p.x + p.y + p.z;
    return sum / double(pixels.size());
}

float mean_abs_difference(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    if (a.size() != b.size() || a.empty()) return 1.0f;
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const glm::vec3 d = glm::abs(a[i] - b[i]);
        sum += (d.x + d.y + d.z) / 3.0;
    }
    return float(sum / double(a.size()));
}

std::size_t distinct_colors(const std::vector<glm::vec3>& pixels) {
    std::set<std::uint32_t> seen;
    for (const glm::vec3& p : pixels)
        seen.insert(std::uint32_t(p.x * 255.0f + 0.5f) << 16 |
                    std::uint32_t(p.y * 255.0f + 0.5f) << 8 | std::uint32_t(p.z * 255.0f + 0.5f));
    return seen.size();
}

class LabGui : public ::testing::Test {
  protected:
    void SetUp() override {
        ASSERT_FALSE(xvfb_.display().empty()) << "Xvfb did not start";
        setenv("DISPLAY", xvfb_.display().c_str(), 1);
        setenv("XDG_CONFIG_HOME", dir_.path().c_str(), 1);  // recent files stay in the temp folder
    }

    Xvfb xvfb_;
    stone::test::TempDir dir_;
};

// While the pulse animates, the thumbnails are drawn at most ten times a second; a screenshot
// waits until they show the same frame as the main view. The window paces itself to the
// display's refresh (60 Hz under Xvfb) and reports both frame rates.
TEST_F(LabGui, ThumbnailsCatchUpWithTheShownFrameAndTheWindowKeepsPace) {
    const std::string png = dir_.file("animated.png");
    const pid_t lab =
        spawn({STONE_LAB, "--size", "1280x720", "--frames", "120", "--screenshot", png});
    ASSERT_GT(lab, 0);
    ASSERT_EQ(wait_for(lab), 0);
    const Shot s = read_shot(png);
    EXPECT_GT(s.state["frame_version"].get<int>(), 20);  // the pulse changed every frame
    EXPECT_EQ(s.state["thumbnails_version"], s.state["frame_version"]);
    EXPECT_GT(s.state["shown_fps"].get<double>(), 0.0);
    EXPECT_GT(s.state["window_fps"].get<double>(), 0.0);
    EXPECT_LT(s.state["window_fps"].get<double>(), 65.0);
    EXPECT_LE(s.state["shown_fps"].get<double>(), s.state["window_fps"].get<double>() + 1.0);
}

TEST_F(LabGui, StartsOnTheBuiltinSceneShowingTheOutputAndTheDebugViews) {
    const std::string png = dir_.file("start.png");
    const pid_t lab =
        spawn({STONE_LAB, "--size", "1280x800", "--paused", "--frames", "3", "--screenshot", png});
    ASSERT_GT(lab, 0);
    ASSERT_EQ(wait_for(lab), 0);
    const Shot s = read_shot(png);
    EXPECT_EQ(s.image.width, 1280);
    EXPECT_EQ(s.image.height, 800);
    EXPECT_EQ(s.state["triangles"], 1132);
    EXPECT_EQ(s.state["shading"], "phong");

    // The output: a lit, textured scene, not a flat fill.
    const std::vector<glm::vec3> output = region(s, "viewport_image");
    EXPECT_GT(distinct_colors(output), 2000u);
    std::size_t lit = 0;
    for (const glm::vec3& p : output) lit += (p.x + p.y + p.z) > 0.3f;
    EXPECT_GT(double(lit) / double(output.size()), 0.2);  // the circle fills ~29% of the frame

    // Each debug view shows its own picture of the same frame.
    const char* views[] = {"color",    "normals", "depth", "overdraw",
                           "lighting", "uv",      "setup", "bins"};
    std::vector<std::vector<glm::vec3>> thumbs;
    for (const char* v : views) {
        thumbs.push_back(region(s, std::string("thumb_") + v));
        // The overdraw palette has five colours, bins one per tile, setup 16 shades a class;
        // the others are continuous.
        const std::string name = v;
        const std::size_t least = name == "overdraw"                  ? 4u
                                  : name == "bins" || name == "setup" ? 10u
                                                                      : 50u;
        EXPECT_GE(distinct_colors(thumbs.back()), least) << v;
    }
    // The thumbnails stand in pipeline order, left to right: setup first, the output last.
    const char* order[] = {"setup",    "bins", "overdraw", "normals",
                           "lighting", "uv",   "depth",    "color"};
    for (std::size_t i = 0; i + 1 < std::size(order); ++i)
        EXPECT_LT(s.rect(std::string("thumb_") + order[i])[0],
                  s.rect(std::string("thumb_") + order[i + 1])[0])
            << order[i];
    for (std::size_t a = 0; a < thumbs.size(); ++a)
        for (std::size_t b = a + 1; b < thumbs.size(); ++b)
            EXPECT_GT(mean_abs_difference(thumbs[a], thumbs[b]), 0.02f)
                << views[a] << " vs " << views[b];
    // Overdraw uses its fixed palette: pure blue where one fragment landed.
    std::size_t blue = 0;
    for (const glm::vec3& p : thumbs[3]) blue += p.x < 0.01f && p.y < 0.01f && p.z > 0.99f;
    EXPECT_GT(blue, 100u);
    // Normals of the ground (facing +y) come out as (0.5, 1, 0.5): green dominates.
    std::size_t up = 0;
    for (const glm::vec3& p : thumbs[1]) up += p.y > 0.95f && std::abs(p.x - 0.5f) < 0.1f;
    EXPECT_GT(up, 100u);
}

TEST_F(LabGui, RefusesBadArgumentsAndABadStartingFileWithOneErrorLine) {
    const std::string bad = dir_.write("bad.obj", std::string("\x00\x01garbage\xff", 10));
    const std::string err = dir_.file("err");
    // A usage error exits 2, a file that cannot be opened 1.
    for (const auto& [args, status] : std::vector<std::pair<std::string, int>>{
             {"--size 0x0", 2}, {"--frames 2", 2}, {"'" + bad + "'", 1}, {"--bogus", 2}}) {
        const std::string cmd = std::string(STONE_LAB) + " " + args + " 2>" + err;
        const int raw = std::system(cmd.c_str());
        EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, status) << args;
        std::ifstream in(err);
        std::string line;
        std::getline(in, line);
        EXPECT_EQ(line.rfind("error: ", 0), 0u) << args << ": " << line;
    }
}

// A running lab driven by xdotool: F12 writes a screenshot once the shown frame is current.
class RunningLab {
  public:
    explicit RunningLab(const stone::test::TempDir& dir, bool paused = true,
                        const std::vector<std::string>& extra = {})
        : dir_(dir.path()) {
        std::vector<std::string> args = {STONE_LAB, "--size", "1280x800", "--screenshot",
                                         dir.file("live.png")};
        if (paused) args.push_back("--paused");
        args.insert(args.end(), extra.begin(), extra.end());
        pid_ = spawn(args);
        window_ =
            output("timeout 30 xdotool search --sync --onlyvisible --name '^stonelab$' | head -1");
        xdo("windowfocus " + window_);
    }
    ~RunningLab() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            wait_for(pid_);
        }
    }
    bool ok() const { return pid_ > 0 && !window_.empty(); }
    bool alive() const {
        return pid_ > 0 && kill(pid_, 0) == 0 && waitpid(pid_, nullptr, WNOHANG) == 0;
    }
    const std::string& window() const { return window_; }

    static std::string output(const std::string& cmd) {
        std::string out;
        if (FILE* p = popen(cmd.c_str(), "r")) {
            char buffer[256];
            while (fgets(buffer, sizeof buffer, p)) out += buffer;
            pclose(p);
        }
        while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
        return out;
    }
    // Dear ImGui 1.86 reads key state once per frame, so each key is held for 150 ms.
    void key(const std::string& keys) {
        std::string mods, last = keys;
        if (const std::size_t plus = keys.rfind('+'); plus != std::string::npos) {
            mods = keys.substr(0, plus);
            last = keys.substr(plus + 1);
        }
        std::string cmd = mods.empty() ? "" : "keydown " + mods + " ";
        cmd += "keydown " + last + " sleep 0.15 keyup " + last;
        if (!mods.empty()) cmd += " keyup " + mods;
        xdo(cmd + " sleep 0.15");
    }
    void type(const std::string& text) { xdo("type --delay 30 '" + text + "'"); }
    void xdo(const std::string& args) { std::system(("xdotool " + args).c_str()); }

    // The PNGs F12 has written so far (live-<time>.png beside the --screenshot path).
    std::set<std::string> snapshots() const {
        std::set<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(dir_)) {
            const std::string name = e.path().filename().string();
            if (name.rfind("live-", 0) == 0 && e.path().extension() == ".png")
                names.insert(e.path().string());
        }
        return names;
    }

    // F12, and the new file it writes.
    Shot shot() {
        const std::set<std::string> before = snapshots();
        key("F12");
        for (int i = 0; i < 300; ++i) {
            for (const std::string& png : snapshots())
                if (!before.count(png)) return read_shot(png);
            std::this_thread::sleep_for(100ms);
        }
        ADD_FAILURE() << "F12 wrote no new screenshot within 30 s";
        return {};
    }

  private:
    std::string dir_;
    pid_t pid_ = -1;
    std::string window_;
};

// The accuracy panel: measuring fills a table of the current settings and each preset against the
// reference, the FLIP heatmap replaces the main view, and a preset button sets its settings.
TEST_F(LabGui, AccuracyPanelMeasuresThePresetsAndShowsTheHeatmap) {
    RunningLab lab(dir_);
    ASSERT_TRUE(lab.ok());
    const auto click = [&](const std::vector<float>& r) {
        lab.xdo("mousemove " + std::to_string(int(r[0] + r[2] / 2)) + " " +
                std::to_string(int(r[1] + r[3] / 2)) +
                " sleep 0.1 mousedown 1 sleep 0.15 mouseup 1 "
                "sleep 0.2");
    };
    const Shot start = lab.shot();
    click(start.rect("accuracy_header"));
    const Shot open = lab.shot();
    click(open.rect("accuracy_measure"));
    // The measurement runs off the UI thread; the screenshot waits for it (settled()).
    const Shot measured = lab.shot();
    ASSERT_EQ(measured.state["accuracy"].size(), 4u) << measured.state.dump();
    std::map<std::string, nlohmann::json> rows;
    for (const nlohmann::json& r : measured.state["accuracy"]) rows[r["name"]] = r;
    EXPECT_GE(rows["exact"]["psnr_db"].get<double>(), 48.0);
    EXPECT_LE(rows["exact"]["flip_mean"].get<double>(), 0.01);
    EXPECT_GT(rows["fast"]["flip_mean"].get<double>(), rows["balanced"]["flip_mean"].get<double>());
    EXPECT_GT(rows["exact"]["median_ms"].get<double>(),
              rows["balanced"]["median_ms"].get<double>());
    // Speed against balanced, round by round: balanced on itself is 1, exact (16 samples a
    // pixel) well below.
    EXPECT_EQ(rows["balanced"]["speedup_vs_balanced"].get<double>(), 1.0);
    EXPECT_LT(rows["exact"]["speedup_vs_balanced"].get<double>(), 0.5);
    // The same plot as stonelab-cli accuracy's, under the table: its Pareto front in green.
    const std::vector<float> plot = measured.rect("accuracy_plot");
    EXPECT_NEAR(plot[2] / plot[3], 720.0f / 440.0f, 0.02f);
    std::size_t green = 0;
    for (const glm::vec3& p : region(measured, "accuracy_plot"))
        green += p.y > 0.6f && p.x < 0.4f && p.z < 0.5f;
    EXPECT_GT(green, 20u);

    click(measured.rect("accuracy_heatmap"));
    const Shot heat = lab.shot();
    EXPECT_TRUE(heat.state["showing_accuracy"].get<bool>());
    EXPECT_GT(
        mean_abs_difference(region(measured, "viewport_image"), region(heat, "viewport_image")),
        0.02f);

    click(heat.rect("preset_fast"));
    const Shot fast = lab.shot();
    EXPECT_EQ(fast.state["shading"], "gouraud");
    EXPECT_EQ(fast.state["subpixel_bits"], 4);
    EXPECT_EQ(fast.state["drawn_at"], 0.5);
    // A quarter of the triangles, decimated: the scene keeps its whole mesh.
    EXPECT_EQ(fast.state["mesh_share"], 0.25);
    EXPECT_EQ(fast.state["triangles"], 1132);
    EXPECT_LT(fast.state["triangles_in_frame"].get<int>(), 1000)
        << fast.state["triangles_in_frame"];
}

TEST_F(LabGui, KeyboardMouseAndFileDialogChangeWhatIsDrawn) {
    RunningLab lab(dir_);
    ASSERT_TRUE(lab.ok());
    const Shot start = lab.shot();
    ASSERT_EQ(start.state["shading"], "phong");

    // G cycles the shading model: Phong -> physically based, and the picture changes.
    lab.key("g");
    const Shot pbr = lab.shot();
    EXPECT_EQ(pbr.state["shading"], "pbr");
    EXPECT_GT(mean_abs_difference(region(start, "viewport_image"), region(pbr, "viewport_image")),
              0.005f);

    // Dragging the first directional light's intensity slider changes the output.
    const std::vector<float> slider = pbr.rect("directional0_intensity");
    const int y = int(slider[1] + slider[3] / 2);
    lab.xdo("mousemove " + std::to_string(int(slider[0] + slider[2] * 0.25f)) + " " +
            std::to_string(y) + " mousedown 1 sleep 0.1 mousemove " +
            std::to_string(int(slider[0] + slider[2] * 0.9f)) + " " + std::to_string(y) +
            " sleep 0.2 mouseup 1 sleep 0.1");
    const Shot brighter = lab.shot();
    EXPECT_GT(
        mean_abs_difference(region(pbr, "viewport_image"), region(brighter, "viewport_image")),
        0.005f);

    // Ctrl+O, a typed path and Enter load another mesh.
    const std::string cube =
        dir_.write("cube.obj",
                   "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n"
                   "v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                   "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n");
    lab.key("ctrl+o");
    lab.key("ctrl+a");
    lab.type(cube);
    lab.key("Return");
    const Shot loaded = lab.shot();
    EXPECT_EQ(loaded.state["mesh"], cube);
    EXPECT_EQ(loaded.state["triangles"], 12);
    EXPECT_FALSE(loaded.state["status_is_error"].get<bool>());
    EXPECT_GT(
        mean_abs_difference(region(brighter, "viewport_image"), region(loaded, "viewport_image")),
        0.01f);

    // A corrupt file shows the loader's message and the cube is still drawn.
    const std::string bad =
        dir_.write("corrupt.obj", std::string("\x00\x01\x02garbage\xff\xfe", 12));
    lab.key("ctrl+o");
    lab.key("ctrl+a");
    lab.type(bad);
    lab.key("Return");
    lab.key("Escape");
    lab.key("Escape");
    const Shot refused = lab.shot();
    EXPECT_EQ(refused.state["mesh"], cube);
    EXPECT_TRUE(refused.state["status_is_error"].get<bool>());
    EXPECT_NE(refused.state["status"].get<std::string>().find("corrupt.obj"), std::string::npos)
        << refused.state["status"];
    EXPECT_LT(
        mean_abs_difference(region(loaded, "viewport_image"), region(refused, "viewport_image")),
        0.002f);

    // A tap whose press and release reach the window between two frames (one xdotool call, no
    // pause: both land in one poll of events) still counts: G cycles physically based -> flat.
    ASSERT_EQ(refused.state["shading"], "pbr");
    lab.xdo("keydown --delay 0 g keyup --delay 0 g sleep 0.3");
    EXPECT_EQ(lab.shot().state["shading"], "flat");
}

// Resizing to 1x1 and to 8K neither crashes the lab nor stops it drawing.
// F12 while the pulse animates (the settings change every frame) takes the next finished frame,
// into a new timestamped file each time, each with its state beside it.
// The pixel inspector: a click on the image explains that pixel (its colour is the one on
// screen), P toggles Phong and Gouraud with the inspector following, shift+hover moves it and Esc
// closes it.
TEST_F(LabGui, ClickingAPixelInspectsItAndPTogglesGouraudAndPhong) {
    RunningLab lab(dir_);
    ASSERT_TRUE(lab.ok());
    const Shot start = lab.shot();
    EXPECT_FALSE(start.state.contains("inspection"));
    const std::vector<float> image = start.rect("viewport_image");
    ASSERT_EQ(start.state["render_size"][0], int(image[2] + 0.5f));  // shown 1:1
    // A stone in front, clear of the light gizmos (the directional one ends at the middle).
    const int x = int(image[0] + image[2] * 0.42f), y = int(image[1] + image[3] * 0.7f);
    lab.xdo("mousemove " + std::to_string(x) + " " + std::to_string(y) +
            " sleep 0.2 mousedown 1 sleep 0.15 mouseup 1 sleep 0.2");
    const Shot clicked = lab.shot();
    ASSERT_TRUE(clicked.state.contains("inspection")) << clicked.state.dump();
    const nlohmann::json& p = clicked.state["inspection"];
    // The pixel under the pointer: the one whose centre its screen pixel's centre shows.
    EXPECT_EQ(p["x"], int(float(x) + 0.5f - image[0]));
    EXPECT_EQ(p["y"], int(float(y) + 0.5f - image[1]));
    ASSERT_TRUE(p["surface"].get<bool>()) << p.dump();
    EXPECT_EQ(p["model"], "phong");
    EXPECT_EQ(p["fragment_color"], p["color"]);
    // The orbit did not move: a click is not a drag.
    EXPECT_EQ(clicked.state["scene"]["camera"], start.state["scene"]["camera"]);
    // The pixel on screen, drawn 1:1 from the frame, is the inspected colour (before the click:
    // the same frame, paused, without the inspector's marks over it).
    const glm::vec3 onScreen = start.at(x, y);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(onScreen[c] * 255.0f, p["color"][c].get<float>(), 1.5f) << c;
    EXPECT_GT(clicked.rect("inspector")[2], 100.0f);  // its window is open
    ASSERT_FALSE(p["lights"].empty());

    lab.key("p");
    const Shot gouraud = lab.shot();
    EXPECT_EQ(gouraud.state["shading"], "gouraud");
    EXPECT_EQ(gouraud.state["inspection"]["model"], "gouraud");
    EXPECT_EQ(gouraud.state["inspection"]["x"], p["x"]);
    EXPECT_EQ(gouraud.state["inspection"]["fragment_color"], gouraud.state["inspection"]["color"]);
    lab.key("p");
    EXPECT_EQ(lab.shot().state["shading"], "phong");

    lab.xdo("keydown shift sleep 0.1 mousemove " + std::to_string(x + 40) + " " +
            std::to_string(y + 10) + " sleep 0.3 keyup shift sleep 0.1");
    const Shot hovered = lab.shot();
    EXPECT_EQ(hovered.state["inspection"]["x"], p["x"].get<int>() + 40);
    lab.key("Escape");
    EXPECT_FALSE(lab.shot().state.contains("inspection"));
}

// Compare mode: C shows Gouraud | Phong side by side, then as a wipe whose divider drags, then
// their difference as a heatmap, then turns it off.
TEST_F(LabGui, CompareShowsGouraudBesidePhongAsAWipeAndAsTheirDifference) {
    RunningLab lab(dir_);
    ASSERT_TRUE(lab.ok());
    const Shot start = lab.shot();
    lab.key("c");
    const Shot side = lab.shot();
    ASSERT_TRUE(side.state.contains("compare")) << side.state.dump();
    const nlohmann::json& c = side.state["compare"];
    EXPECT_EQ(c["mode"], "side_by_side");
    EXPECT_NE(c["a"].get<std::string>().find("gouraud"), std::string::npos);
    EXPECT_NE(c["b"].get<std::string>().find("phong"), std::string::npos);
    // The two differ (highlights inside big triangles) but not everywhere.
    EXPECT_GT(c["max_error"].get<double>(), 8.0 / 255.0);
    EXPECT_GT(c["psnr_db"].get<double>(), 25.0);
    EXPECT_LT(c["psnr_db"].get<double>(), 80.0);
    // Each side half the view wide, at the same size.
    const std::vector<float> a = side.rect("viewport_image"), b = side.rect("compare_b");
    EXPECT_NEAR(a[2], start.rect("viewport_image")[2] / 2, 2.0f);
    EXPECT_EQ(a[2], b[2]);
    EXPECT_GT(b[0], a[0] + a[2] - 1.0f);

    lab.key("c");
    const Shot wipe = lab.shot();
    EXPECT_EQ(wipe.state["compare"]["mode"], "wipe");
    const std::vector<float> divider = wipe.rect("wipe_divider");
    const std::vector<float> image = wipe.rect("viewport_image");
    const int x = int(divider[0] + divider[2] / 2), y = int(divider[1] + divider[3] / 2);
    lab.xdo("mousemove " + std::to_string(x) + " " + std::to_string(y) +
            " sleep 0.2 mousedown 1 sleep 0.1 mousemove " +
            std::to_string(int(image[0] + image[2] * 0.25f)) + " " + std::to_string(y) +
            " sleep 0.2 mouseup 1 sleep 0.2");
    const Shot dragged = lab.shot();
    EXPECT_NEAR(dragged.state["compare"]["wipe"].get<float>(), 0.25f, 0.02f);
    EXPECT_EQ(dragged.state["scene"]["camera"], wipe.state["scene"]["camera"]);  // not orbited
    EXPECT_FALSE(dragged.state.contains("inspection"));

    lab.key("c");
    const Shot difference = lab.shot();
    EXPECT_EQ(difference.state["compare"]["mode"], "difference");
    // Mostly equal: the heatmap is darker than the picture.
    EXPECT_LT(brightness(region(difference, "viewport_image")),
              0.6 * brightness(region(wipe, "viewport_image")));
    lab.key("c");
    EXPECT_FALSE(lab.shot().state.contains("compare"));
}

// V: the CPU's picture against the GPU view's (OpenGL, llvmpipe here) as their difference, with
// PSNR and mean FLIP: nearly black, the two agreeing to well over 40 dB; V again: off.
TEST_F(LabGui, VComparesTheCpuWithTheGpuView) {
    RunningLab lab(dir_);
    ASSERT_TRUE(lab.ok());
    const Shot picture = lab.shot();
    lab.key("v");
    const Shot difference = lab.shot();
    ASSERT_TRUE(difference.state.contains("compare")) << difference.state.dump();
    const nlohmann::json& c = difference.state["compare"];
    EXPECT_EQ(c["mode"], "difference");
    EXPECT_EQ(c["a"], "phong, panel settings");
    EXPECT_EQ(c["b"], "OpenGL phong, panel settings");
    EXPECT_NE(c["opengl"].get<std::string>().find("llvmpipe"), std::string::npos);
    EXPECT_GT(c["psnr_db"].get<double>(), 40.0);
    ASSERT_TRUE(c.contains("mean_flip")) << c.dump();
    EXPECT_LT(c["mean_flip"].get<double>(), 0.01);
    EXPECT_LT(brightness(region(difference, "viewport_image")),
              0.2 * brightness(region(picture, "viewport_image")));
    // C cycles on (off, then side by side) with B still the GPU view, whose FLIP follows.
    lab.key("c");
    lab.key("c");
    const Shot side = lab.shot();
    ASSERT_TRUE(side.state.contains("compare")) << side.state.dump();
    EXPECT_EQ(side.state["compare"]["mode"], "side_by_side");
    EXPECT_EQ(side.state["compare"]["b"], "OpenGL phong, panel settings");
    EXPECT_TRUE(side.state["compare"].contains("mean_flip"));
    lab.key("v");
    EXPECT_FALSE(lab.shot().state.contains("compare"));
}

// 9: the GPU view as the main view, the same picture as the CPU's output (8), its error against
// it in the state; 3 then shows the rasterizer's overdraw instead.
TEST_F(LabGui, NineShowsTheGpuViewAndItsErrorAgainstTheCpu) {
    RunningLab lab(dir_);
    ASSERT_TRUE(lab.ok());
    lab.key("8");
    const Shot cpu = lab.shot();
    lab.key("9");
    const Shot gpu = lab.shot();
    ASSERT_TRUE(gpu.state.contains("gpu_view")) << gpu.state.dump();
    EXPECT_GT(gpu.state["gpu_view"]["psnr_db"].get<double>(), 40.0);
    EXPECT_LT(gpu.state["gpu_view"]["mean_flip"].get<double>(), 0.01);
    EXPECT_LT(mean_abs_difference(region(cpu, "viewport_image"), region(gpu, "viewport_image")),
              1.0f / 255.0f);
    lab.key("3");
    const Shot overdraw = lab.shot();
    EXPECT_FALSE(overdraw.state.contains("gpu_view"));
    EXPECT_GT(
        mean_abs_difference(region(cpu, "viewport_image"), region(overdraw, "viewport_image")),
        0.05f);
}

TEST_F(LabGui, F12WritesANewScreenshotEachTimeWhileTheSceneAnimates) {
    RunningLab lab(dir_, false);
    ASSERT_TRUE(lab.ok());
    const Shot first = lab.shot();
    const Shot second = lab.shot();
    ASSERT_EQ(lab.snapshots().size(), 2u);
    EXPECT_GT(second.state["frame_version"].get<int>(), first.state["frame_version"].get<int>());
    EXPECT_GT(distinct_colors(region(second, "viewport_image")), 2000u);
}

// The built-in scene as a JSON object with its mesh path made absolute, to write variations of.
nlohmann::json builtin_scene_json() {
    nlohmann::json scene =
        nlohmann::json::parse(stone::test::read_file(stone::builtin_scene_path()));
    scene["mesh"] =
        std::filesystem::absolute(
            std::filesystem::path(stone::builtin_scene_path()).replace_filename(scene["mesh"]))
            .string();
    return scene;
}

// A left-drag of `dx` pixels across the middle of the main view.
void drag_across_view(RunningLab& lab, const Shot& shot, int dx) {
    const std::vector<float> v = shot.rect("viewport_image");
    const int x = int(v[0] + v[2] / 2), y = int(v[1] + v[3] / 2);
    lab.xdo("mousemove " + std::to_string(x) + " " + std::to_string(y) +
            " sleep 0.1 mousedown 1 sleep 0.1 mousemove " + std::to_string(x + dx) + " " +
            std::to_string(y) + " sleep 0.2 mouseup 1 sleep 0.2");
}

std::vector<float> camera_vector(const nlohmann::json& scene, const char* key) {
    return scene.at("camera").at(key).get<std::vector<float>>();
}

float distance(const std::vector<float>& a, const std::vector<float>& b) {
    float d = 0.0f;
    for (std::size_t i = 0; i < 3; ++i) d += std::fabs(a[i] - b[i]);
    return d;
}

// Save scene writes what the user sees: the view as orbited (not the camera the scene was opened
// with), the shading model and the render settings; opening the file restores all of them.
TEST_F(LabGui, SaveSceneWritesWhatTheUserSeesAndOpeningItRestoresIt) {
    nlohmann::json scene = builtin_scene_json();
    scene["settings"] = {{"supersample", 2}, {"render_scale", 0.5}, {"filter", "nearest"}};
    const std::string start = dir_.file("start.json");
    std::ofstream(start) << scene.dump();
    const std::string saved = dir_.file("saved.json");
    std::string shading;
    {
        RunningLab lab(dir_, true, {"--scene", start});
        ASSERT_TRUE(lab.ok());
        const Shot opened = lab.shot();
        EXPECT_EQ(opened.state["supersample"], 2);  // the file's settings are the panel's
        EXPECT_EQ(opened.state["drawn_at"], 0.5);
        drag_across_view(lab, opened, 200);
        lab.key("g");  // the next shading model
        lab.key("ctrl+s");
        lab.key("ctrl+a");
        lab.type(saved);
        lab.key("Return");
        const Shot after = lab.shot();  // the save happened before this frame was drawn
        shading = after.state["shading"];
        EXPECT_NE(shading, "phong");
    }
    const nlohmann::json written = nlohmann::json::parse(stone::test::read_file(saved));
    EXPECT_GT(distance(camera_vector(written, "eye"), camera_vector(scene, "eye")), 0.1f)
        << written.at("camera").dump();
    EXPECT_EQ(written["shading"], shading);
    EXPECT_EQ(written["settings"]["supersample"], 2);
    EXPECT_EQ(written["settings"]["render_scale"], 0.5);
    EXPECT_EQ(written["settings"]["filter"], "nearest");
    EXPECT_EQ(written["settings"]["backface_culling"], true);

    RunningLab reopened(dir_, true, {"--scene", saved});
    ASSERT_TRUE(reopened.ok());
    const nlohmann::json shown = reopened.shot().state["scene"];
    EXPECT_LT(distance(camera_vector(shown, "eye"), camera_vector(written, "eye")), 1e-3f)
        << shown.at("camera").dump();
    EXPECT_LT(distance(camera_vector(shown, "target"), camera_vector(written, "target")), 1e-3f);
    EXPECT_EQ(shown["shading"], shading);
    EXPECT_EQ(shown["settings"], written["settings"]);
}

// The lab orbits about the scene's camera.up, as the CLI draws it: a sideways drag of a z-up
// scene keeps the eye's height along z and the up axis.
TEST_F(LabGui, OrbitsAboutTheScenesUpAxis) {
    nlohmann::json scene = builtin_scene_json();
    scene["camera"]["eye"] = {3.0, 1.0, 2.5};
    scene["camera"]["target"] = {0.0, 0.0, 0.3};
    scene["camera"]["up"] = {0.0, 0.0, 1.0};
    const std::string file = dir_.file("z_up.json");
    std::ofstream(file) << scene.dump();
    RunningLab lab(dir_, true, {"--scene", file});
    ASSERT_TRUE(lab.ok());
    const Shot opened = lab.shot();
    EXPECT_LT(distance(camera_vector(opened.state["scene"], "eye"), camera_vector(scene, "eye")),
              1e-3f);
    drag_across_view(lab, opened, 150);
    const nlohmann::json turned = lab.shot().state["scene"];
    const std::vector<float> eye = camera_vector(turned, "eye");
    EXPECT_GT(distance(eye, camera_vector(scene, "eye")), 0.5f) << turned.at("camera").dump();
    EXPECT_NEAR(eye[2], 2.5f, 1e-3f);
    EXPECT_LT(distance(camera_vector(turned, "up"), {0.0f, 0.0f, 1.0f}), 1e-5f);
}

// glTF and point clouds open through the dialog like any mesh (Debian's assimp-testmodels).
TEST_F(LabGui, TheDialogOpensGltfAndPointClouds) {
    RunningLab lab(dir_);
    ASSERT_TRUE(lab.ok());
    const Shot start = lab.shot();
    const auto open = [&](const std::string& path) {
        lab.key("ctrl+o");
        lab.key("ctrl+a");
        lab.type(path);
        lab.key("Return");
        return lab.shot();
    };
    const std::string glb =
        "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
    const Shot box = open(glb);
    EXPECT_EQ(box.state["mesh"], glb);
    EXPECT_EQ(box.state["triangles"], 12);
    EXPECT_FALSE(box.state["status_is_error"].get<bool>()) << box.state["status"];
    EXPECT_GT(mean_abs_difference(region(start, "viewport_image"), region(box, "viewport_image")),
              0.01f);
    const std::string cloud = "/usr/share/assimp/models/OBJ/point_cloud.obj";
    const Shot points = open(cloud);
    EXPECT_EQ(points.state["mesh"], cloud);
    EXPECT_EQ(points.state["points"], 3);
    EXPECT_NE(points.state["status"].get<std::string>().find("3 points"), std::string::npos)
        << points.state["status"];
}

// The frame budget: while the user drags (or the scene animates), a frame that would take longer
// than the budget is drawn with fewer samples or a lower render scale; when input stops the next
// frame is drawn as chosen. 4x4 supersampling takes far longer than 5 ms on any host here.
TEST_F(LabGui, HoldsTheFrameBudgetWhileTheUserDragsAndRefinesWhenInputStops) {
    nlohmann::json scene = builtin_scene_json();
    scene["settings"] = {{"supersample", 4}};
    const std::string file = dir_.file("supersampled.json");
    std::ofstream(file) << scene.dump();
    auto budgeted = [](const Shot& s) {
        return s.state["shown_supersample"].get<int>() < 4 ||
               s.state["shown_drawn_at"].get<float>() < 1.0f;
    };
    {
        RunningLab lab(dir_, true, {"--scene", file, "--frame-budget", "5"});
        ASSERT_TRUE(lab.ok());
        const Shot still = lab.shot();
        EXPECT_FALSE(budgeted(still)) << still.state.dump();
        const std::vector<float> v = still.rect("viewport_image");
        const int x = int(v[0] + v[2] / 2), y = int(v[1] + v[3] / 2);
        lab.xdo("mousemove " + std::to_string(x) + " " + std::to_string(y) +
                " sleep 0.1 mousedown 1 sleep 0.1");
        for (int dx = 20; dx <= 200; dx += 20)
            lab.xdo("mousemove " + std::to_string(x + dx) + " " + std::to_string(y) + " sleep 0.1");
        const Shot dragging = lab.shot();  // the button still held
        EXPECT_TRUE(budgeted(dragging)) << dragging.state.dump();
        lab.xdo("mouseup 1 sleep 0.2");
        const Shot released = lab.shot();
        EXPECT_FALSE(budgeted(released)) << released.state.dump();
        EXPECT_GT(released.state["frame_version"].get<int>(),
                  dragging.state["frame_version"].get<int>());
    }
    // Animated: the budget learns from a finished frame, so on a slow machine the first frame
    // shown can still be the one submitted before any finished; a later one is budgeted.
    RunningLab animated(dir_, false, {"--scene", file, "--frame-budget", "5"});
    ASSERT_TRUE(animated.ok());
    const Shot first = animated.shot();
    const Shot pulsing = animated.shot();
    EXPECT_GT(pulsing.state["frame_version"].get<int>(), first.state["frame_version"].get<int>());
    EXPECT_TRUE(budgeted(pulsing)) << pulsing.state.dump();
}

// HiDPI: the display's content scale (Xft.dpi 192 = 2 on X11) scales text and controls; the
// render keeps the view's pixels. --ui-scale overrides it.
TEST_F(LabGui, ScalesTextAndControlsByTheDisplaysContentScale) {
    auto start = [&](const std::vector<std::string>& extra) {
        const std::string png = dir_.file("scaled.png");
        std::vector<std::string> args{STONE_LAB,  "--size", "1600x1000",    "--paused",
                                      "--frames", "3",      "--screenshot", png};
        args.insert(args.end(), extra.begin(), extra.end());
        const pid_t lab = spawn(args);
        EXPECT_GT(lab, 0);
        EXPECT_EQ(wait_for(lab), 0);
        return read_shot(png);
    };
    const Shot plain = start({});
    EXPECT_EQ(plain.state["ui_scale"], 1.0);
    ASSERT_EQ(std::system("xprop -root -f RESOURCE_MANAGER 8s -set RESOURCE_MANAGER "
                          "'Xft.dpi: 192'"),
              0);
    const Shot hidpi = start({});
    EXPECT_EQ(hidpi.state["ui_scale"], 2.0);
    EXPECT_EQ(hidpi.state["font_size"].get<float>(), 2.0f * plain.state["font_size"].get<float>());
    // The thumbnails' captions grow with the text; the main view keeps the window's pixels.
    const float plainView = plain.rect("viewport_image")[3];
    const float hidpiView = hidpi.rect("viewport_image")[3];
    EXPECT_LT(hidpiView, plainView);
    EXPECT_GT(hidpiView, plainView * 0.8f);
    EXPECT_EQ(hidpi.state["render_size"][0], int(hidpi.rect("viewport_image")[2] + 0.5f));
    const Shot chosen = start({"--ui-scale", "1.5"});
    EXPECT_EQ(chosen.state["ui_scale"], 1.5);
}

TEST_F(LabGui, SurvivesResizingTo1x1AndTo8K) {
    RunningLab lab(dir_);
    ASSERT_TRUE(lab.ok());
    lab.xdo("windowsize " + lab.window() + " 1 1 sleep 1");
    const Shot tiny = lab.shot();
    EXPECT_LE(tiny.image.width, 2);
    ASSERT_TRUE(lab.alive());
    lab.xdo("windowsize " + lab.window() + " 7680 4320 sleep 3");
    ASSERT_TRUE(lab.alive());
    lab.xdo("windowsize " + lab.window() + " 1280 800 sleep 1");
    const Shot back = lab.shot();
    EXPECT_EQ(back.image.width, 1280);
    EXPECT_GT(distinct_colors(region(back, "viewport_image")), 2000u);
    EXPECT_TRUE(lab.alive());
}

}  // namespace
