// stonelab: the lab window. GLFW + OpenGL 3.3 core + Dear ImGui around the CPU rasterizer.
//   stonelab [MESH] [--scene FILE] [--size WxH] [--frames N --screenshot FILE.png] [--paused]
// Bad arguments exit 2 and an unreadable starting file 1, each with one "error: ..." line.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "arguments.h"
#include "lab.h"
#include "stone/assets/scene_io.h"
#include "stone/model/error.h"

namespace {

using stone::Error;

struct Options {
    std::string meshPath;
    std::string scenePath;
    std::string screenshotPath;
    int width = 1600;
    int height = 900;
    int frames = 0;
    float frameBudgetMs = 30.0f;
    float uiScale = 0.0f;  // 0 = the window's content scale
    bool paused = false;
};

void add_options(CLI::App& cli, Options& o) {
    cli.add_option("mesh", o.meshPath,
                   "open this mesh (.obj .ply .off .stl .gltf .glb) in the built-in scene's lights")
        ->type_name("MESH");
    cli.add_option("--scene", o.scenePath, "open a scene JSON instead of the built-in Stone Circle")
        ->type_name("FILE");
    app::add_size(cli, "--size", o.width, o.height, 16384, "window size (default 1600x900)");
    cli.add_flag("--paused", o.paused, "start with animation (the point light's pulse) stopped");
    CLI::Option* screenshot =
        cli.add_option("--screenshot", o.screenshotPath,
                       "where F12 (and --frames) writes a PNG of the window, plus FILE.json with "
                       "the layout and state")
            ->type_name("FILE.png");
    app::add_int(cli, "--frames", o.frames, 1, 1000000,
                 "run N frames, wait for the current frame, write --screenshot, exit")
        ->needs(screenshot);
    app::add_number(cli, "--ui-scale", o.uiScale, 0.5f, 4.0f,
                    "size of text and controls (default: the display's content scale, e.g. 2 on "
                    "a HiDPI display; from 0.5 to 4)");
    app::add_number(cli, "--frame-budget", o.frameBudgetMs, 0.0f, 10000.0f,
                    "while you drag, orbit or the scene animates, draw with fewer samples and a "
                    "lower render scale where a frame would take longer (milliseconds, default "
                    "30; 0 = off)");
}

// The starting scene: the scene file (or the built-in one) with the mesh replaced if one is given,
// and the file's render settings.
stone::LoadedScene starting_scene(const Options& o, float aspect) {
    namespace fs = std::filesystem;
    const std::string scenePath = o.scenePath.empty() ? stone::builtin_scene_path() : o.scenePath;
    stone::LoadedScene loaded = stone::load_scene(scenePath);
    for (const std::string& w : loaded.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    stone::Scene& scene = loaded.scene;
    lab::make_mesh_path_absolute(scene, scenePath);
    if (!o.meshPath.empty()) {
        stone::LoadedMesh mesh = stone::load_mesh(o.meshPath);
        for (const std::string& w : mesh.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        stone::open_mesh(scene, std::make_shared<const stone::Mesh>(std::move(mesh.mesh)),
                         fs::absolute(o.meshPath).string(), aspect);
    }
    return loaded;
}

void on_glfw_error(int code, const char* message) {
    std::fprintf(stderr, "glfw error %d: %s\n", code, message);
}

// ImGui's key callback, which on_key passes every event on to.
GLFWkeyfun imguiKeyCallback = nullptr;

void on_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
    auto* lab = static_cast<lab::Lab*>(glfwGetWindowUserPointer(window));
    if (lab && action == GLFW_PRESS) lab->queue_key(key, mods);
    if (imguiKeyCallback) imguiKeyCallback(window, key, scancode, action, mods);
}

// The larger of the window's content scales (1 on a plain display, 2 on a HiDPI one).
float content_scale(GLFWwindow* window) {
    float x = 1.0f, y = 1.0f;
    glfwGetWindowContentScale(window, &x, &y);
    const float scale = std::max(x, y);
    return std::isfinite(scale) && scale > 0.0f ? scale : 1.0f;
}

void on_content_scale(GLFWwindow* window, float, float) {
    auto* lab = static_cast<lab::Lab*>(glfwGetWindowUserPointer(window));
    if (lab) lab->set_ui_scale(content_scale(window));
}

void on_drop(GLFWwindow* window, int count, const char** paths) {
    auto* lab = static_cast<lab::Lab*>(glfwGetWindowUserPointer(window));
    if (lab && count > 0) lab->open_path(paths[0]);
}

int run(const Options& options) {
    // Load first: a bad starting file is reported before any window opens.
    stone::LoadedScene start =
        starting_scene(options, float(options.width) / float(options.height));

    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit())
        throw Error("cannot initialise GLFW (is there a display? DISPLAY is unset or unreachable)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    GLFWwindow* window =
        glfwCreateWindow(options.width, options.height, "stonelab", nullptr, nullptr);
    if (!window) {
        glfwTerminate();
        throw Error("cannot open an OpenGL 3.3 core window");
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the layout is computed each frame; nothing to save
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    int status = 0;
    {
        lab::Lab lab(window, std::move(start.scene), start.settings, options.screenshotPath,
                     options.paused);
        lab.set_frame_budget(options.frameBudgetMs);
        lab.set_ui_scale(options.uiScale > 0.0f ? options.uiScale : content_scale(window));
        glfwSetWindowUserPointer(window, &lab);
        // Moved to a display of another scale, the window follows it unless --ui-scale was given.
        if (options.uiScale == 0.0f) glfwSetWindowContentScaleCallback(window, on_content_scale);
        glfwSetDropCallback(window, on_drop);
        imguiKeyCallback = glfwSetKeyCallback(window, on_key);
        int frame = 0;
        double waitedFrom = 0.0;
        double last = glfwGetTime();
        // The window draws no faster than the display refreshes. Where swapping does not wait for
        // it (no vsync, as under Xvfb) the loop sleeps until the next refresh is due, so the
        // window does not take CPU time from the rasterizer for frames nobody sees. Refreshes are
        // due on a fixed beat (each one interval after the last one due, not after the last one
        // drawn): a sleep that overshoots shortens the next, so the window keeps the display's
        // rate (sleeping a whole interval after each frame ran it at 58 instead of 60 per second).
        const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor());
        const double interval = 1.0 / (mode && mode->refreshRate > 0 ? mode->refreshRate : 60);
        double due = glfwGetTime();
        while (!glfwWindowShouldClose(window)) {
            glfwPollEvents();
            const double now = glfwGetTime();
            lab.frame(float(now - last));
            last = now;
            glfwSwapBuffers(window);
            due += interval;
            const double after = glfwGetTime();
            if (due < after - interval) due = after;  // a frame behind: keep the beat from here
            if (due > after)
                std::this_thread::sleep_for(std::chrono::duration<double>(due - after));
            ++frame;
            if (options.frames > 0 && frame == options.frames) {
                lab.freeze_time();
                lab.request_screenshot();
                waitedFrom = now;
            }
            if (options.frames > 0 && frame >= options.frames) {
                if (lab.screenshot_written()) break;
                if (now - waitedFrom > 120.0) {
                    std::fprintf(stderr,
                                 "error: no finished frame within 120 s; no screenshot written\n");
                    status = 1;
                    break;
                }
            }
        }
        glfwSetWindowUserPointer(window, nullptr);
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    // Past a file size limit a write fails (EFBIG) and is reported, instead of killing the lab.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App cli("stonelab: the lighting lab around the CPU rasterizer", "stonelab");
    cli.set_version_flag(
        "--version",
        std::string("stonelab ") + STONE_VERSION + " (assets: " + stone::asset_dir() + ")",
        "the version and the assets folder in use");
    app::take_last_values(cli);
    Options options;
    add_options(cli, options);
    if (const int status = app::parse_command_line(cli, argc, argv); status >= 0) return status;
    try {
        return run(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return app::kExitFailure;
    }
}
