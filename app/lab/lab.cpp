// The lab's frame: sections
//   1. construction, recent files
//   2. frame(): hotkeys -> panel -> views -> submit -> GL draw -> screenshot
//   3. views: main viewport (single or 2x2), thumbnails, gizmos, wireframe, camera input
//   4. files: async open, adopting a loaded scene or mesh
//   5. screenshots
#include "lab.h"

#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

#include "inspection_json.h"
#include "presets.h"
#include "stone/assets/file_io.h"
#include "stone/assets/image_io.h"
#include "stone/assets/scene_io.h"
#include "stone/measure/flip.h"
#include "stone/measure/quality.h"
#include "stone/model/error.h"
#include "stone/model/math.h"
#include "stone/pipeline/shading.h"

namespace lab {
namespace fs = std::filesystem;

namespace {

constexpr int kHistory = 120;
constexpr std::size_t kWireframeMaxTriangles = 60000;
constexpr std::size_t kRecentMax = 8;
constexpr double kThumbnailsPerSecond = 10.0;
constexpr float kMinRenderScale = 1.0f / 16.0f;  // RenderSettings::renderScale's range

std::string recent_file() {
    const char* config = std::getenv("XDG_CONFIG_HOME");
    const char* home = std::getenv("HOME");
    if (config && *config) return std::string(config) + "/stonelab/recent";
    if (home && *home) return std::string(home) + "/.config/stonelab/recent";
    return "";
}

void push_history(std::deque<float>& history, float value) {
    history.push_back(value);
    while (history.size() > kHistory) history.pop_front();
}

// The largest rect of the image's aspect that fits `area`, centred.
Rect fit(const Rect& area, int width, int height) {
    if (width <= 0 || height <= 0) return area;
    const float scale = std::min(area.w / float(width), area.h / float(height));
    const float w = float(width) * scale, h = float(height) * scale;
    return {area.x + (area.w - w) * 0.5f, area.y + (area.h - h) * 0.5f, w, h};
}

}  // namespace

std::string view_label(stone::View view) {
    const auto at =
        std::find(std::begin(stone::kPipelineOrder), std::end(stone::kPipelineOrder), view);
    return std::to_string(at - std::begin(stone::kPipelineOrder) + 1) + " " +
           stone::stage_of(view) + ": " + stone::to_string(view);
}

std::string mesh_size_text(const stone::Mesh& mesh) {
    const std::string triangles = std::to_string(mesh.triangle_count()) + " triangles";
    const std::string points = std::to_string(mesh.points.size()) + " points";
    if (mesh.points.empty()) return triangles;
    return mesh.indices.empty() ? points : triangles + ", " + points;
}

// ---- 1. Construction ---------------------------------------------------------------------------

Lab::Lab(GLFWwindow* window, stone::Scene scene,
         const std::optional<stone::RenderSettings>& settings, std::string screenshotPath,
         bool paused)
    : window_(window), animate_(!paused), screenshotPath_(std::move(screenshotPath)) {
    for (auto& t : textures_) t = std::make_unique<ViewTexture>();
    for (auto& t : thumbnailTextures_) t = std::make_unique<ViewTexture>();
    adopt_scene(std::move(scene), settings);
    if (const std::string file = recent_file(); !file.empty()) {
        std::ifstream in(file);
        for (std::string line; std::getline(in, line) && recent_.size() < kRecentMax;)
            if (!line.empty()) recent_.push_back(line);
    }
}

Lab::~Lab() = default;

void Lab::add_recent(const std::string& path) {
    recent_.erase(std::remove(recent_.begin(), recent_.end(), path), recent_.end());
    recent_.insert(recent_.begin(), path);
    if (recent_.size() > kRecentMax) recent_.resize(kRecentMax);
    const std::string file = recent_file();
    if (file.empty()) return;
    std::error_code ec;
    fs::create_directories(fs::path(file).parent_path(), ec);
    std::string text;
    for (const std::string& p : recent_) text += p + "\n";
    try {
        stone::write_file(file, text);
    } catch (const std::exception& e) {
        status_ = std::string("recent files not saved: ") + e.what();
        statusIsError_ = true;
    }
}

bool Lab::animated() const {
    if (!animate_) return false;
    for (const stone::PointLight& p : scene_.lights.point)
        if (p.enabled && p.pulse.enabled) return true;
    return false;
}

bool Lab::settled() const {
    const bool gpuFlipDone = !gpu_drawn() || (gpuFlipVersion_ == version_ && !gpuFlipJob_.valid());
    return shown_.version == version_ && !worker_.busy() && !load_.running() &&
           !accuracyJob_.running() && !cullingJob_.valid() && gpuFlipDone &&
           (!showThumbnails_ || shownThumbnailsVersion_ == version_);
}

// Views shown in the main viewport (or saved): resolved at render size. Thumbnails are resolved
// at their own size, so a frame pays full resolution only for what is enlarged.
std::uint32_t Lab::full_size_views() const {
    std::uint32_t mask = 0;
    if (layout_ == Layout::Single)  // the GPU view is compared with the CPU's colour
        mask |= mainView_ == kGpuView ? stone::view_bit(stone::View::Color) : 1u << mainView_;
    if (layout_ == Layout::Single && compare_ != Compare::Off)
        mask |= stone::view_bit(stone::View::Color);  // side A
    if (layout_ == Layout::Grid)
        for (int v : gridViews_) mask |= 1u << v;
    if (dialogPurpose_ == DialogPurpose::SavePng && dialog_.visible()) mask |= 1u << savePngView_;
    return mask;
}

// ---- 2. The frame ------------------------------------------------------------------------------

void Lab::apply_ui_scale() {
    const float scale = std::clamp(pendingUiScale_, 0.5f, 4.0f);
    if (scale == uiScale_) return;
    uiScale_ = scale;
    ImGuiIO& io = ImGui::GetIO();
    io.Fonts->Clear();
    ImFontConfig font;
    font.SizePixels = std::round(13.0f * scale);  // the default font's own size, scaled
    io.Fonts->AddFontDefault(&font);
    ImGui_ImplOpenGL3_DestroyFontsTexture();  // NewFrame builds the new atlas
    ImGuiStyle style;
    ImGui::StyleColorsDark(&style);
    style.ScaleAllSizes(scale);
    ImGui::GetStyle() = style;
}

void Lab::frame(float dtSeconds) {
    apply_ui_scale();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    layoutRects_.clear();
    poll_accuracy();  // before the panel, so the frame that shows the figures lays them out

    rateSeconds_ += dtSeconds;
    ++rateWindowFrames_;
    if (rateSeconds_ >= 1.0) {
        windowFps_ = rateWindowFrames_ / rateSeconds_;
        shownFps_ = rateShownFrames_ / rateSeconds_;
        rateKnown_ = true;
        rateSeconds_ = 0.0;
        rateWindowFrames_ = rateShownFrames_ = 0;
    }
    bool changed = false;
    if (animated()) {
        time_ += dtSeconds;
        changed = true;
    }
    handle_hotkeys(changed);
    changed |= draw_panel();
    draw_views(changed);
    if (inspectAt_ && layout_ == Layout::Single) draw_inspector(mainImage_);
    if (std::optional<std::string> chosen = dialog_.draw()) {
        try {
            switch (dialogPurpose_) {
                case DialogPurpose::OpenFile:
                    open_path(*chosen);
                    break;
                case DialogPurpose::SaveScene: {
                    stone::Scene copy = shown_scene();
                    std::error_code ec;
                    const fs::path rel =
                        fs::relative(scene_.meshPath, fs::path(*chosen).parent_path(), ec);
                    if (!ec && !rel.empty()) copy.meshPath = rel.string();
                    stone::save_scene(*chosen, copy, settings_);
                    status_ = "saved scene " + *chosen;
                    statusIsError_ = false;
                    dialog_.close();
                    break;
                }
                case DialogPurpose::SavePng:
                    if (shown_.views[savePngView_].width == 0)
                        throw stone::Error("the view has not been drawn yet; try again");
                    stone::write_png(*chosen, shown_.views[savePngView_]);
                    status_ = "saved " + std::string(stone::to_string(stone::View(savePngView_))) +
                              " view to " + *chosen;
                    statusIsError_ = false;
                    dialog_.close();
                    break;
            }
        } catch (const std::exception& e) {
            dialog_.set_error(e.what());
        }
    }
    poll_load();
    // Interaction holds the frame budget; when it stops, the next frame is drawn as chosen.
    interacting_ = animated() || ImGui::IsAnyItemActive() || ImGui::GetIO().MouseWheel != 0.0f;
    if (!interacting_ && submittedBudgeted_) changed = true;
    submit_if_changed(changed);

    ImGui::Render();
    int fbWidth = 0, fbHeight = 0;
    glfwGetFramebufferSize(window_, &fbWidth, &fbHeight);
    glViewport(0, 0, fbWidth, fbHeight);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (screenshotRequested_ && settled()) {
        screenshotRequested_ = false;
        write_screenshot(screenshotPath_);
    }
    // While the scene animates its settings change every frame and never settle: the next
    // finished frame drawn from the settings of the key press or later is the one.
    if (snapshotRequested_ && (animated() ? shown_.version >= snapshotVersion_ : settled())) {
        snapshotRequested_ = false;
        write_screenshot(snapshot_path());
    }
    push_history(uiMs_, dtSeconds * 1000.0f);
}

void Lab::handle_hotkeys(bool& changed) {
    const ImGuiIO& io = ImGui::GetIO();
    std::vector<KeyPress> presses;
    presses.swap(keyPresses_);
    for (const KeyPress& press : presses) {
        if (press.key == GLFW_KEY_F12) {  // not a text key: works in the dialog too
            request_snapshot();
            continue;
        }
        if (io.WantTextInput) continue;
        const bool ctrl = press.mods & GLFW_MOD_CONTROL;
        if (ctrl && press.key == GLFW_KEY_O) {
            open_file_dialog();
        } else if (ctrl && press.key == GLFW_KEY_S) {
            save_scene_dialog();
        } else if (dialog_.visible() || ctrl) {
            continue;  // the dialog has the keyboard
        } else if (press.key == GLFW_KEY_G) {
            scene_.shading = stone::ShadingModel((int(scene_.shading) + 1) % 4);
            changed = true;
        } else if (press.key == GLFW_KEY_P) {  // straight between the two the seed compares
            scene_.shading = scene_.shading == stone::ShadingModel::Phong
                                 ? stone::ShadingModel::Gouraud
                                 : stone::ShadingModel::Phong;
            changed = true;
        } else if (press.key >= GLFW_KEY_1 && press.key <= GLFW_KEY_9) {
            // The view of that place in the pipeline (the labels' numbers); 9 the GPU view.
            const int place = press.key - GLFW_KEY_1;
            mainView_ = place < kViewCount ? int(stone::kPipelineOrder[place]) : kGpuView;
            layout_ = Layout::Single;
            compare_ = Compare::Off;
            changed = true;
        } else if (press.key == GLFW_KEY_V) {
            compare_with_gpu();
            changed = true;
        } else if (press.key == GLFW_KEY_C) {
            compare_ = Compare((int(compare_) + 1) % 4);
            layout_ = Layout::Single;
            changed = true;
        } else if (press.key == GLFW_KEY_ESCAPE && inspectAt_) {
            inspectAt_.reset();
            changed = true;
        } else if (press.key == GLFW_KEY_F) {
            frame_mesh();
            changed = true;
        }
    }
}

void Lab::submit_if_changed(bool changed) {
    if (pendingWidth_ != settings_.width || pendingHeight_ != settings_.height) {
        settings_.width = pendingWidth_;
        settings_.height = pendingHeight_;
        changed = true;
    }
    const std::uint32_t views = full_size_views();
    const std::uint32_t thumbnails = showThumbnails_ ? (1u << kViewCount) - 1 : 0;
    const double now = glfwGetTime();
    bool thumbnailsDue = now - thumbnailsSubmittedAt_ >= 1.0 / kThumbnailsPerSecond;
    // A view that was not resolved became visible: draw again, with it.
    if ((views & ~submittedViews_) || (thumbnails & ~submittedThumbnails_)) {
        changed = true;
        thumbnailsDue = true;
    }
    submittedViews_ = views;
    submittedThumbnails_ = thumbnails;
    if (changed || version_ == 0) {
        ++version_;
        submit_job(views, thumbnailsDue ? thumbnails : 0);
    } else if (thumbnails && thumbnailsVersion_ != version_ && !worker_.busy()) {
        submit_job(views, thumbnails);  // nothing changed since: the thumbnails catch up
    }
}

void Lab::submit_job(std::uint32_t views, std::uint32_t thumbnails) {
    RenderJob job;
    gpuSide_.reset();
    job.scene = shown_scene();
    job.meshShare = meshShare_;
    stone::RenderSettings chosen = settings_;
    if (compare_ != Compare::Off) {
        // Both sides at one camera and size, each within the frame budget; one renderer draws
        // them in turn with the same threads.
        CompareJob b{job.scene, settings_};
        b.meshShare = apply_side(compareSides_[1], b.scene, b.settings);
        b.settings = budget_settings(b.settings);
        b.settings.timeSeconds = time_;
        if (compareSides_[1].gpu)
            gpuSide_ = std::move(b);
        else
            job.compare = std::move(b);
        job.meshShare = apply_side(compareSides_[0], job.scene, chosen);
    } else if (layout_ == Layout::Single && mainView_ == kGpuView) {
        gpuSide_ = CompareJob{job.scene, settings_};
        gpuSide_->settings.timeSeconds = time_;
    }
    gpuSideVersion_ = version_;
    job.settings = budget_settings(chosen);
    submittedBudgeted_ = job.settings.renderScale != chosen.renderScale ||
                         job.settings.supersample != chosen.supersample;
    job.settings.timeSeconds = time_;
    job.views = views;
    job.thumbnails = thumbnails;
    job.thumbnailWidth = thumbnailWidth_;
    job.thumbnailHeight = thumbnailHeight_;
    if (inspectAt_)
        job.inspect = glm::ivec2(
            std::clamp(int(inspectAt_->x * float(job.settings.width)), 0, job.settings.width - 1),
            std::clamp(int(inspectAt_->y * float(job.settings.height)), 0,
                       job.settings.height - 1));
    job.version = version_;
    if (thumbnails) {
        thumbnailsVersion_ = version_;
        thumbnailsSubmittedAt_ = glfwGetTime();
    }
    worker_.submit(std::move(job));
}

float Lab::apply_side(const CompareSide& side, stone::Scene& scene,
                      stone::RenderSettings& settings) const {
    const std::vector<stone::QualityPreset>& presets = stone::quality_presets();
    float share = meshShare_;
    if (side.preset >= 0 && side.preset < int(presets.size())) {
        stone::apply_quality_preset(presets[std::size_t(side.preset)], scene, settings);
        share = app::preset_share(presets[std::size_t(side.preset)], scene.mesh, settings);
    }
    scene.shading = side.model;
    return share;
}

std::string Lab::side_name(const CompareSide& side) const {
    const std::vector<stone::QualityPreset>& presets = stone::quality_presets();
    return std::string(side.gpu ? "OpenGL " : "") + stone::to_string(side.model) + ", " +
           (side.preset >= 0 && side.preset < int(presets.size())
                ? std::string(presets[std::size_t(side.preset)].name) + " settings"
                : std::string("panel settings"));
}

const char* to_string(Compare mode) {
    switch (mode) {
        case Compare::Off:
            return "off";
        case Compare::SideBySide:
            return "side_by_side";
        case Compare::Wipe:
            return "wipe";
        case Compare::Difference:
            return "difference";
    }
    return "off";
}

stone::RenderSettings Lab::budget_settings(const stone::RenderSettings& chosen) const {
    stone::RenderSettings s = chosen;
    if (!interacting_ || !(frameBudgetMs_ > 0.0f)) return s;
    // Fewer samples first (they cost their square and the eye misses them in motion), then a
    // lower render scale.
    while (s.supersample > 1 && s.renderScale * float(s.supersample) > budgetScale_)
        s.supersample /= 2;
    if (s.renderScale * float(s.supersample) > budgetScale_)
        s.renderScale = std::clamp(budgetScale_, kMinRenderScale, s.renderScale);
    return s;
}

// Pixel work grows with the square of the linear scale: a frame that took t ms at scale e says
// e * sqrt(budget / t) fits. Half-way steps (in the logarithm) keep one slow frame from halving
// the picture.
void Lab::learn_budget_scale(const RenderedFrame& frame) {
    // Both sides of a comparison the worker draws (a GPU side is drawn on the UI thread).
    const double ms = frame.stats.times.totalMs + (gpu_drawn() ? 0.0 : frame.compareMs);
    if (!(frameBudgetMs_ > 0.0f) || !(ms > 0.0)) return;
    const float drawn = frame.renderScale * float(frame.supersample);
    const float fits = drawn * float(std::sqrt(frameBudgetMs_ / ms));
    budgetScale_ = std::clamp(std::sqrt(budgetScale_ * fits), kMinRenderScale, 4.0f);
}

void Lab::take_finished_frame() {
    RenderedFrame frame;
    if (!worker_.take(frame)) return;
    ++rateShownFrames_;
    if (frame.error.empty()) learn_budget_scale(frame);
    if (frame.thumbnailsVersion) shownThumbnailsVersion_ = frame.thumbnailsVersion;
    // The GPU side of this frame's own job (a frame of an earlier job, drawn from other scene
    // or settings, gets none).
    if (frame.error.empty() && gpuSide_ && frame.version == gpuSideVersion_ &&
        frame.views[int(stone::View::Color)].width > 0)
        draw_gpu_side(frame);
    if (frame.error.empty()) {
        for (int v = 0; v < kViewCount; ++v) {
            if (frame.views[v].width > 0) textures_[v]->upload(frame.views[v]);
            if (frame.thumbnails[v].width > 0) thumbnailTextures_[v]->upload(frame.thumbnails[v]);
        }
        if (frame.compared) {
            if (!compareTexture_) compareTexture_ = std::make_unique<ViewTexture>();
            if (!differenceTexture_) differenceTexture_ = std::make_unique<ViewTexture>();
            compareTexture_->upload(frame.compareView);
            differenceTexture_->upload(frame.difference);
        }
        push_history(frameMs_, float(frame.stats.times.totalMs));
    }
    shown_ = std::move(frame);
}

bool Lab::gpu_drawn() const {
    return compare_ != Compare::Off ? compareSides_[1].gpu
                                    : layout_ == Layout::Single && mainView_ == kGpuView;
}

void Lab::compare_with_gpu() {
    if (compare_ != Compare::Off && compareSides_[1].gpu) {
        compare_ = Compare::Off;
        return;
    }
    compare_ = Compare::Difference;
    layout_ = Layout::Single;
    compareSides_ = {{{scene_.shading, -1, false}, {scene_.shading, -1, true}}};
}

void Lab::draw_gpu_side(RenderedFrame& frame) {
    const stone::Image8& a = frame.views[int(stone::View::Color)];
    stone::RenderSettings settings = gpuSide_->settings;
    settings.width = a.width;
    settings.height = a.height;
    try {
        if (!gpu_) gpu_ = std::make_unique<stone::gl::Renderer>();
        const double start = glfwGetTime();
        frame.compareView = gpu_->render(gpuSide_->scene, settings);
        frame.compareMs = (glfwGetTime() - start) * 1000.0;
    } catch (const std::exception& e) {
        status_ = std::string("GPU view: ") + e.what();
        statusIsError_ = true;
        frame.compared = false;
        return;
    }
    frame.compared = true;
    frame.difference = stone::error_heatmap(a, frame.compareView);
    frame.compareError = stone::compare_images(a, frame.compareView);
}

// ---- 3. Views ----------------------------------------------------------------------------------

void Lab::remember(const std::string& name) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    layoutRects_[name] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

void Lab::draw_view_image(const ViewTexture& t, const Rect& area, Rect& shown) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    shown = fit(area, t.width(), t.height());
    if (t.empty()) {
        draw->AddText(ImVec2(area.x + px(8), area.y + px(8)), IM_COL32(200, 200, 200, 255),
                      "rendering...");
        return;
    }
    draw_opaque_image(t, ImVec2(shown.x, shown.y), ImVec2(shown.x + shown.w, shown.y + shown.h),
                      0.0f);
}

void Lab::draw_opaque_image(const ViewTexture& t, const ImVec2& from, const ImVec2& to, float u0) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    // The image is opaque: drawn without blending, so a software OpenGL (llvmpipe under Xvfb,
    // whose threads share the cores with the rasterizer) does not read back what lies under it.
    draw->AddCallback([](const ImDrawList*, const ImDrawCmd*) { glDisable(GL_BLEND); }, nullptr);
    draw->AddImage(ImTextureID(std::uintptr_t(t.id())), from, to, ImVec2(u0, 0.0f),
                   ImVec2(1.0f, 1.0f));
    draw->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
}

void Lab::draw_views(bool& changed) {
    take_finished_frame();
    const ImGuiIO& io = ImGui::GetIO();
    const float panelWidth = std::min(px(380.0f), io.DisplaySize.x * 0.4f);
    const Rect all{panelWidth, 0.0f, std::max(1.0f, io.DisplaySize.x - panelWidth),
                   std::max(1.0f, io.DisplaySize.y)};
    ImGui::SetNextWindowPos(ImVec2(all.x, all.y));
    ImGui::SetNextWindowSize(ImVec2(all.w, all.h));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::Begin("##views", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                     ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoSavedSettings |
                     ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBackground);
    ImGui::PopStyleVar();
    ImDrawList* draw = ImGui::GetWindowDrawList();

    // Thumbnails: every view of the same frame along the bottom; a click enlarges one.
    const float pad = px(6.0f);
    const float thumbW = (all.w - pad * (kViewCount + 1)) / kViewCount;
    // The main view's aspect (side by side, each side is half of it): the thumbnails' height
    // follows it, and the view's height the thumbnails'.
    const float sides = layout_ == Layout::Single && compare_ == Compare::SideBySide ? 2.0f : 1.0f;
    const float viewAspect =
        shown_.height > 0 ? sides * float(shown_.width) / float(shown_.height) : 16.0f / 9.0f;
    const float thumbH =
        showThumbnails_
            ? std::clamp(thumbW / viewAspect, std::min(px(20.0f), all.h * 0.3f), all.h * 0.3f)
            : 0.0f;
    // Two lines under each thumbnail: its place and stage in the pipeline, then the view.
    const float labelH = showThumbnails_ ? 2.0f * ImGui::GetTextLineHeightWithSpacing() : 0.0f;
    const Rect viewport{all.x, all.y, all.w, std::max(1.0f, all.h - thumbH - labelH - pad * 2)};
    thumbnailWidth_ = std::max(1, int(thumbW));
    thumbnailHeight_ = std::max(1, int(thumbH));

    // The render size follows the viewport (or one 2x2 cell) times the render scale.
    const bool comparing = layout_ == Layout::Single && compare_ != Compare::Off;
    const Rect cell = layout_ == Layout::Grid
                          ? Rect{viewport.x, viewport.y, viewport.w * 0.5f, viewport.h * 0.5f}
                      : comparing && compare_ == Compare::SideBySide
                          ? Rect{viewport.x, viewport.y, viewport.w * 0.5f, viewport.h}
                          : viewport;
    // In framebuffer pixels: where the window system scales windows (a HiDPI display on Wayland
    // or macOS), a window unit holds several of them.
    const ImVec2 fb = io.DisplayFramebufferScale;
    pendingWidth_ = std::clamp(int(std::lround(cell.w * fb.x * renderScale_)), 1, 8192);
    pendingHeight_ = std::clamp(int(std::lround(cell.h * fb.y * renderScale_)), 1, 8192);

    ImGui::SetCursorScreenPos(ImVec2(viewport.x, viewport.y));
    ImGui::InvisibleButton("##viewport", ImVec2(viewport.w, viewport.h),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    remember("viewport");
    changed |= viewport_input(viewport);

    draw_main_views(viewport, cell, draw);
    if (showThumbnails_)
        draw_thumbnails(all.x, viewport.y + viewport.h + pad, thumbW, thumbH, labelH, draw);
    ImGui::End();
}

// The viewport: the comparison, the one view shown large (or the accuracy heatmap), or the 2x2
// grid of `cell`s.
void Lab::draw_main_views(const Rect& viewport, const Rect& cell, ImDrawList* draw) {
    if (layout_ == Layout::Single && compare_ != Compare::Off) {
        draw_comparison(viewport, draw);
    } else if (layout_ == Layout::Single && mainView_ == kGpuView) {
        draw_gpu_view(viewport, draw);
    } else if (layout_ == Layout::Single) {
        Rect shown;
        const bool heatmap = showAccuracy_ && accuracyTexture_ && !accuracyTexture_->empty();
        draw_view_image(heatmap ? *accuracyTexture_ : *textures_[mainView_], viewport, shown);
        if (heatmap && !accuracyRows_.empty()) {
            char label[160];
            std::snprintf(label, sizeof label,
                          "FLIP against the reference: mean %.5f, PSNR %.1f dB (black = "
                          "indistinguishable, white = most visible)",
                          accuracyRows_[0].flipMean, accuracyRows_[0].psnrDb);
            draw->AddText(ImVec2(shown.x + px(6), shown.y + shown.h - px(20)),
                          IM_COL32(255, 255, 255, 230), label);
        }
        layoutRects_["viewport_image"] = shown;
        mainImage_ = shown;
        draw_overlays(shown);
    } else {
        for (int i = 0; i < 4; ++i) {
            const Rect c{viewport.x + (i % 2) * cell.w, viewport.y + (i / 2) * cell.h, cell.w,
                         cell.h};
            Rect shown;
            draw_view_image(*textures_[gridViews_[i]], c, shown);
            layoutRects_["grid_" + std::to_string(i)] = shown;
            draw->AddText(ImVec2(c.x + px(6), c.y + px(4)), IM_COL32(255, 255, 255, 230),
                          view_label(stone::View(gridViews_[i])).c_str());
            if (gridViews_[i] == 0) draw_overlays(shown);
        }
    }
}

// Every view of the same frame in pipeline order along the bottom, from (x, y), each labelled
// with its place and stage; a click enlarges one.
void Lab::draw_thumbnails(float x, float y, float thumbW, float thumbH, float labelH,
                          ImDrawList* draw) {
    const float pad = px(6.0f);
    for (int i = 0; i < kViewCount; ++i) {  // in pipeline order
        const int v = int(stone::kPipelineOrder[i]);
        const Rect slot{x + pad + i * (thumbW + pad), y, thumbW, thumbH};
        ImGui::SetCursorScreenPos(ImVec2(slot.x, slot.y));
        ImGui::PushID(v);
        if (ImGui::InvisibleButton("##thumb", ImVec2(slot.w, slot.h + labelH))) {
            mainView_ = v;
            layout_ = Layout::Single;
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s. Click to enlarge into the main viewport",
                              view_label(stone::View(v)).c_str());
        ImGui::PopID();
        Rect shown;
        draw_view_image(*thumbnailTextures_[v], slot, shown);
        layoutRects_[std::string("thumb_") + stone::to_string(stone::View(v))] = shown;
        const bool active = layout_ == Layout::Single && mainView_ == v;
        draw->AddRect(ImVec2(slot.x - 1, slot.y - 1),
                      ImVec2(slot.x + slot.w + 1, slot.y + slot.h + 1),
                      active ? IM_COL32(255, 200, 60, 255) : IM_COL32(90, 90, 90, 255));
        draw->PushClipRect(ImVec2(slot.x, slot.y + slot.h),
                           ImVec2(slot.x + slot.w, slot.y + slot.h + labelH + px(2)), true);
        const std::string stage = std::to_string(i + 1) + " " + stone::stage_of(stone::View(v));
        draw->AddText(ImVec2(slot.x, slot.y + slot.h + px(2)), IM_COL32(220, 220, 220, 255),
                      stage.c_str());
        draw->AddText(ImVec2(slot.x, slot.y + slot.h + px(2) + labelH * 0.5f),
                      IM_COL32(160, 160, 160, 255), stone::to_string(stone::View(v)));
        draw->PopClipRect();
    }
}

void Lab::draw_comparison(const Rect& viewport, ImDrawList* draw) {
    const ViewTexture& a = *textures_[int(stone::View::Color)];
    const bool haveB = shown_.compared && compareTexture_ && !compareTexture_->empty();
    const ImU32 white = IM_COL32(255, 255, 255, 230);
    const float line = ImGui::GetTextLineHeightWithSpacing();
    Rect shown;
    if (compare_ == Compare::Difference && haveB) {
        draw_view_image(*differenceTexture_, viewport, shown);
    } else if (compare_ == Compare::SideBySide) {
        const Rect left{viewport.x, viewport.y, viewport.w * 0.5f, viewport.h};
        const Rect right{viewport.x + viewport.w * 0.5f, viewport.y, viewport.w * 0.5f, viewport.h};
        draw_view_image(a, left, shown);
        Rect shownB;
        if (haveB) {
            draw_view_image(*compareTexture_, right, shownB);
            layoutRects_["compare_b"] = shownB;
            draw->AddText(ImVec2(shownB.x + px(6), shownB.y + line + px(4)), white,
                          ("B: " + side_name(compareSides_[1])).c_str());
        }
    } else {  // the wipe: A left of the divider, B right of it
        draw_view_image(a, viewport, shown);
        if (haveB) {
            const float x = shown.x + wipe_ * shown.w;
            draw_opaque_image(*compareTexture_, ImVec2(x, shown.y),
                              ImVec2(shown.x + shown.w, shown.y + shown.h), wipe_);
            draw->AddLine(ImVec2(x, shown.y), ImVec2(x, shown.y + shown.h), white, px(2.0f));
            draw->AddCircleFilled(ImVec2(x, shown.y + shown.h * 0.5f), px(7.0f), white);
            layoutRects_["wipe_divider"] = {x - px(7), shown.y, px(14), shown.h};
            draw->AddText(ImVec2(x + px(6), shown.y + line + px(4)), white,
                          ("B: " + side_name(compareSides_[1])).c_str());
        }
    }
    layoutRects_["viewport_image"] = shown;
    mainImage_ = shown;
    draw->AddText(ImVec2(shown.x + px(6), shown.y + line + px(4)), white,
                  compare_ == Compare::Difference ? ("|A - B|: " + side_name(compareSides_[0]) +
                                                     " against " + side_name(compareSides_[1]))
                                                        .c_str()
                                                  : ("A: " + side_name(compareSides_[0])).c_str());
    if (haveB) {
        const stone::ImageError& e = shown_.compareError;
        const std::string flip = compareSides_[1].gpu ? ", mean FLIP " + gpu_flip_text() : "";
        char caption[240];
        std::snprintf(
            caption, sizeof caption,
            "A against B: PSNR %.1f dB, max %.0f/255, mean %.2f/255%s   (A %.1f ms, B %.1f "
            "ms; C: next mode)",
            e.psnrDb, e.maxAbsError * 255.0, e.meanAbsError * 255.0, flip.c_str(),
            shown_.stats.times.totalMs, shown_.compareMs);
        draw->AddText(ImVec2(viewport.x + px(6), viewport.y + viewport.h - line), white, caption);
    }
    draw_overlays(shown);
}

std::string Lab::gpu_flip_text() const {
    if (gpuFlip_ < 0.0) return "...";
    char text[48];
    std::snprintf(text, sizeof text, "%.4f%s", gpuFlip_,
                  gpuFlipVersion_ == shown_.version ? "" : " (an earlier frame)");
    return text;
}

void Lab::draw_gpu_view(const Rect& viewport, ImDrawList* draw) {
    Rect shown;
    const bool have = shown_.compared && compareTexture_ && !compareTexture_->empty();
    if (have) {
        draw_view_image(*compareTexture_, viewport, shown);
    } else {
        shown = viewport;
        draw->AddText(ImVec2(viewport.x + px(8), viewport.y + px(8)), IM_COL32(200, 200, 200, 255),
                      "rendering...");
    }
    layoutRects_["viewport_image"] = shown;
    mainImage_ = shown;
    const ImU32 white = IM_COL32(255, 255, 255, 230);
    const float line = ImGui::GetTextLineHeightWithSpacing();
    draw->AddText(ImVec2(shown.x + px(6), shown.y + line + px(4)), white,
                  ("GPU view: " + side_name({scene_.shading, -1, true})).c_str());
    if (have) {
        const stone::ImageError& e = shown_.compareError;
        char caption[240];
        std::snprintf(caption, sizeof caption,
                      "against the CPU: PSNR %.1f dB, max %.0f/255, mean FLIP %s   (GPU %.1f ms; "
                      "V: their difference)",
                      e.psnrDb, e.maxAbsError * 255.0, gpu_flip_text().c_str(), shown_.compareMs);
        draw->AddText(ImVec2(viewport.x + px(6), viewport.y + viewport.h - line), white, caption);
    }
    draw_overlays(shown);
}

bool Lab::viewport_input(const Rect& area) {
    const ImGuiIO& io = ImGui::GetIO();
    bool moved = false;
    // A press on the wipe's divider drags it instead of orbiting.
    if (ImGui::IsItemActivated())
        draggingWipe_ = compare_ == Compare::Wipe && layout_ == Layout::Single &&
                        std::fabs(io.MousePos.x - (mainImage_.x + wipe_ * mainImage_.w)) < px(10);
    if (draggingWipe_ && ImGui::IsItemActive() && mainImage_.w > 0) {
        wipe_ = std::clamp((io.MousePos.x - mainImage_.x) / mainImage_.w, 0.0f, 1.0f);
        return false;  // the frames drawn already hold both sides
    }
    // The frame a press activates the view, the mouse's delta is its motion before the press.
    if (ImGui::IsItemActive() && !ImGui::IsItemActivated()) {
        const ImVec2 d = io.MouseDelta;
        if (d.x != 0.0f || d.y != 0.0f) {
            if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
                orbit_rotate(orbit_, d.x, d.y);
                moved = true;
            } else if (ImGui::IsMouseDown(ImGuiMouseButton_Right) ||
                       ImGui::IsMouseDown(ImGuiMouseButton_Middle)) {
                const float h = layout_ == Layout::Single ? area.h : area.h * 0.5f;
                orbit_pan(orbit_, scene_.camera.fovYDegrees, d.x, d.y, h);
                moved = true;
            }
        }
    }
    if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) {
        orbit_zoom(orbit_, io.MouseWheel);
        moved = true;
    }
    // A click that did not drag, or hovering with shift held, inspects the pixel under the mouse
    // (the main view only: the grid's cells are smaller copies). Not while text is typed: shift
    // then makes capitals.
    const bool clicked = ImGui::IsItemDeactivated() && !draggingWipe_ &&
                         io.MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < px(4.0f) * px(4.0f) &&
                         ImGui::IsMouseReleased(ImGuiMouseButton_Left);
    const bool shiftHover =
        ImGui::IsItemHovered() && io.KeyShift && !io.WantTextInput && !dialog_.visible();
    if (layout_ == Layout::Single && (clicked || shiftHover) && mainImage_.w > 0 &&
        mainImage_.h > 0) {
        // The pointer's screen pixel shows the image where its centre lies.
        const glm::vec2 at((io.MousePos.x + 0.5f - mainImage_.x) / mainImage_.w,
                           (io.MousePos.y + 0.5f - mainImage_.y) / mainImage_.h);
        if (at.x >= 0 && at.x < 1 && at.y >= 0 && at.y < 1 && (!inspectAt_ || *inspectAt_ != at)) {
            inspectAt_ = at;
            moved = true;
        }
    }
    return moved;
}

void Lab::draw_overlays(const Rect& shown) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->PushClipRect(ImVec2(shown.x, shown.y), ImVec2(shown.x + shown.w, shown.y + shown.h),
                       true);
    char line[320];
    // The scale and samples in use, and whether the frame budget lowered them.
    auto samples = [](int n) { return n == 4 ? "4x4" : n == 2 ? "2x2" : "1x1"; };
    char drawnAt[96] = "";
    if (shown_.renderScale != settings_.renderScale || shown_.supersample != settings_.supersample)
        std::snprintf(drawnAt, sizeof drawnAt, "  frame budget: drawn at %.2f %s (chosen %.2f %s)",
                      shown_.renderScale, samples(shown_.supersample), settings_.renderScale,
                      samples(settings_.supersample));
    else if (shown_.renderScale != 1.0f || shown_.supersample != 1)
        std::snprintf(drawnAt, sizeof drawnAt, "  drawn at %.2f %s", shown_.renderScale,
                      samples(shown_.supersample));
    // Frame rates once a second has been counted (until then they would read 0).
    char rates[64] = "measuring fps";
    if (rateKnown_)
        std::snprintf(rates, sizeof rates, "%.0f fps (window %.0f)", shownFps_, windowFps_);
    std::snprintf(
        line, sizeof line, "%s  %.1f ms  %s  %llu tris drawn  %dx%d%s",
        stone::to_string(compare_ != Compare::Off ? compareSides_[0].model : scene_.shading),
        shown_.stats.times.totalMs, rates, (unsigned long long)shown_.stats.trianglesDrawn,
        shown_.width, shown_.height, drawnAt);
    draw->AddText(ImVec2(shown.x + px(6), shown.y + px(4)), IM_COL32(255, 255, 255, 220), line);
    if (!shown_.error.empty())
        draw->AddText(
            ImVec2(shown.x + px(6), shown.y + ImGui::GetTextLineHeightWithSpacing() + px(4)),
            IM_COL32(255, 110, 90, 255), shown_.error.c_str());

    if ((showGizmos_ || wireframe_ || inspectAt_ || showFaceNormals_ || showVertexNormals_) &&
        shown_.width > 0 && shown_.error.empty()) {
        glm::mat4 clipFromWorld;
        try {
            clipFromWorld =
                stone::clip_from_view(shown_.camera, float(shown_.width) / float(shown_.height)) *
                stone::view_from_world(shown_.camera);
        } catch (const std::exception&) {
            draw->PopClipRect();
            return;
        }
        auto project = [&](glm::vec3 world, ImVec2& out, float* w = nullptr) {
            const glm::vec4 c = clipFromWorld * glm::vec4(world, 1.0f);
            if (!(c.w > shown_.camera.nearPlane)) return false;
            out = ImVec2(shown.x + (c.x / c.w * 0.5f + 0.5f) * shown.w,
                         shown.y + (0.5f - c.y / c.w * 0.5f) * shown.h);
            if (w) *w = c.w;
            return true;
        };
        const float focal = stone::clip_from_view(shown_.camera, 1.0f)[1][1] * shown.h * 0.5f;

        if (wireframe_ && scene_.mesh && scene_.mesh->triangle_count() <= kWireframeMaxTriangles) {
            const stone::Mesh& m = *scene_.mesh;
            std::vector<ImVec2> screen(m.positions.size());
            std::vector<char> ok(m.positions.size());
            for (std::size_t i = 0; i < m.positions.size(); ++i)
                ok[i] = project(glm::vec3(scene_.worldFromObject * glm::vec4(m.positions[i], 1.0f)),
                                screen[i]);
            for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
                const std::uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
                if (!ok[a] || !ok[b] || !ok[c]) continue;
                const float area = (screen[b].x - screen[a].x) * (screen[c].y - screen[a].y) -
                                   (screen[c].x - screen[a].x) * (screen[b].y - screen[a].y);
                if (settings_.backfaceCulling && area >= 0.0f)
                    continue;  // y down: front is negative
                draw->AddTriangle(screen[a], screen[b], screen[c], IM_COL32(120, 255, 160, 110));
            }
        }
        if (showGizmos_) {
            const ImU32 yellow = IM_COL32(255, 230, 80, 255);
            for (const stone::PointLight& p : scene_.lights.point) {
                ImVec2 s;
                float w = 1.0f;
                if (!p.enabled || !project(p.position, s, &w)) continue;
                draw->AddCircleFilled(s, px(5.0f), yellow);
                const float r = stone::point_radius_at(p, time_) * focal / w;
                if (r > 2.0f && r < 1e5f) draw->AddCircle(s, r, IM_COL32(255, 230, 80, 150), 64);
            }
            for (const stone::SpotLight& sp : scene_.lights.spot) {
                ImVec2 a, b;
                if (!sp.enabled || !project(sp.position, a)) continue;
                draw->AddCircleFilled(a, px(5.0f), IM_COL32(120, 200, 255, 255));
                const glm::vec3 dir = stone::safe_normalize(sp.direction, {0, -1, 0});
                if (project(sp.position + dir * std::min(sp.range, orbit_.distance * 0.5f), b))
                    draw->AddLine(a, b, IM_COL32(120, 200, 255, 255), px(2.0f));
            }
            for (const stone::DirectionalLight& d : scene_.lights.directional) {
                ImVec2 a, b;
                if (!d.enabled) continue;
                const glm::vec3 dir = stone::safe_normalize(d.direction, {0, -1, 0});
                const glm::vec3 end = orbit_.target;
                if (!project(end - dir * orbit_.distance * 0.35f, a) || !project(end, b)) continue;
                draw->AddLine(a, b, IM_COL32(255, 255, 255, 230), px(2.0f));
                draw->AddCircleFilled(b, px(4.0f), IM_COL32(255, 255, 255, 230));
                draw->AddCircle(a, px(7.0f), IM_COL32(255, 255, 255, 230));
            }
        }
        draw_teaching_overlays(shown, draw,
                               [&](glm::vec3 world, ImVec2& out) { return project(world, out); });
    }
    draw->PopClipRect();
}

void Lab::draw_teaching_overlays(const Rect& shown, ImDrawList* draw,
                                 const std::function<bool(glm::vec3, ImVec2&)>& project) {
    const glm::vec3 eye = shown_.camera.eye;
    // A line from `from` along unit `direction`, `length` world units long per unit of distance
    // from the eye (so every arrow looks about as long), with a label at its tip.
    // Without a label, a plain line (the mesh's many normals).
    const auto arrow = [&](glm::vec3 from, glm::vec3 direction, float length, ImU32 colour,
                           const char* label) {
        ImVec2 a, b;
        const float scale = length * glm::length(from - eye);
        if (!project(from, a) || !project(from + direction * scale, b)) return;
        draw->AddLine(a, b, colour, px(label ? 2.0f : 1.0f));
        if (!label) return;
        draw->AddCircleFilled(b, px(3.0f), colour);
        draw->AddText(ImVec2(b.x + px(4), b.y - px(8)), colour, label);
    };
    if ((showFaceNormals_ || showVertexNormals_) && scene_.mesh &&
        scene_.mesh->triangle_count() <= kWireframeMaxTriangles) {
        const stone::Mesh& m = *scene_.mesh;
        const glm::mat4& world = scene_.worldFromObject;
        const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(world)));
        const auto at = [&](std::uint32_t i) {
            return glm::vec3(world * glm::vec4(m.positions[i], 1));
        };
        // Only those facing the camera: the others lie behind the surface.
        if (showFaceNormals_)
            for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
                const glm::vec3 a = at(m.indices[t]), b = at(m.indices[t + 1]),
                                c = at(m.indices[t + 2]);
                const glm::vec3 n = stone::safe_normalize(glm::cross(b - a, c - a));
                const glm::vec3 centre = (a + b + c) / 3.0f;
                if (glm::dot(n, eye - centre) > 0.0f)
                    arrow(centre, n, 0.025f, IM_COL32(255, 140, 60, 200), nullptr);
            }
        if (showVertexNormals_)
            for (std::size_t i = 0; i < m.positions.size(); ++i) {
                const glm::vec3 p = at(std::uint32_t(i));
                const glm::vec3 n = stone::safe_normalize(normalMatrix * m.normals[i]);
                if (glm::dot(n, eye - p) > 0.0f)
                    arrow(p, n, 0.025f, IM_COL32(90, 200, 255, 200), nullptr);
            }
    }
    if (!inspectAt_) return;
    const ImVec2 mark(shown.x + inspectAt_->x * shown.w, shown.y + inspectAt_->y * shown.h);
    draw->AddCircle(mark, px(6.0f), IM_COL32(255, 255, 255, 255), 16, px(1.5f));
    draw->AddCircle(mark, px(7.5f), IM_COL32(0, 0, 0, 200), 16, px(1.0f));
    const stone::PixelInspection& p = shown_.inspection;
    if (!p.inside || !p.surface) return;
    char label[96];
    arrow(p.position, p.normal, 0.12f, IM_COL32(255, 255, 255, 255), "N");
    arrow(p.position, p.toViewer, 0.12f, IM_COL32(180, 180, 180, 255), "V");
    for (std::size_t i = 0; i < p.lights.size(); ++i) {
        const stone::LightTerms& l = p.lights[i];
        std::snprintf(label, sizeof label, "L%zu  N.L %.2f", i, l.nDotL);
        arrow(p.position, l.toLight, 0.12f, IM_COL32(255, 220, 60, 255), label);
        // H and R of a light behind the surface, or out of its reach, light nothing.
        if (!(l.nDotL > 0.0f) || !(l.attenuation * l.cone > 0.0f)) continue;
        std::snprintf(label, sizeof label, "H%zu  N.H %.2f", i, l.nDotH);
        arrow(p.position, l.half, 0.09f, IM_COL32(80, 230, 230, 255), label);
        const glm::vec3 r = 2.0f * glm::dot(p.normal, l.toLight) * p.normal - l.toLight;
        std::snprintf(label, sizeof label, "R%zu  R.V %.2f", i, glm::dot(r, p.toViewer));
        arrow(p.position, stone::safe_normalize(r), 0.09f, IM_COL32(240, 110, 240, 255), label);
    }
}

// ---- 4. Files ----------------------------------------------------------------------------------

void Lab::open_file_dialog() {
    dialogPurpose_ = DialogPurpose::OpenFile;
    std::vector<std::string> extensions = stone::mesh_extensions();
    extensions.push_back(".json");
    dialog_.open(FileDialog::Mode::Open, "Open mesh or scene",
                 fs::path(scene_.meshPath).parent_path().string(), extensions);
}

void Lab::save_scene_dialog() {
    dialogPurpose_ = DialogPurpose::SaveScene;
    dialog_.open(FileDialog::Mode::Save, "Save scene", "", {".json"}, "scene.json");
}

void Lab::open_path(const std::string& path) {
    if (load_.running()) {
        status_ = "still loading " + load_.path() + "; cancel it first";
        statusIsError_ = true;
        return;
    }
    if (!is_openable(path)) {
        const std::string message =
            path + ": not a mesh (.obj .ply .off .stl .gltf .glb) or scene (.json)";
        status_ = message;
        statusIsError_ = true;
        if (dialog_.visible()) dialog_.set_error(message);
        return;
    }
    load_.start(path);
    dialog_.set_busy(true);
    status_ = "loading " + path;
    statusIsError_ = false;
}

void Lab::poll_load() {
    std::optional<LoadOutcome> out = load_.poll();
    if (!out) return;
    dialog_.set_busy(false);
    if (!out->error.empty()) {
        status_ = out->error;  // the current scene stays
        statusIsError_ = true;
        std::fprintf(stderr, "error: %s\n", out->error.c_str());
        if (dialog_.visible()) dialog_.set_error(out->error);
        return;
    }
    std::error_code ec;
    const std::string absolute = fs::absolute(out->path, ec).string();
    if (out->isScene) {
        warnings_ = out->scene->warnings;
        adopt_scene(std::move(out->scene->scene),
                    out->scene->settings);  // mesh path already absolute
    } else {
        warnings_ = out->mesh->warnings;
        stone::open_mesh(scene_, std::make_shared<const stone::Mesh>(std::move(out->mesh->mesh)),
                         absolute, aspect());
        adopt_camera();
    }
    for (const std::string& w : warnings_) std::fprintf(stderr, "warning: %s\n", w.c_str());
    status_ = "loaded " + out->path + " (" + mesh_size_text(*scene_.mesh) +
              (warnings_.empty() ? "" : ", " + std::to_string(warnings_.size()) + " warnings") +
              ")";
    statusIsError_ = false;
    add_recent(absolute);
    if (dialogPurpose_ == DialogPurpose::OpenFile) dialog_.close();
    ++version_;  // force a new frame even if nothing else changed
    submit_if_changed(true);
}

void Lab::adopt_scene(stone::Scene scene, const std::optional<stone::RenderSettings>& settings) {
    scene_ = std::move(scene);
    adopt_camera();
    if (settings) stone::copy_scene_settings(*settings, settings_);
}

void Lab::adopt_camera() {
    orbit_ = orbit_from_camera(scene_.camera);
    homeCamera_ = scene_.camera;
}

stone::Scene Lab::shown_scene() const {
    stone::Scene shown = scene_;
    shown.camera = camera_from_orbit(scene_.camera, orbit_);
    return shown;
}

void Lab::poll_accuracy() {
    if (gpuFlipJob_.valid() &&
        gpuFlipJob_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        gpuFlip_ = gpuFlipJob_.get();
        gpuFlipVersion_ = gpuFlipJobVersion_;
    }
    // The GPU side's mean FLIP takes about a second at 720p: off the UI thread, one pair at a
    // time, the pair shown once the last is done.
    if (!gpuFlipJob_.valid() && gpu_drawn() && shown_.compared &&
        gpuFlipVersion_ != shown_.version) {
        gpuFlipJobVersion_ = shown_.version;
        gpuFlipJob_ = std::async(std::launch::async,
                                 [a = shown_.views[int(stone::View::Color)],
                                  gpu = shown_.compareView] { return stone::flip(a, gpu).mean; });
    }
    if (cullingJob_.valid() &&
        cullingJob_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        try {
            cullingGain_ = cullingJob_.get();
        } catch (const std::exception& e) {
            status_ = std::string("culling: ") + e.what();
            statusIsError_ = true;
        }
    }
    AccuracyResult result;
    if (!accuracyJob_.take(result)) return;
    if (!result.error.empty()) {
        status_ = "accuracy: " + result.error;
        statusIsError_ = true;
        return;
    }
    accuracyRows_ = std::move(result.rows);
    accuracyWidth_ = result.width;
    accuracyHeight_ = result.height;
    if (!accuracyTexture_) accuracyTexture_ = std::make_unique<ViewTexture>();
    accuracyTexture_->upload(result.heatmap);
    if (!accuracyPlot_) accuracyPlot_ = std::make_unique<ViewTexture>();
    accuracyPlot_->upload(result.plot);
    status_ = "accuracy measured at " + std::to_string(result.width) + "x" +
              std::to_string(result.height);
    statusIsError_ = false;
}

float Lab::aspect() const {
    return settings_.height > 0 ? float(settings_.width) / float(settings_.height) : 16.0f / 9.0f;
}

void Lab::frame_mesh() {
    stone::frame_mesh(scene_, aspect());
    adopt_camera();
}

// ---- 5. Screenshots ----------------------------------------------------------------------------

void Lab::request_snapshot() {
    snapshotRequested_ = true;
    snapshotVersion_ = version_;
}

std::string Lab::snapshot_path() const {
    const fs::path base = fs::path(screenshotPath_.empty() ? "stonelab.png" : screenshotPath_);
    const auto now = std::chrono::system_clock::now();
    const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
    const int ms =
        int(std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() %
            1000);
    std::tm local{};
    localtime_r(&seconds, &local);
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "-%04d%02d%02d-%02d%02d%02d-%03d", local.tm_year + 1900,
                  local.tm_mon + 1, local.tm_mday, local.tm_hour, local.tm_min, local.tm_sec, ms);
    return (base.parent_path() / (base.stem().string() + stamp + ".png")).string();
}

void Lab::write_screenshot(const std::string& path) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    stone::Image8 image;
    image.width = w;
    image.height = h;
    image.rgba.resize(std::size_t(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    const std::size_t row = std::size_t(w) * 4;
    std::vector<std::uint8_t> tmp(row);
    for (int y = 0; y < h / 2; ++y) {  // GL's row 0 is the bottom
        std::uint8_t* a = image.rgba.data() + y * row;
        std::uint8_t* b = image.rgba.data() + (h - 1 - y) * row;
        std::copy(a, a + row, tmp.data());
        std::copy(b, b + row, a);
        std::copy(tmp.data(), tmp.data() + row, b);
    }
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;

    nlohmann::json state;
    for (const auto& [name, r] : layoutRects_) state["rects"][name] = {r.x, r.y, r.w, r.h};
    state["mesh"] = scene_.meshPath;
    state["triangles"] = scene_.mesh ? scene_.mesh->triangle_count() : 0;
    state["points"] = scene_.mesh ? scene_.mesh->points.size() : 0;
    state["triangles_in_frame"] = shown_.stats.trianglesIn;  // at the level of detail drawn
    state["shading"] = stone::to_string(scene_.shading);
    state["status"] = status_;
    state["status_is_error"] = statusIsError_;
    state["frame_version"] = shown_.version;
    state["frame_ms"] = shown_.stats.times.totalMs;
    state["thumbnails_version"] = shownThumbnailsVersion_;
    state["shown_fps"] = shownFps_;
    state["window_fps"] = windowFps_;
    state["render_size"] = {shown_.width, shown_.height};
    state["accuracy"] = nlohmann::json::array();
    for (const AccuracyRow& r : accuracyRows_)
        state["accuracy"].push_back({{"name", r.name},
                                     {"median_ms", r.ms},
                                     {"speedup_vs_balanced", r.speedUp},
                                     {"psnr_db", r.psnrDb},
                                     {"flip_mean", r.flipMean}});
    state["showing_accuracy"] = showAccuracy_;
    state["subpixel_bits"] = settings_.subpixelBits;
    state["supersample"] = settings_.supersample;
    state["mesh_share"] = meshShare_;
    state["drawn_at"] = settings_.renderScale;
    // The shown frame's own, which the frame budget may have lowered.
    state["shown_drawn_at"] = shown_.renderScale;
    state["shown_supersample"] = shown_.supersample;
    state["frame_budget_ms"] = frameBudgetMs_;
    state["ui_scale"] = uiScale_;
    state["font_size"] = ImGui::GetFontSize();
    // What Save scene would write now.
    state["scene"] = nlohmann::json::parse(stone::serialize_scene(shown_scene(), settings_));
    if (inspectAt_) state["inspection"] = app::inspection_json(shown_.inspection);
    if (compare_ != Compare::Off && shown_.compared) {
        const stone::ImageError& e = shown_.compareError;
        state["compare"] = {{"mode", to_string(compare_)},
                            {"a", side_name(compareSides_[0])},
                            {"b", side_name(compareSides_[1])},
                            {"wipe", wipe_},
                            {"psnr_db", e.psnrDb},
                            {"max_error", e.maxAbsError},
                            {"mean_error", e.meanAbsError},
                            {"ms", {shown_.stats.times.totalMs, shown_.compareMs}}};
        if (compareSides_[1].gpu) {
            state["compare"]["opengl"] = stone::gl::renderer_name();
            if (shown_flip_known()) state["compare"]["mean_flip"] = gpuFlip_;
        }
    }
    if (compare_ == Compare::Off && gpu_drawn() && shown_.compared) {
        state["gpu_view"] = {{"opengl", stone::gl::renderer_name()},
                             {"psnr_db", shown_.compareError.psnrDb},
                             {"max_error", shown_.compareError.maxAbsError},
                             {"ms", shown_.compareMs}};
        if (shown_flip_known()) state["gpu_view"]["mean_flip"] = gpuFlip_;
    }
    if (cullingGain_)
        state["culling_gain"] = {{"on_ms", cullingGain_->onMs},
                                 {"off_ms", cullingGain_->offMs},
                                 {"culled", cullingGain_->culled}};
    try {
        stone::write_file(
            path + ".json",
            state.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
        stone::write_png(path, image);  // last: its appearance means both are complete
        ++screenshotsWritten_;
        // The file name alone keeps the status on one line, so the panel below does not move.
        status_ = "screenshot " + fs::path(path).filename().string();
        statusIsError_ = false;
    } catch (const std::exception& e) {
        status_ = std::string("screenshot failed: ") + e.what();
        statusIsError_ = true;
    }
}

}  // namespace lab
