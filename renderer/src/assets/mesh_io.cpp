// load_mesh: picks the reader by extension, reads the file within the size limit.
#include "stone/assets/mesh_io.h"

#include <algorithm>
#include <fstream>

#include "mesh_loading.h"
#include "stone/assets/file_io.h"
#include "stone/model/error.h"

namespace stone {

bool read_text_file(const std::string& path, std::string& out) {
    const std::optional<std::uint64_t> size = regular_file_size(path);
    if (!size) return false;
    if (*size > kMaxMeshFileBytes)
        throw Error(path + ": file is " + std::to_string(*size) + " bytes, above the " +
                    std::to_string(kMaxMeshFileBytes) + "-byte limit");
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    out.assign(std::size_t(*size), '\0');
    in.read(out.data(), std::streamsize(out.size()));
    out.resize(std::size_t(in.gcount()));
    return true;
}

void check_text_encoding(const std::string& text, const std::string& name) {
    const auto starts = [&](const char* bom, std::size_t n) {
        return text.compare(0, n, bom, n) == 0;
    };
    if (starts("\xFF\xFE", 2) || starts("\xFE\xFF", 2))
        throw Error(name + ": file is UTF-16 (or UTF-32) text; save it as UTF-8 or ASCII");
    const std::size_t probe = std::min<std::size_t>(text.size(), 4096);
    std::size_t nul = 0;
    for (std::size_t i = 0; i < probe; ++i) nul += text[i] == '\0';
    if (nul > 0) {
        // ASCII stored as UTF-16 has every other byte zero.
        if (nul * 3 >= probe) throw Error(name + ": file looks like UTF-16 text; save it as UTF-8");
        throw Error(name + ": file holds binary data, not text");
    }
}

void check_declared_counts(std::size_t vertices, std::size_t faces, std::size_t fileBytes,
                           const std::string& path) {
    if (vertices > fileBytes / 2 || faces > fileBytes / 2 + 1 || faces > kMaxMeshTriangles)
        throw Error(path + ": header declares " + std::to_string(vertices) + " vertices and " +
                    std::to_string(faces) + " faces, more than a " + std::to_string(fileBytes) +
                    "-byte file can hold");
}

namespace {

std::string extension_of(const std::string& path) {
    const std::size_t dot = path.find_last_of('.');
    const std::size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace

const std::vector<std::string>& mesh_extensions() {
    static const std::vector<std::string> extensions{".obj", ".ply",  ".off",
                                                     ".stl", ".gltf", ".glb"};
    return extensions;
}

LoadedMesh load_mesh(const std::string& path, LoadProgress* progress) {
    const std::string ext = extension_of(path);
    const std::vector<std::string>& known = mesh_extensions();
    if (std::find(known.begin(), known.end(), "." + ext) == known.end())
        throw Error(path + ": unsupported mesh format '" + ext +
                    "' (use .obj, .ply, .off, .stl, .gltf or .glb)");
    std::string data;
    if (!read_text_file(path, data)) throw Error(path + ": cannot open file");
    if (data.empty()) throw Error(path + ": file is empty");
    if (ext == "obj") {
        const std::size_t slash = path.find_last_of('/');
        return parse_obj(data, slash == std::string::npos ? "" : path.substr(0, slash), path,
                         progress);
    }
    if (ext == "off") return parse_off(data, path);
    if (ext == "gltf" || ext == "glb") return load_gltf(path, data, ext == "glb");
    return load_with_openmesh(path, data);
}

}  // namespace stone
