// The lab's settings panel: every renderer setting, each with a tooltip that says what it does
// and what it costs. Each section returns true when it changed something that needs a new frame.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <thread>

#include "lab.h"
#include "presets.h"
#include "stone/assets/scene_io.h"
#include "stone/measure/accuracy.h"
#include "stone/measure/quality.h"
#include "stone/model/math.h"

namespace lab {
namespace {

// Text wrapped at `width` characters of the font's size (formulas need wider lines).
void tip(const char* text, float width = 28.0f) {
    if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * width);
        ImGui::TextUnformatted(text);
        ImGui::PopTextWrapPos();
        ImGui::EndTooltip();
    }
}

// Direction as azimuth (around +y) and elevation; the vector stays unit length.
bool direction_widget(const char* label, glm::vec3& direction) {
    const glm::vec3 d = stone::safe_normalize(direction, {0.0f, -1.0f, 0.0f});
    float azimuth = glm::degrees(std::atan2(d.x, d.z));
    float elevation = glm::degrees(std::asin(std::clamp(d.y, -1.0f, 1.0f)));
    ImGui::PushID(label);
    bool changed = ImGui::SliderFloat("azimuth", &azimuth, -180.0f, 180.0f, "%.0f deg");
    tip("Direction the light travels, around the vertical axis.");
    changed |= ImGui::SliderFloat("elevation", &elevation, -90.0f, 90.0f, "%.0f deg");
    tip("Direction the light travels, up (+) or down (-). -90 shines straight down.");
    if (changed) {
        const float az = glm::radians(azimuth), el = glm::radians(elevation);
        direction = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    }
    glm::vec3 raw = d;
    if (ImGui::DragFloat3("vector", &raw.x, 0.01f, -1.0f, 1.0f, "%.3f")) {
        direction = stone::safe_normalize(raw, d);  // a zero vector keeps the old direction
        changed = true;
    }
    tip("The direction vector itself; it is normalised after every edit.");
    ImGui::PopID();
    return changed;
}

bool falloff_combo(stone::Falloff& falloff) {
    int f = int(falloff);
    const bool changed = ImGui::Combo("falloff", &f, "linear\0quadratic\0inverse square\0");
    tip("linear: 1 - d/r (the original lab). quadratic: its square, a softer edge. inverse "
        "square: physical 1/d^2 windowed to 0 at r; intensity is the value at distance 1.");
    if (changed) falloff = stone::Falloff(f);
    return changed;
}

// The shading model's formula, for its help marker (docs/lighting.md has them all).
const char* shading_formula(stone::ShadingModel model) {
    switch (model) {
        case stone::ShadingModel::Flat:
            return "Flat: lit once per triangle, at its centre with the face normal "
                   "n = normalize(cross(b - a, c - a)):\n"
                   "  diffuse = saturate(ambient + sum radiance * saturate(N.L) * att * cone)\n"
                   "  specular = sum radiance * specular * saturate(N.H)^power * att * cone\n"
                   "  colour = diffuse * base + specular";
        case stone::ShadingModel::Gouraud:
            return "Gouraud: the Blinn-Phong light at each vertex, with its normal,\n"
                   "  diffuse = saturate(ambient + sum radiance * saturate(N.L) * att * cone)\n"
                   "  specular = sum radiance * specular * saturate(N.H)^power * att * cone\n"
                   "interpolated across the triangle; colour = diffuse * base + specular.";
        case stone::ShadingModel::Phong:
            return "Phong: N and the position interpolated to each pixel, then per pixel\n"
                   "  diffuse = saturate(ambient + sum radiance * saturate(N.L) * att * cone)\n"
                   "  specular = sum radiance * specular * saturate(N.H)^power * att * cone\n"
                   "  colour = diffuse * base + specular, H = normalize(L + V)";
        case stone::ShadingModel::Pbr:
            return "Cook-Torrance, linear light, per pixel:\n"
                   "  out = ambient (c_diff + F0) + sum (c_diff / pi + D Vis F) pi N.L att cone "
                   "radiance\n"
                   "  D = a^2 / (pi ((N.H)^2 (a^2 - 1) + 1)^2), a = roughness^2 (GGX)\n"
                   "  Vis = height-correlated Smith, F = F0 + (1 - F0)(1 - V.H)^5 (Schlick)\n"
                   "  F0 = 0.04 (1 - metallic) + base * metallic, c_diff = base (1 - metallic)";
    }
    return "";
}

// A view chooser listing the views in pipeline order, each with its stage; with `withGpu`
// (the main view's list), the GPU view after them.
bool view_combo(const char* label, int& view, bool withGpu = false) {
    bool changed = false;
    const std::string shown = view == kGpuView ? kGpuViewLabel : view_label(stone::View(view));
    if (ImGui::BeginCombo(label, shown.c_str())) {
        for (stone::View v : stone::kPipelineOrder)
            if (ImGui::Selectable(view_label(v).c_str(), int(v) == view)) {
                view = int(v);
                changed = true;
            }
        if (withGpu && ImGui::Selectable(kGpuViewLabel, view == kGpuView)) {
            view = kGpuView;
            changed = true;
        }
        ImGui::EndCombo();
    }
    return changed;
}

// One light's header row: its enable box (with `enableTip` when given), "KIND i" and a remove
// button, which sets `remove` to i. Returns whether the enable box changed.
bool light_header(const char* kind, std::size_t i, bool& enabled, const char* enableTip,
                  int& remove) {
    ImGui::Separator();
    const bool changed = ImGui::Checkbox("##on", &enabled);
    if (enableTip) tip(enableTip);
    ImGui::SameLine();
    ImGui::Text("%s %zu", kind, i);
    ImGui::SameLine(ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize("remove").x);
    if (ImGui::SmallButton("remove")) remove = int(i);
    return changed;
}

// Removes lights[remove] when a remove button asked for it.
template <typename Light>
bool remove_light(std::vector<Light>& lights, int remove) {
    if (remove < 0) return false;
    lights.erase(lights.begin() + remove);
    return true;
}

}  // namespace

bool Lab::draw_panel() {
    const ImGuiIO& io = ImGui::GetIO();
    const float width = std::min(px(380.0f), io.DisplaySize.x * 0.4f);
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(width, io.DisplaySize.y));
    ImGui::Begin("Raster Surface Stone", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
    ImGui::PushItemWidth(-px(110.0f));
    bool changed = panel_file();

    int model = int(scene_.shading);
    if (ImGui::Combo("shading (G)", &model, "flat\0Gouraud\0Phong\0physically based\0")) {
        scene_.shading = stone::ShadingModel(model);
        changed = true;
    }
    remember("shading");
    tip("flat: one face normal per triangle, cheapest. Gouraud: light per vertex, interpolated; "
        "cheap, but highlights smear or vanish inside big triangles. Phong: normal and position "
        "interpolated, light per pixel. Physically based: Cook-Torrance GGX in linear light, the "
        "most arithmetic per pixel. G cycles through them; P switches between Gouraud and "
        "Phong.");
    ImGui::SameLine();
    ImGui::TextDisabled("(?)");
    remember("shading_formula");
    tip(shading_formula(scene_.shading), 50.0f);

    const bool accuracyOpen = ImGui::CollapsingHeader("Quality and accuracy");
    remember("accuracy_header");
    if (accuracyOpen) changed |= panel_accuracy();
    if (ImGui::CollapsingHeader("Lights", ImGuiTreeNodeFlags_DefaultOpen))
        changed |= panel_lights();
    if (ImGui::CollapsingHeader("Material", ImGuiTreeNodeFlags_DefaultOpen))
        changed |= panel_material();
    if (ImGui::CollapsingHeader("Pipeline")) changed |= panel_pipeline();
    if (ImGui::CollapsingHeader("Camera")) changed |= panel_camera();
    if (ImGui::CollapsingHeader("Views", ImGuiTreeNodeFlags_DefaultOpen)) changed |= panel_views();
    if (ImGui::CollapsingHeader("Stats", ImGuiTreeNodeFlags_DefaultOpen)) panel_stats();
    ImGui::PopItemWidth();
    ImGui::End();
    return changed;
}

bool Lab::panel_file() {
    if (ImGui::Button("Open...")) open_file_dialog();
    tip("Open a mesh (.obj .ply .off .stl .gltf .glb) or a scene (.json). Ctrl+O. Dropping a file "
        "on the "
        "window opens it too.");
    ImGui::SameLine();
    if (ImGui::Button("Save scene...")) save_scene_dialog();
    tip("Save the mesh path, lights, the camera as you see it, material overrides, shading model, "
        "background, star field and render settings (culling, texture filter and wrap, "
        "interpolation, subpixel bits, supersampling, drawn at, fast maths) as scene JSON "
        "(docs/scene-format.md); opening it restores them. Threads and the window's size are not "
        "saved. Ctrl+S.");
    ImGui::SameLine();
    if (ImGui::Button("Save PNG...")) {
        dialogPurpose_ = DialogPurpose::SavePng;
        savePngView_ = layout_ == Layout::Single && mainView_ != kGpuView ? mainView_ : 0;
        dialog_.open(FileDialog::Mode::Save, "Save PNG of a view", "", {".png"},
                     std::string(stone::to_string(stone::View(savePngView_))) + ".png");
    }
    tip("Save the rasterizer's output (or the view chosen in the dialog) at render resolution. "
        "F12 writes a screenshot of the whole window.");
    if (dialog_.visible() && dialogPurpose_ == DialogPurpose::SavePng) {
        view_combo("view to save", savePngView_);
    }
    if (ImGui::BeginCombo("recent", "recent files")) {
        for (const std::string& path : recent_)
            if (ImGui::Selectable(path.c_str())) open_path(path);
        if (ImGui::Selectable("built-in Stone Circle")) {
            try {
                open_path(stone::builtin_scene_path());
            } catch (const std::exception& e) {
                status_ = e.what();
                statusIsError_ = true;
            }
        }
        ImGui::EndCombo();
    }
    if (load_.running()) {
        ImGui::ProgressBar(load_.progress(), ImVec2(-px(70.0f), 0.0f));
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) load_.cancel();
    }
    ImGui::TextDisabled("%s  (%s)", std::filesystem::path(scene_.meshPath).filename().c_str(),
                        scene_.mesh ? mesh_size_text(*scene_.mesh).c_str() : "no mesh");
    // The status line is always there (empty when there is nothing to say), so the panel below
    // does not jump when a message comes or goes.
    ImGui::PushTextWrapPos(0.0f);
    if (statusIsError_)
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "%s", status_.c_str());
    else
        ImGui::TextUnformatted(status_.c_str());
    ImGui::PopTextWrapPos();
    remember("status");
    if (!warnings_.empty() && ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        for (const std::string& w : warnings_) ImGui::TextUnformatted(w.c_str());
        ImGui::EndTooltip();
    }
    return false;
}

bool Lab::panel_lights() {
    bool changed = false;
    stone::LightSet& lights = scene_.lights;
    int remove = -1;
    for (std::size_t i = 0; i < lights.directional.size(); ++i) {
        stone::DirectionalLight& l = lights.directional[i];
        ImGui::PushID(int(i));
        changed |= light_header("Directional", i, l.enabled,
                                "Enable this light. Each enabled light adds its cost to every "
                                "shaded pixel (or vertex).",
                                remove);
        changed |= direction_widget("direction", l.direction);
        changed |= ImGui::ColorEdit3("colour", &l.color.x, ImGuiColorEditFlags_Float);
        changed |= ImGui::SliderFloat("intensity", &l.intensity, 0.0f, 4.0f);
        if (i == 0) remember("directional0_intensity");
        tip("Scales the light's colour.");
        ImGui::PopID();
    }
    changed |= remove_light(lights.directional, remove);
    remove = -1;
    for (std::size_t i = 0; i < lights.point.size(); ++i) {
        stone::PointLight& l = lights.point[i];
        ImGui::PushID(1000 + int(i));
        changed |= light_header("Point", i, l.enabled, nullptr, remove);
        changed |= ImGui::DragFloat3("position", &l.position.x, 0.02f);
        tip("World position of the light; drag a field or double-click to type.");
        changed |= ImGui::ColorEdit3("colour", &l.color.x, ImGuiColorEditFlags_Float);
        changed |= ImGui::SliderFloat("intensity", &l.intensity, 0.0f, 4.0f);
        changed |= ImGui::SliderFloat("radius", &l.radius, 0.0f, 20.0f);
        tip("Distance where the light reaches zero; 0 lights nothing.");
        changed |= falloff_combo(l.falloff);
        changed |= ImGui::Checkbox("pulse", &l.pulse.enabled);
        tip("The original lab's expanding/shrinking light: the radius moves between min and max "
            "with the period. Needs a new frame every display refresh while on.");
        if (l.pulse.enabled) {
            changed |= ImGui::SliderFloat("min radius", &l.pulse.minRadius, 0.0f, 20.0f);
            tip("The smallest radius of the pulse.");
            changed |= ImGui::SliderFloat("max radius", &l.pulse.maxRadius, 0.0f, 20.0f);
            tip("The largest radius of the pulse.");
            changed |= ImGui::SliderFloat("period s", &l.pulse.periodSeconds, 0.1f, 30.0f);
            tip("Seconds from one smallest radius to the next.");
        }
        ImGui::PopID();
    }
    changed |= remove_light(lights.point, remove);
    remove = -1;
    for (std::size_t i = 0; i < lights.spot.size(); ++i) {
        stone::SpotLight& l = lights.spot[i];
        ImGui::PushID(2000 + int(i));
        changed |= light_header("Spot", i, l.enabled, nullptr, remove);
        changed |= ImGui::DragFloat3("position", &l.position.x, 0.02f);
        tip("World position of the spot's apex.");
        changed |= direction_widget("direction", l.direction);
        changed |= ImGui::ColorEdit3("colour", &l.color.x, ImGuiColorEditFlags_Float);
        changed |= ImGui::SliderFloat("intensity", &l.intensity, 0.0f, 4.0f);
        changed |= ImGui::SliderFloat("inner deg", &l.innerAngleDegrees, 0.0f, 90.0f);
        tip("Full strength inside this angle from the axis.");
        changed |= ImGui::SliderFloat("outer deg", &l.outerAngleDegrees, 0.0f, 90.0f);
        tip("Zero outside this angle; soft edge between inner and outer, a hard cut when equal.");
        changed |= ImGui::SliderFloat("range", &l.range, 0.0f, 30.0f);
        tip("Distance where the spot reaches zero (its falloff's radius); groups of pixels wholly "
            "beyond it skip the light's square roots and divisions.");
        changed |= falloff_combo(l.falloff);
        ImGui::PopID();
    }
    changed |= remove_light(lights.spot, remove);
    ImGui::Separator();
    if (ImGui::Button("+ directional")) {
        lights.directional.push_back({});
        changed = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("+ point")) {
        stone::PointLight p;
        p.position = orbit_.target + glm::vec3(0.0f, 0.5f, 0.0f);
        lights.point.push_back(p);
        changed = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("+ spot")) {
        stone::SpotLight s;
        s.position = orbit_.target + glm::vec3(0.0f, 2.0f, 0.0f);
        lights.spot.push_back(s);
        changed = true;
    }
    changed |= ImGui::ColorEdit3("ambient", &lights.ambient.color.x, ImGuiColorEditFlags_Float);
    changed |= ImGui::SliderFloat("ambient strength", &lights.ambient.strength, 0.0f, 1.0f);
    tip("Added to the light ratio as the original lab does: ratio = saturate(ratio + ambient). "
        "Free: one add per pixel.");
    changed |= ImGui::Checkbox("animate", &animate_);
    tip("Advance time for pulsing lights. Off freezes the pulse (and stops re-rendering every "
        "display refresh).");
    return changed;
}

bool Lab::panel_material() {
    bool changed = false;
    stone::MaterialOverride& o = scene_.materialOverride;
    const stone::Material base = scene_.mesh && !scene_.mesh->materials.empty()
                                     ? scene_.mesh->materials[0]
                                     : stone::Material{};
    float power = o.specularPower.value_or(base.specularPower);
    if (ImGui::SliderFloat("specular power", &power, 0.0f, 4096.0f, "%.1f",
                           ImGuiSliderFlags_Logarithmic)) {
        o.specularPower = power;
        changed = true;
    }
    tip("Blinn-Phong exponent: higher = smaller, sharper highlight. Whole powers from 1 to 1024 "
        "are raised by squaring (about log2 n multiplies); other values by a log and an exp, "
        "a little dearer. 0: the highlight is 1 wherever the light reaches.");
    float intensity = o.specularIntensity.value_or(base.specularIntensity);
    if (ImGui::SliderFloat("specular", &intensity, 0.0f, 2.0f)) {
        o.specularIntensity = intensity;
        changed = true;
    }
    tip("Blinn-Phong specular intensity. 0 skips the highlight: no half vector, no power.");
    float metallic = o.metallic.value_or(base.metallic);
    if (ImGui::SliderFloat("metallic", &metallic, 0.0f, 1.0f)) {
        o.metallic = metallic;
        changed = true;
    }
    tip("Physically based model only: 0 = dielectric (F0 = 0.04), 1 = metal (F0 = base colour, no "
        "diffuse).");
    float roughness = o.roughness.value_or(base.roughness);
    if (ImGui::SliderFloat("roughness", &roughness, 0.0f, 1.0f)) {
        o.roughness = roughness;
        changed = true;
    }
    tip("Physically based model only: GGX roughness (alpha = roughness^2). 0 is a mirror, kept "
        "finite by a floor on alpha.");
    bool overrideColor = o.baseColor.has_value();
    if (ImGui::Checkbox("##basecolor", &overrideColor)) {
        o.baseColor = overrideColor ? std::optional<glm::vec3>(base.baseColor) : std::nullopt;
        changed = true;
    }
    tip("Replace every material's base colour (Kd).");
    ImGui::SameLine();
    glm::vec3 color = o.baseColor.value_or(base.baseColor);
    if (ImGui::ColorEdit3("base colour", &color.x, ImGuiColorEditFlags_Float)) {
        o.baseColor = color;
        changed = true;
    }
    if (ImGui::Button("use the mesh's materials")) {
        o = {};
        changed = true;
    }
    changed |= ImGui::Checkbox("texture", &settings_.textures);
    tip("Sample map_Kd textures. Off: base colour only (one fetch fewer per pixel).");
    int filter = int(settings_.filter);
    if (ImGui::Combo("filter", &filter, "nearest\0bilinear\0trilinear\0")) {
        settings_.filter = stone::TextureFilter(filter);
        changed = true;
    }
    tip("nearest: one texel, blocky up close. bilinear: four texels blended, about 4x the "
        "texture reads. trilinear: bilinear in the two mip levels that match the pixel's "
        "footprint, blended: no shimmer on minified textures, twice bilinear's reads.");
    int wrap = int(settings_.wrap);
    if (ImGui::Combo("wrap", &wrap, "repeat\0clamp\0")) {
        settings_.wrap = stone::TextureWrap(wrap);
        changed = true;
    }
    tip("Texture coordinates outside 0..1: repeat tiles the texture, clamp stretches its edge "
        "texels. The same cost.");
    changed |= ImGui::Checkbox("perspective-correct", &settings_.perspectiveCorrect);
    tip("Off: affine interpolation (textures swim and bend on big, slanted triangles). The same "
        "cost here: the pixel stage divides by the weights' sum either way. An accuracy rung to "
        "compare, not a speed-up.");
    return changed;
}

bool Lab::panel_pipeline() {
    bool changed = false;
    changed |= ImGui::Checkbox("back-face culling", &settings_.backfaceCulling);
    tip("Skip triangles facing away (by winding after snapping). Off roughly doubles the "
        "triangles rasterized on closed meshes.");
    changed |= ImGui::Checkbox("star field", &scene_.stars.enabled);
    tip("Depth-tested points behind the scene; cost grows with the count.");
    changed |= ImGui::SliderInt("stars", &scene_.stars.count, 0, 20000);
    tip("How many stars: each is projected once a frame and drawn by its tile; the cost grows "
        "with the count.");
    if (scene_.mesh && !scene_.mesh->points.empty()) {
        changed |= ImGui::SliderFloat("point size", &settings_.pointSize, 1.0f, 64.0f, "%.0f px");
        settings_.pointSize = std::clamp(settings_.pointSize, 1.0f, 64.0f);  // typed values
        tip("The point cloud's points are squares this many pixels across, lit with the file's "
            "normals (or normals estimated from the nearest points): two triangles each.");
    }
    ImGui::Checkbox("wireframe overlay", &wireframe_);
    tip("Draws the edges of front-facing triangles over the output (UI only, not depth tested; "
        "off above 60k triangles).");
    const int hardware = int(std::max(1u, std::thread::hardware_concurrency()));
    changed |= ImGui::SliderInt("threads", &settings_.threads, 0, hardware * 2);
    tip("Rasterizer worker threads; 0 = one per hardware thread. The image is the same for any "
        "count.");
    changed |= ImGui::SliderFloat("render scale", &renderScale_, 0.25f, 2.0f, "%.2fx");
    tip("Render resolution relative to the viewport. Cost grows with the square of it.");
    ImGui::SliderFloat("frame budget", &frameBudgetMs_, 0.0f, 200.0f,
                       frameBudgetMs_ > 0.0f ? "%.0f ms" : "off");
    frameBudgetMs_ = std::clamp(frameBudgetMs_, 0.0f, 10000.0f);  // typed values
    tip("While you drag a control, orbit or the scene animates, frames that would take longer than "
        "this are drawn with fewer samples, then at a lower render scale (the status line says "
        "\"drawn at ... (frame budget)\"); when input stops the next frame is drawn as chosen. "
        "0 = off. --frame-budget MS at start-up.");
    changed |= ImGui::ColorEdit3("background", &scene_.background.x, ImGuiColorEditFlags_Float);
    tip("Colour where no surface is (display values; linearised for the physically based model). "
        "Free: the tiles write it straight into the image.");
    return changed;
}

bool Lab::panel_camera() {
    bool changed = false;
    ImGui::TextDisabled("left-drag orbit, wheel zoom, right/middle-drag pan, F frames the mesh");
    changed |= ImGui::SliderFloat("fov", &scene_.camera.fovYDegrees, 5.0f, 150.0f, "%.0f deg");
    tip("Vertical field of view.");
    const float farPlane = scene_.camera.farPlane;
    changed |=
        ImGui::SliderFloat("near", &scene_.camera.nearPlane, 1e-4f,
                           std::max(2e-4f, farPlane * 0.5f), "%.4f", ImGuiSliderFlags_Logarithmic);
    tip("Near clip plane: geometry closer is clipped away. A very small near plane costs depth "
        "precision.");
    changed |= ImGui::SliderFloat("far", &scene_.camera.farPlane, scene_.camera.nearPlane * 2.0f,
                                  1e5f, "%.1f", ImGuiSliderFlags_Logarithmic);
    tip("Far clip plane: geometry beyond is clipped away (a mesh wholly beyond costs nothing). "
        "Depth precision depends on far / near.");
    if (ImGui::Button("frame mesh (F)")) {
        frame_mesh();
        changed = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("reset")) {
        scene_.camera = homeCamera_;
        orbit_ = orbit_from_camera(homeCamera_);
        changed = true;
    }
    tip("Back to the camera the scene was opened with.");
    return changed;
}

bool Lab::panel_views() {
    bool changed = false;
    int layout = int(layout_);
    changed |= ImGui::RadioButton("single", &layout, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("2x2", &layout, 1);
    layout_ = Layout(layout);
    if (layout_ == Layout::Single) {
        changed |= view_combo("main view", mainView_, true);
    } else {
        for (int i = 0; i < 4; ++i) {
            ImGui::PushID(i);
            changed |= view_combo("cell", gridViews_[std::size_t(i)]);
            ImGui::PopID();
        }
    }
    tip("In pipeline order. setup: primitive setup's outcome (front faces grey, back faces drawn "
        "with culling off red, clipped triangles blue, the near plane's new edges yellow; each "
        "triangle its own shade). bins: triangles binned to each 64x64 tile (magma heatmap, "
        "lightest = the most). overdraw: fragments per pixel before the depth test (blue 1, green "
        "2, yellow 3, red 4+). normals: world normal * 0.5 + 0.5. lighting: light arriving, "
        "without texture. uv: texture coordinates. depth: linearised, auto-ranged (near = white). "
        "GPU: the same scene through OpenGL (the main view only), with its PSNR and mean FLIP "
        "against the CPU's picture; V shows their difference.");
    changed |= ImGui::Checkbox("debug thumbnails", &showThumbnails_);
    tip("Every view of the same frame along the bottom; click one to enlarge it. Each visible view "
        "costs its debug values in the pixel stage and its image, which each tile resolves while "
        "it is in cache.");
    ImGui::Checkbox("light gizmos", &showGizmos_);
    tip("Point and spot positions, the current point radius, directional and spot directions.");
    int compare = int(compare_);
    if (ImGui::Combo("compare (C)", &compare, "off\0side by side\0wipe\0difference\0")) {
        compare_ = Compare(compare);
        if (compare_ != Compare::Off) layout_ = Layout::Single;
        changed = true;
    }
    tip("Two settings of the scene at the same camera: side by side, as a wipe (drag the divider), "
        "or |A - B| as a heatmap (magma: black = equal, light = large), with PSNR and the largest "
        "difference. Both are drawn each frame, one after the other on the same threads, and "
        "share the frame budget. C cycles the modes.");
    if (compare_ != Compare::Off) {
        std::string presets = "panel settings";
        presets += '\0';
        for (const stone::QualityPreset& p : stone::quality_presets()) {
            presets += p.name;
            presets += '\0';
        }
        for (int side = 0; side < 2; ++side) {
            ImGui::PushID(side);
            CompareSide& s = compareSides_[std::size_t(side)];
            int model = int(s.model);
            ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.3f);
            if (ImGui::Combo("##model", &model, "flat\0Gouraud\0Phong\0physically based\0")) {
                s.model = stone::ShadingModel(model);
                changed = true;
            }
            ImGui::SameLine();
            int preset = s.preset + 1;
            ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
            if (ImGui::Combo(side == 0 ? "side A" : "side B", &preset, presets.c_str())) {
                s.preset = preset - 1;
                changed = true;
            }
            tip("The shading model, over the panel's settings or a quality preset's (its "
                "filter, interpolation, snapping, samples, render scale and fast maths).");
            ImGui::PopID();
        }
        changed |= ImGui::Checkbox("B through OpenGL (the GPU view)", &compareSides_[1].gpu);
        remember("compare_gpu");
        tip("Side B drawn by the GPU through OpenGL (GLSL with the same formulas; under Xvfb that "
            "is Mesa llvmpipe), at the frame's size with one sample per pixel and the whole "
            "mesh. Where the two differ, the difference shows why: the GPU's rasterization "
            "rule at shared edges, float precision, its texture filtering. The caption adds the "
            "mean FLIP, computed off the UI thread. The GPU side is drawn on the UI thread, so "
            "with a software OpenGL it slows the window while it is on.");
    }
    if (ImGui::Button("CPU against GPU (V)")) {
        compare_with_gpu();
        changed = true;
    }
    remember("cpu_against_gpu");
    tip("The difference of the CPU renderer's picture and the GPU's (OpenGL) of the same scene "
        "and model, with PSNR and mean FLIP; C then cycles the modes (off, side by side, wipe, "
        "difference) with side B still the GPU view, V again turns the comparison off.");
    ImGui::Checkbox("face normals", &showFaceNormals_);
    remember("face_normals");
    tip("Each triangle's normal from its winding, cross(b - a, c - a): the vector back-face "
        "culling tests against the view. Drawn for faces towards the camera, meshes up to 60000 "
        "triangles.");
    ImGui::SameLine();
    ImGui::Checkbox("vertex normals", &showVertexNormals_);
    tip("The normals the vertices carry (from the file, or averaged from the faces around them): "
        "what Gouraud lights and Phong interpolates.");
    ImGui::TextDisabled("Click the image (or hold Shift over it) to inspect a pixel; Esc clears.");
    return changed;
}

void Lab::draw_inspector(const Rect& viewport) {
    const stone::PixelInspection& p = shown_.inspection;
    // Pinned to the view's top right corner (its right edge: the pivot), sized to its text.
    ImGui::SetNextWindowPos(ImVec2(viewport.x + viewport.w - px(8), viewport.y + px(28)),
                            ImGuiCond_Always, ImVec2(1.0f, 0.0f));
    ImGui::SetNextWindowBgAlpha(0.85f);
    bool open = true;
    if (!ImGui::Begin("Pixel inspector", &open,
                      ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_AlwaysAutoResize |
                          ImGuiWindowFlags_NoFocusOnAppearing)) {
        ImGui::End();
        return;
    }
    remember("inspector");
    if (!open) inspectAt_.reset();
    const auto vec = [](const char* name, glm::vec3 v) {
        ImGui::Text("%-10s (%.3f, %.3f, %.3f)", name, v.x, v.y, v.z);
    };
    if (!p.inside) {
        ImGui::TextUnformatted("drawing...");
        ImGui::End();
        return;
    }
    ImGui::ColorButton("##swatch",
                       ImVec4(p.color[0] / 255.0f, p.color[1] / 255.0f, p.color[2] / 255.0f, 1.0f),
                       ImGuiColorEditFlags_NoTooltip);
    ImGui::SameLine();
    ImGui::Text("pixel %d, %d  %s  colour (%d, %d, %d)", p.x, p.y, stone::to_string(p.model),
                p.color[0], p.color[1], p.color[2]);
    if (!p.surface) {
        ImGui::TextUnformatted("No surface here: the background (or a star).");
        ImGui::End();
        return;
    }
    const bool pbr = p.model == stone::ShadingModel::Pbr;
    vec("position", p.position);
    vec("normal N", p.normal);
    vec("face", p.faceNormal);
    tip("The triangle's normal by its winding (cross product). Back-face culling drops a triangle "
        "whose face normal points away from the camera.");
    if (p.backFace) ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.4f, 1.0f), "a back face (culling off)");
    vec("to eye V", p.toViewer);
    ImGui::Text("%-10s (%.3f, %.3f)   depth %.5f", "uv", p.uv.x, p.uv.y, p.depth);
    if (p.textured) vec("texel", p.texel);
    vec(pbr ? "base (lin)" : "base", p.baseColor);
    vec("ambient", p.ambient);
    if (p.model == stone::ShadingModel::Gouraud)
        ImGui::TextDisabled("Gouraud: lit at the 3 corners, interpolated here.");
    if (p.model == stone::ShadingModel::Flat)
        ImGui::TextDisabled("Flat: lit once at the face's centre with its normal.");
    for (std::size_t i = 0; i < p.lights.size(); ++i) {
        const stone::LightTerms& l = p.lights[i];
        char title[96];
        std::snprintf(title, sizeof title, "L%zu: %s light %d%s%s", i, stone::to_string(l.kind),
                      l.index, l.kind == stone::LightKind::Directional ? "" : ", ",
                      l.kind == stone::LightKind::Directional ? "" : stone::to_string(l.falloff));
        ImGui::PushID(int(i));
        if (ImGui::TreeNodeEx(title, ImGuiTreeNodeFlags_DefaultOpen)) {
            vec("L", l.toLight);
            ImGui::Text("N.L %.4f   attenuation %.4f   cone %.4f", l.nDotL, l.attenuation, l.cone);
            tip("N.L: the light ratio, saturate(dot(N, L)). attenuation: the distance falloff "
                "(1 for a directional light). cone: the spot's edge factor (1 for the others).");
            vec("H", l.half);
            ImGui::Text("N.H %.4f   %s %.5f", l.nDotH, pbr ? "D*V" : "N.H^power", l.highlight);
            vec(pbr ? "diffuse" : "diffuse", l.diffuse);
            tip(pbr ? "The diffuse radiance this light reflects (linear)."
                    : "This light's share of the diffuse light: radiance * N.L * attenuation * "
                      "cone, before the base colour and the clamp.");
            vec("specular", l.specular);
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
    ImGui::Separator();
    if (!pbr) {
        vec("sum", p.diffuseSum);
        tip("ambient + the lights' diffuse shares");
        vec("clamped", p.diffuseClamped);
        tip("saturate(sum): the original lab's saturate(ratio + ambient)");
        vec("specular", p.specularSum);
        ImGui::TextDisabled("value = clamped * base + specular");
    } else {
        ImGui::TextDisabled("value = ambient * (diffuse + F0) + sum of the lights (linear)");
    }
    vec(pbr ? "value (lin)" : "value", p.value);
    if (pbr) vec("display", p.displayValue);
    ImGui::Text("written as (%d, %d, %d)%s", p.fragmentColor[0], p.fragmentColor[1],
                p.fragmentColor[2], pbr ? ", clamped and sRGB-encoded" : ", clamped to 0..255");
    ImGui::End();
}

bool Lab::panel_accuracy() {
    bool changed = false;
    const std::vector<stone::QualityPreset>& presets = stone::quality_presets();
    for (const stone::QualityPreset& p : presets) {
        if (ImGui::Button(p.name)) {
            stone::apply_quality_preset(p, scene_, settings_);
            meshShare_ = app::preset_share(p, scene_.mesh, settings_);
            changed = true;
        }
        remember(std::string("preset_") + p.name);
        tip(p.summary);
        ImGui::SameLine();
    }
    ImGui::TextUnformatted("presets");
    int bits = settings_.subpixelBits == 4 ? 0 : 1;
    if (ImGui::Combo("subpixel bits", &bits,
                     "4\0"
                     "8\0")) {
        settings_.subpixelBits = bits == 0 ? 4 : 8;
        changed = true;
    }
    tip("Vertex snapping grid: 8 = 1/256 pixel (16.8 fixed point), 4 = 1/16 pixel. Same cost; 4 "
        "moves edges by up to 1/32 pixel.");
    int samples = settings_.supersample == 4 ? 2 : settings_.supersample - 1;
    if (ImGui::Combo("supersample", &samples,
                     "1x\0"
                     "2x2\0"
                     "4x4\0")) {
        settings_.supersample = samples == 2 ? 4 : samples + 1;
        changed = true;
    }
    tip("Samples per pixel: the frame is drawn 4 or 16 times larger and averaged. Costs about "
        "that many times the pixel work; removes jagged edges.");
    changed |= ImGui::SliderFloat("drawn at", &settings_.renderScale, 0.0625f, 1.0f, "%.2f");
    settings_.renderScale = std::clamp(settings_.renderScale, 0.0625f, 1.0f);  // typed values
    tip("The rasterizer draws this share of the view's pixels on each axis and upscales the image "
        "bilinearly: about that share squared of the pixel work, plus the upscale; blurrier edges "
        "and texture. The fast preset draws at 0.5.");
    changed |= ImGui::Checkbox("fast maths", &settings_.fastMath);
    tip("Schlick's rational x / (n - n x + x) in place of the specular power: one division "
        "instead of a log and an exp; a wider, brighter highlight.");
    float percent = meshShare_ * 100.0f;
    if (ImGui::SliderFloat("triangles drawn", &percent, 5.0f, 100.0f, "%.0f%%")) {
        meshShare_ = std::clamp(percent, 5.0f, 100.0f) / 100.0f;  // typed values too
        changed = true;
    }
    remember("mesh_share");
    tip("Level of detail: the mesh decimated (OpenMesh's quadric decimater, along UV and normal "
        "seams too; corners where seams meet and open edges stay) to this share of its triangles, "
        "the vertex and setup work with it. The fast preset draws a quarter, or an eighth or a "
        "sixteenth where a quarter would leave under 4 of the pixels it draws a triangle.");
    if (accuracyJob_.running()) {
        ImGui::TextDisabled("measuring against the reference...");
    } else if (ImGui::Button("measure against the reference")) {
        accuracyJob_.start(scene_, settings_, meshShare_, time_, pendingWidth_, pendingHeight_);
        status_ = "measuring accuracy...";
        statusIsError_ = false;
    }
    remember("accuracy_measure");
    tip("Renders the current settings and each preset at up to 480 pixels wide, and the "
        "double-precision reference (1x or 4x4), then shows time, speed against the balanced "
        "preset (round by round), PSNR and mean FLIP. Takes a second or two, off the UI "
        "thread.");
    if (!accuracyRows_.empty()) {
        ImGui::Checkbox("show FLIP heatmap", &showAccuracy_);
        remember("accuracy_heatmap");
        tip("The main view shows where the current settings differ from the reference (black = "
            "indistinguishable, red, yellow, white = most visible).");
        ImGui::Text("at %dx%d:   ms   x balanced  PSNR dB   FLIP", accuracyWidth_, accuracyHeight_);
        for (const AccuracyRow& r : accuracyRows_)
            ImGui::Text("%-9s %7.2f  %6.2fx    %7.2f   %.5f", r.name.c_str(), r.ms, r.speedUp,
                        r.psnrDb, r.flipMean);
        if (accuracyPlot_ && !accuracyPlot_->empty()) {
            const float w = ImGui::GetContentRegionAvail().x;
            ImGui::Image(ImTextureID(std::uintptr_t(accuracyPlot_->id())),
                         ImVec2(w, w * float(accuracyPlot_->height()) /
                                       float(std::max(1, accuracyPlot_->width()))));
            remember("accuracy_plot");
            // Its labels are 8 pixels high: hovering shows it at its own size.
            if (ImGui::IsItemHovered()) {
                ImGui::BeginTooltip();
                ImGui::PushTextWrapPos(float(accuracyPlot_->width()));
                ImGui::TextUnformatted(
                    "Time (log scale, bars: 25th-75th percentile of 7 interleaved rounds) against "
                    "mean FLIP (log scale) for the current settings and each preset, as "
                    "stonelab-cli accuracy "
                    "plots its ladder: green the Pareto front, red a setting another beats on "
                    "both beyond the timing noise.");
                ImGui::PopTextWrapPos();
                ImGui::Image(ImTextureID(std::uintptr_t(accuracyPlot_->id())),
                             ImVec2(float(accuracyPlot_->width()), float(accuracyPlot_->height())));
                ImGui::EndTooltip();
            }
        }
    }
    return changed;
}

void Lab::panel_stats() {
    const stone::RenderStats& s = shown_.stats;
    std::vector<float> history(frameMs_.begin(), frameMs_.end());
    char label[64];
    std::snprintf(label, sizeof label, "%.2f ms", history.empty() ? 0.0f : history.back());
    ImGui::PlotLines("frame time", history.data(), int(history.size()), 0, label, 0.0f, FLT_MAX,
                     ImVec2(0, px(50.0f)));
    tip("Rasterizer time per frame (last 120 frames), on its own thread.");
    ImGui::Text("vertex %.2f  setup %.2f  raster %.2f", s.times.vertexMs, s.times.setupMs,
                s.times.rasterMs);
    tip("raster: the tiles (coverage, shading, stars, and each tile's resolve into the views).");
    ImGui::Text("stars %.2f  upscale %.2f  total %.2f ms", s.times.starsMs, s.times.upscaleMs,
                s.times.totalMs);
    tip("upscale: a render-scaled frame's views brought to the output size (0 at full scale).");
    ImGui::Text("triangles in %llu  culled %llu", (unsigned long long)s.trianglesIn,
                (unsigned long long)s.trianglesCulled);
    ImGui::Text("clipped %llu  dropped %llu  drawn %llu", (unsigned long long)s.trianglesClipped,
                (unsigned long long)s.trianglesDropped, (unsigned long long)s.trianglesDrawn);
    ImGui::Text("pixels shaded %llu  (%dx%d)", (unsigned long long)s.pixelsShaded, shown_.width,
                shown_.height);
    // Culling's gain: the seed says back-face culling "boosts drawing speed"; by how much here.
    ImGui::BeginDisabled(cullingJob_.valid());
    if (ImGui::Button(cullingJob_.valid() ? "measuring..." : "Measure culling's gain")) {
        const stone::Scene scene = shown_scene();
        stone::RenderSettings settings = settings_;
        settings.timeSeconds = time_;
        cullingJob_ = std::async(std::launch::async, [scene, settings] {
            stone::Renderer renderer;
            return stone::measure_culling_gain(renderer, scene, settings, 15);
        });
    }
    ImGui::EndDisabled();
    remember("culling_measure");
    tip("Draws the current scene and settings 15 times with back-face culling and 15 times "
        "without, alternating, and compares the median frame times.");
    if (cullingGain_) {
        const stone::CullingGain& g = *cullingGain_;
        ImGui::Text("culling on %.2f ms, off %.2f ms", g.onMs, g.offMs);
        ImGui::Text("without it %.2fx the time (%llu triangles culled)", g.offMs / g.onMs,
                    (unsigned long long)g.culled);
        tip("Culled triangles skip clipping, binning and rasterization. The pixels shaded stay the "
            "same where the mesh is closed (the depth test hides its back faces anyway), so the "
            "gain is large on dense meshes and small where the pixels cost most.");
    }
    const float ui = uiMs_.empty() ? 0.0f : uiMs_.back();
    ImGui::Text("UI frame %.1f ms%s", ui, worker_.busy() ? "  (rasterizer busy)" : "");
    tip("The window keeps its own pace; while the rasterizer works it shows the last finished "
        "frame.");
}

}  // namespace lab
