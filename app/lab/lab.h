// The lab window's state and its per-frame work: the panel that edits the scene, the viewport
// that shows the rasterizer's output and the debug views, camera input, files and screenshots.
// The rasterizer runs on RenderWorker's thread; a UI frame never waits for it.
#pragma once

#include <array>
#include <deque>
#include <functional>
#include <future>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "accuracy_job.h"
#include "async_load.h"
#include "file_dialog.h"
#include "gl_renderer.h"
#include "orbit_camera.h"
#include "render_worker.h"
#include "stone/measure/accuracy.h"
#include "stone/model/scene.h"
#include "view_texture.h"

struct GLFWwindow;
struct ImVec2;
struct ImDrawList;

namespace lab {

enum class Layout { Single, Grid };
// Two settings of the scene at one camera: side by side, as a wipe with a draggable divider, or
// their difference as a heatmap.
enum class Compare { Off, SideBySide, Wipe, Difference };
const char* to_string(Compare mode);

// One side of a comparison: a shading model, over the panel's settings or a quality preset's.
struct CompareSide {
    stone::ShadingModel model;
    int preset = -1;  // index in stone::quality_presets(); -1 = the panel's settings
    // Side B only: drawn through OpenGL on the UI thread (the GPU view) instead of the CPU
    // renderer, at the frame's size, one sample per pixel, the whole mesh.
    bool gpu = false;
};

// "3 rasterizer: overdraw": a view's place in the pipeline, its stage and its name.
std::string view_label(stone::View view);

// The main view's entry after the CPU's views: the same scene through OpenGL (the GPU view).
constexpr int kGpuView = kViewCount;
constexpr const char* kGpuViewLabel = "9 GPU: OpenGL (the same scene)";

// "1132 triangles", "20000 points" or both: what a mesh draws.
std::string mesh_size_text(const stone::Mesh& mesh);

struct Rect {
    float x = 0, y = 0, w = 0, h = 0;
};

class Lab {
  public:
    // `settings`: a scene file's render settings, where it has them.
    Lab(GLFWwindow* window, stone::Scene scene,
        const std::optional<stone::RenderSettings>& settings, std::string screenshotPath,
        bool paused);
    ~Lab();
    // Milliseconds a frame may take while the user interacts; 0 turns the budget off.
    void set_frame_budget(float ms) { frameBudgetMs_ = ms; }
    // The window's content scale (HiDPI): fonts are rebuilt at that size and every size of the
    // style and the layout scaled, from the next frame on.
    void set_ui_scale(float scale) { pendingUiScale_ = scale; }

    // One UI frame: input, panel, submit, upload, draw. The caller swaps buffers.
    void frame(float dtSeconds);
    // Opens a mesh (stone::mesh_extensions()) or scene (.json) off the UI thread.
    void open_path(const std::string& path);
    // A key press from GLFW's key callback, kept for the next frame's hotkeys: ImGui 1.86 keeps
    // only each key's state, so a key pressed and released between two frames (a quick tap at a
    // low frame rate, or xdotool's `key`) never showed as pressed.
    void queue_key(int key, int mods) { keyPresses_.push_back({key, mods}); }
    // The next frame that shows the current settings writes the window to the screenshot path
    // (atomically: a temporary file renamed into place) plus a .json of layout and state.
    void request_screenshot() { screenshotRequested_ = true; }
    // F12: a new timestamped PNG (and its .json) next to the screenshot path, or in the current
    // folder, of the next finished frame drawn from the settings as they are now; while nothing
    // animates, of the frame that shows them (as request_screenshot).
    void request_snapshot();
    bool screenshot_written() const { return screenshotsWritten_ > 0; }
    // True when the shown frame was rendered from the current settings and nothing is loading.
    bool settled() const;
    void freeze_time() { animate_ = false; }

  private:
    // panel.cpp
    bool draw_panel();
    bool panel_file();
    bool panel_lights();
    bool panel_material();
    bool panel_pipeline();
    bool panel_camera();
    bool panel_views();
    bool panel_accuracy();
    void panel_stats();
    // The pixel inspector's window over the viewport: the shown frame's account of the pixel.
    void draw_inspector(const Rect& viewport);

    // lab.cpp
    void apply_ui_scale();
    // A layout size in pixels at scale 1, in pixels at the current scale.
    float px(float pixels) const { return pixels * uiScale_; }
    void handle_hotkeys(bool& changed);
    struct KeyPress {
        int key, mods;
    };
    std::vector<KeyPress> keyPresses_;  // since the last frame, in order
    void draw_views(bool& changed);
    void draw_main_views(const Rect& viewport, const Rect& cell, ImDrawList* draw);
    void draw_thumbnails(float x, float y, float thumbW, float thumbH, float labelH,
                         ImDrawList* draw);
    void draw_view_image(const ViewTexture& texture, const Rect& area, Rect& shown);
    // The texture from `from` to `to` (screen), its columns from u0 to 1, drawn without blending.
    void draw_opaque_image(const ViewTexture& texture, const ImVec2& from, const ImVec2& to,
                           float u0);
    void draw_overlays(const Rect& shown);
    // The main viewport while comparing (compare_ not Off): side A and B, or their difference.
    void draw_comparison(const Rect& viewport, ImDrawList* draw);
    // The main viewport showing the GPU view (mainView_ kGpuView), its error against the CPU's
    // picture in the caption.
    void draw_gpu_view(const Rect& viewport, ImDrawList* draw);
    // The GPU side's mean FLIP for a caption: of the frame shown, of an earlier one while the
    // shown one's is computed (an animated scene changes every frame), or "..." before any.
    std::string gpu_flip_text() const;
    // Whether gpuFlip_ is the frame shown's (what the screenshot state reports).
    bool shown_flip_known() const { return gpuFlip_ >= 0.0 && gpuFlipVersion_ == shown_.version; }
    // The inspected pixel's mark and its vectors (N, V, and each light's L, H, R) with their dot
    // products; the mesh's face and vertex normals where asked for.
    void draw_teaching_overlays(const Rect& shown, ImDrawList* draw,
                                const std::function<bool(glm::vec3, ImVec2&)>& project);
    bool viewport_input(const Rect& area);
    // Whether the GPU view is drawn for the frames submitted: as side B, or as the main view.
    bool gpu_drawn() const;
    // V and the panel's button: the CPU's picture against the GPU view's, as their difference
    // (the scene's model, the panel's settings); when that comparison is on, off.
    void compare_with_gpu();
    // The GPU side of a comparison for `frame` (side A's): drawn, and its heatmap and error
    // against A (poll_accuracy starts its mean FLIP). A failure shows in the status line.
    void draw_gpu_side(RenderedFrame& frame);
    void submit_if_changed(bool changed);
    void take_finished_frame();
    void submit_job(std::uint32_t views, std::uint32_t thumbnails);
    // The settings a job is drawn with: `chosen`, or less while interacting_ (frame budget).
    stone::RenderSettings budget_settings(const stone::RenderSettings& chosen) const;
    // The scene and settings of one side of the comparison; returns the share of the mesh it
    // draws (its preset's, else the panel's).
    float apply_side(const CompareSide& side, stone::Scene& scene,
                     stone::RenderSettings& settings) const;
    std::string side_name(const CompareSide& side) const;
    void learn_budget_scale(const RenderedFrame& frame);
    void poll_load();
    void open_file_dialog();
    void save_scene_dialog();
    // A whole new scene: its camera becomes the orbit and the home view, its settings (where the
    // file had them) replace the panel's.
    void adopt_scene(stone::Scene scene, const std::optional<stone::RenderSettings>& settings);
    // The scene as shown: the orbited camera.
    stone::Scene shown_scene() const;
    void frame_mesh();     // F: stone::frame_mesh, and the orbit and home view follow
    void adopt_camera();   // the scene's camera becomes the orbit and the home view
    float aspect() const;  // of the frame drawn
    void poll_accuracy();
    void write_screenshot(const std::string& path);
    // The file F12 writes next: the screenshot path's stem (or "stonelab") and the local time.
    std::string snapshot_path() const;
    void remember(const std::string& name);
    void add_recent(const std::string& path);
    std::uint32_t full_size_views() const;
    bool animated() const;

    GLFWwindow* window_;
    RenderWorker worker_;
    AsyncLoad load_;
    FileDialog dialog_;
    enum class DialogPurpose {
        OpenFile,
        SaveScene,
        SavePng
    } dialogPurpose_ = DialogPurpose::OpenFile;

    // What is drawn and how.
    stone::Scene scene_;
    stone::RenderSettings settings_;
    Orbit orbit_;
    stone::Camera homeCamera_;
    float renderScale_ = 1.0f;
    // Level of detail: the share of the mesh's triangles drawn (scene_ keeps the whole mesh; the
    // render worker decimates it).
    float meshShare_ = 1.0f;
    bool animate_ = true;
    // The frame budget: while the user drags a control, orbits or the scene animates, frames are
    // drawn with fewer samples and a lower render scale where the chosen settings would take
    // longer than the budget (budget_settings); the frame after input stops is drawn as chosen.
    float frameBudgetMs_ = 30.0f;  // 0 = off
    // The linear pixel scale (render scale times samples per axis) expected to fit the budget,
    // from the last frames' times; 4 = any chosen setting fits.
    float budgetScale_ = 4.0f;
    bool interacting_ = false;        // this frame's input (or the animation) holds the budget
    bool submittedBudgeted_ = false;  // the last job was drawn with less than settings_
    float time_ = 0.0f;

    // What is shown.
    float uiScale_ = 0.0f;  // 0 until the first frame applies pendingUiScale_
    float pendingUiScale_ = 1.0f;
    Layout layout_ = Layout::Single;
    int mainView_ = 0;
    std::array<int, 4> gridViews_{0, 1, 2, 4};
    bool showThumbnails_ = true;
    bool showGizmos_ = true;
    // The pixel inspector: the inspected point as a share of the main view's width and height (so
    // it stays on the same spot when the view is resized); a click or shift+hover sets it.
    std::optional<glm::vec2> inspectAt_;
    Rect mainImage_;  // where the main view's image was last drawn
    Compare compare_ = Compare::Off;
    std::array<CompareSide, 2> compareSides_{
        {{stone::ShadingModel::Gouraud, -1}, {stone::ShadingModel::Phong, -1}}};
    float wipe_ = 0.5f;                            // the divider, as a share of the image's width
    bool draggingWipe_ = false;                    // the press that is held began on the divider
    std::unique_ptr<ViewTexture> compareTexture_;  // side B
    std::unique_ptr<ViewTexture> differenceTexture_;  // A against B
    // The GPU view (side B through OpenGL): its renderer, made on first use in the window's
    // context; the side's scene and settings of the last job submitted; the mean FLIP of the
    // last pair against which it was started (about a second at 720p), and the pair's version.
    std::unique_ptr<stone::gl::Renderer> gpu_;
    std::optional<CompareJob> gpuSide_;
    std::uint64_t gpuSideVersion_ = 0;  // the job gpuSide_ belongs to
    std::future<double> gpuFlipJob_;
    std::uint64_t gpuFlipJobVersion_ = 0;
    double gpuFlip_ = -1.0;  // -1 = none yet
    std::uint64_t gpuFlipVersion_ = 0;
    bool showFaceNormals_ = false;
    bool showVertexNormals_ = false;
    bool wireframe_ = false;
    int savePngView_ = 0;

    // Frames.
    std::uint64_t version_ = 0;
    std::uint32_t submittedViews_ = 0;
    std::uint32_t submittedThumbnails_ = 0;
    // The debug thumbnails are drawn at most kThumbnailsPerSecond times a second (the debug
    // buffers and their resolves cost a quarter of a frame): versions of the last job that asked
    // for them and of the thumbnails shown, and when they were last asked for.
    std::uint64_t thumbnailsVersion_ = 0;
    std::uint64_t shownThumbnailsVersion_ = 0;
    double thumbnailsSubmittedAt_ = -1.0e9;
    // Frame rates over the last whole second: window frames, and rasterizer frames shown.
    double rateSeconds_ = 0.0;
    int rateWindowFrames_ = 0, rateShownFrames_ = 0;
    double windowFps_ = 0.0, shownFps_ = 0.0;
    bool rateKnown_ = false;  // a whole second has passed since the window opened
    RenderedFrame shown_;
    std::array<std::unique_ptr<ViewTexture>, kViewCount> textures_;
    std::array<std::unique_ptr<ViewTexture>, kViewCount> thumbnailTextures_;
    std::deque<float> frameMs_;
    std::deque<float> uiMs_;
    int pendingWidth_ = 0;
    int pendingHeight_ = 0;
    int thumbnailWidth_ = 0;
    int thumbnailHeight_ = 0;

    // Accuracy: the current settings and each preset measured against the reference renderer,
    // on demand, off the UI thread.
    AccuracyJob accuracyJob_;
    // Back-face culling's gain on the current scene (the Stats panel), measured off the UI thread.
    std::future<stone::CullingGain> cullingJob_;
    std::optional<stone::CullingGain> cullingGain_;
    std::vector<AccuracyRow> accuracyRows_;
    std::unique_ptr<ViewTexture> accuracyTexture_;  // FLIP heatmap of the current settings
    std::unique_ptr<ViewTexture> accuracyPlot_;     // time against FLIP of every rung
    bool showAccuracy_ = false;
    int accuracyWidth_ = 0, accuracyHeight_ = 0;

    // Files and messages.
    std::string status_;
    bool statusIsError_ = false;
    std::vector<std::string> warnings_;
    std::vector<std::string> recent_;
    std::string screenshotPath_;
    bool screenshotRequested_ = false;
    bool snapshotRequested_ = false;
    std::uint64_t snapshotVersion_ = 0;  // the settings' version when F12 was pressed
    int screenshotsWritten_ = 0;
    std::map<std::string, Rect> layoutRects_;
};

}  // namespace lab
