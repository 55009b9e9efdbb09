// OFF (Object File Format) reader of our own: OpenMesh 9.0's hangs on malformed face lines (found
// by fuzzing). Header: a line holding only OFF (COFF, NOFF, CNOFF, STOFF... the letters add
// per-vertex values after x y z, ignored here), then "V F E". Then V vertex lines (x y z first)
// and F face lines "n i0 .. i(n-1)" (a colour may follow). '#' starts a comment. A bad vertex
// line is refused (later indices would shift); a bad face line is skipped and counted.
#include <charconv>
#include <regex>

#include "mesh_loading.h"
#include "stone/model/error.h"

namespace stone {

namespace {

// Tokens of the file's non-empty, non-comment lines, one line at a time.
class OffLines {
  public:
    explicit OffLines(const std::string& data) : data_(data) {}
    // The next non-empty line without its comment; false at the end of the file.
    bool next(std::string_view& line) {
        while (pos_ < data_.size()) {
            std::size_t end = data_.find_first_of("\r\n", pos_);
            if (end == std::string::npos) end = data_.size();
            std::string_view l(data_.data() + pos_, end - pos_);
            pos_ = end + 1;
            ++number_;
            if (const std::size_t hash = l.find('#'); hash != std::string_view::npos)
                l = l.substr(0, hash);
            if (l.find_first_not_of(" \t") == std::string_view::npos) continue;
            line = l;
            return true;
        }
        return false;
    }
    int number() const { return number_; }

  private:
    const std::string& data_;
    std::size_t pos_ = 0;
    int number_ = 0;
};

template <typename T>
bool next_number(std::string_view& s, T& out) {
    const std::size_t start = s.find_first_not_of(" \t");
    if (start == std::string_view::npos) return false;
    s.remove_prefix(start);
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (ec != std::errc()) return false;
    s.remove_prefix(std::size_t(ptr - s.data()));
    return s.empty() || s[0] == ' ' || s[0] == '\t';
}

}  // namespace

LoadedMesh parse_off(const std::string& data, const std::string& path) {
    check_text_encoding(data, path);
    OffLines lines(data);
    std::string_view line;
    if (!lines.next(line)) throw Error(path + ": file is empty");
    std::string keyword(line);
    while (!keyword.empty() && (keyword.back() == ' ' || keyword.back() == '\t'))
        keyword.pop_back();
    static const std::regex kKeyword("(ST)?C?N?OFF");
    if (!std::regex_match(keyword, kKeyword))
        throw Error(path +
                    ": OFF file must start with a line holding only OFF (or COFF, NOFF, "
                    "STOFF), not '" +
                    keyword.substr(0, 40) + "'");
    long long nv = -1, nf = -1, ne = -1;
    if (!lines.next(line) || !next_number(line, nv) || !next_number(line, nf) ||
        !next_number(line, ne) || nv < 0 || nf < 0 || ne < 0)
        throw Error(path + ": line " + std::to_string(lines.number()) +
                    ": expected the counts 'VERTICES FACES EDGES'");
    check_declared_counts(std::size_t(nv), std::size_t(nf), data.size(), path);

    std::vector<glm::vec3> positions(static_cast<std::size_t>(nv));
    for (glm::vec3& p : positions) {
        if (!lines.next(line) || !next_number(line, p.x) || !next_number(line, p.y) ||
            !next_number(line, p.z))
            throw Error(path + ": line " + std::to_string(lines.number()) + ": expected vertex " +
                        std::to_string(&p - positions.data()) + " of " + std::to_string(nv) +
                        " as 'x y z' (truncated or malformed file)");
    }
    std::vector<std::vector<std::uint32_t>> faces;
    faces.reserve(std::size_t(nf));
    std::size_t malformed = 0;
    for (long long f = 0; f < nf; ++f) {
        if (!lines.next(line)) {
            malformed += std::size_t(nf - f);
            break;
        }
        long long n = 0;
        std::vector<std::uint32_t> ids;
        bool ok = next_number(line, n) && n >= 3 && n <= 65536;
        for (long long k = 0; ok && k < n; ++k) {
            long long id = -1;
            ok = next_number(line, id) && id >= 0 && id < nv;
            if (ok) ids.push_back(std::uint32_t(id));
        }
        if (!ok) {
            ++malformed;
            continue;
        }
        faces.push_back(std::move(ids));
    }
    LoadedMesh result;
    if (nf == 0) {  // vertices only: a point cloud
        build_point_cloud(positions, {}, path, result);
        return result;
    }
    if (malformed)
        result.warnings.push_back(path + ": " + std::to_string(malformed) + " of " +
                                  std::to_string(nf) +
                                  " face lines skipped (malformed, missing or out-of-range index)");
    build_mesh_from_polygons(positions, faces, path, result);
    return result;
}

}  // namespace stone
