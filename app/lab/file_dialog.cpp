#include "file_dialog.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace lab {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

}  // namespace

void FileDialog::open(Mode mode, std::string title, std::string folder,
                      std::vector<std::string> extensions, std::string fileName) {
    mode_ = mode;
    title_ = std::move(title);
    extensions_ = std::move(extensions);
    std::error_code ec;
    if (folder.empty() || !fs::is_directory(folder, ec)) folder = fs::current_path(ec).string();
    folder_ = fs::weakly_canonical(folder, ec).string();
    path_ = fileName.empty() ? folder_ + "/" : (fs::path(folder_) / fileName).string();
    error_.clear();
    visible_ = true;
    focusPath_ = true;
    list_folder();
}

bool FileDialog::accepts(const std::string& name) const {
    if (extensions_.empty()) return true;
    const std::string ext = lower(fs::path(name).extension().string());
    return std::find(extensions_.begin(), extensions_.end(), ext) != extensions_.end();
}

void FileDialog::list_folder() {
    entries_.clear();
    std::error_code ec;
    fs::directory_iterator it(folder_, fs::directory_options::skip_permission_denied, ec);
    if (ec) {
        error_ = folder_ + ": " + ec.message();
        return;
    }
    for (const fs::directory_entry& e : it) {
        const std::string name = e.path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        std::error_code typeError;
        const bool folder = e.is_directory(typeError);
        if (folder || accepts(name)) entries_.push_back({name, folder});
    }
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
        return a.isFolder != b.isFolder ? a.isFolder : lower(a.name) < lower(b.name);
    });
}

std::optional<std::string> FileDialog::draw() {
    if (!visible_) return std::nullopt;
    std::optional<std::string> chosen;
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                            ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    const float scale = ImGui::GetFontSize() / 13.0f;  // the UI scale (HiDPI)
    ImGui::SetNextWindowSize(ImVec2(std::min(640.0f * scale, io.DisplaySize.x),
                                    std::min(460.0f * scale, io.DisplaySize.y)),
                             ImGuiCond_Appearing);
    ImGui::SetNextWindowFocus();
    ImGui::SetNextWindowBgAlpha(1.0f);
    if (!ImGui::Begin((title_ + "###file_dialog").c_str(), &visible_,
                      ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
        ImGui::End();
        return std::nullopt;
    }

    auto choose = [&](const std::string& path) {
        std::error_code ec;
        if (fs::is_directory(path, ec)) {
            folder_ = fs::weakly_canonical(path, ec).string();
            path_ = folder_ + "/";
            error_.clear();
            list_folder();
        } else if (mode_ == Mode::Open && !fs::exists(path, ec)) {
            error_ = path + ": no such file";
        } else {
            error_.clear();
            chosen = path;
        }
    };

    ImGui::TextUnformatted("Path (type or paste, Enter to confirm)");
    ImGui::SetNextItemWidth(-1.0f);
    if (focusPath_) {
        ImGui::SetKeyboardFocusHere();
        focusPath_ = false;
    }
    if (ImGui::InputText("##path", &path_, ImGuiInputTextFlags_EnterReturnsTrue)) choose(path_);

    ImGui::TextDisabled("%s", folder_.c_str());
    std::string filter;
    for (const std::string& e : extensions_) filter += (filter.empty() ? "" : " ") + e;
    if (!filter.empty()) {
        ImGui::SameLine();
        ImGui::TextDisabled("  showing %s", filter.c_str());
    }
    const float footer =
        ImGui::GetFrameHeightWithSpacing() * 2.0f + ImGui::GetTextLineHeightWithSpacing();
    if (ImGui::BeginChild("##entries", ImVec2(0.0f, -footer), true)) {
        if (ImGui::Selectable("../", false, ImGuiSelectableFlags_AllowDoubleClick))
            choose(fs::path(folder_).parent_path().string());
        for (const Entry& e : entries_) {
            const std::string label = e.isFolder ? e.name + "/" : e.name;
            const std::string full = (fs::path(folder_) / e.name).string();
            if (ImGui::Selectable(label.c_str(), path_ == full,
                                  ImGuiSelectableFlags_AllowDoubleClick)) {
                if (e.isFolder)
                    choose(full);
                else {
                    path_ = full;
                    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) choose(full);
                }
            }
        }
    }
    ImGui::EndChild();

    if (!error_.empty())
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1.0f), "%s", error_.c_str());
    else if (busy_)
        ImGui::TextUnformatted("loading...");
    else
        ImGui::TextUnformatted("");
    if (ImGui::Button(mode_ == Mode::Open ? "Open" : "Save")) choose(path_);
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
        visible_ = false;
    ImGui::End();
    return chosen;
}

}  // namespace lab
