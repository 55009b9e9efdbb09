// An ImGui file dialog: browse folders, filter by extension, type or paste a path, errors inline.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace lab {

class FileDialog {
  public:
    enum class Mode { Open, Save };

    // `extensions` like ".obj"; empty = every file. `fileName` pre-fills the name in Save mode.
    void open(Mode mode, std::string title, std::string folder, std::vector<std::string> extensions,
              std::string fileName = "");
    void close() { visible_ = false; }
    bool visible() const { return visible_; }
    Mode mode() const { return mode_; }
    const std::string& title() const { return title_; }
    // Shown under the path until the next choice (e.g. the loader's message).
    void set_error(std::string message) { error_ = std::move(message); }
    void set_busy(bool busy) { busy_ = busy; }

    // Draws the dialog; returns the chosen path on the frame the user confirms it.
    std::optional<std::string> draw();

  private:
    struct Entry {
        std::string name;
        bool isFolder = false;
    };
    void list_folder();
    bool accepts(const std::string& name) const;

    bool visible_ = false;
    bool focusPath_ = false;
    bool busy_ = false;
    Mode mode_ = Mode::Open;
    std::string title_;
    std::string folder_;
    std::string path_;
    std::string error_;
    std::vector<std::string> extensions_;
    std::vector<Entry> entries_;
};

}  // namespace lab
