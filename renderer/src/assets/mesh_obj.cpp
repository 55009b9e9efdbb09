// Wavefront OBJ + MTL, parsed by our own tolerant reader.
//
// Why not a library: DESIGN.md records that OpenMesh 9.0's OBJ reader silently misreads quads with
// UVs, drops non-finite vertices (shifting every later index) and collapses hard-edged normals, and
// that tinyobjloader 2.0 refuses a whole file over one odd face, mishandles a UTF-8 BOM and line
// continuations, and returns out-of-range indices unchecked. This reader keeps every vertex slot
// (so indices stay right), skips only the faces it cannot use and counts them in warnings.
//
// Index:
//   1. Text: encoding checks, BOM, CR / CRLF / LF, '\' continuations, tokens and numbers
//   2. MTL: materials, map_Kd resolution, textures
//   3. Faces: index resolution
//   4. ObjReader: each statement (v, vn, vt, f, mtllib, usemtl), then warnings and the mesh
//      (corners -> split vertices -> material groups) or the point cloud
//   5. parse_obj: lines -> the reader
#include <sys/stat.h>
#include <charconv>
#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>
#include <map>
#include <sstream>
#include <unordered_map>

#include "mesh_loading.h"
#include "stone/assets/image_io.h"
#include "stone/assets/mesh_io.h"
#include "stone/model/error.h"
#include "stone/model/math.h"

namespace stone {

namespace {

// ---- 1. Text -----------------------------------------------------------------------------------

// Splits into logical lines: LF, CRLF and lone CR all end a line; a trailing backslash joins the
// next physical line. f(line, lineNumber, byteOffset): lineNumber is the 1-based physical line
// where the logical line starts, byteOffset where it ends.
template <typename F>
void for_each_line(const std::string& text, F&& f) {
    std::string logical;
    std::size_t start = 0;
    int physical = 0;
    int logicalStart = 1;
    const std::size_t n = text.size();
    while (start <= n) {
        std::size_t end = start;
        while (end < n && text[end] != '\n' && text[end] != '\r') ++end;
        ++physical;
        std::string_view piece(text.data() + start, end - start);
        if (logical.empty()) logicalStart = physical;
        // Continuation: a backslash as the last non-blank character.
        std::size_t last = piece.find_last_not_of(" \t");
        const bool continues = last != std::string_view::npos && piece[last] == '\\';
        if (continues) {
            logical.append(piece.substr(0, last));
            logical.push_back(' ');
        } else {
            logical.append(piece);
            f(std::string_view(logical), logicalStart, end);
            logical.clear();
        }
        if (end >= n) break;
        start = end + ((text[end] == '\r' && end + 1 < n && text[end + 1] == '\n') ? 2 : 1);
    }
    if (!logical.empty()) f(std::string_view(logical), logicalStart, n);
}

std::string_view next_token(std::string_view& s) {
    std::size_t b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos) {
        s = {};
        return {};
    }
    std::size_t e = s.find_first_of(" \t", b);
    if (e == std::string_view::npos) e = s.size();
    std::string_view token = s.substr(b, e - b);
    s.remove_prefix(e);
    return token;
}

std::string_view trim(std::string_view s) {
    const std::size_t b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos) return {};
    const std::size_t e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

// A finite float, or nothing (missing, malformed, out of range, nan or inf).
std::optional<float> parse_float(std::string_view token) {
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);
    float value = 0.0f;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(value))
        return std::nullopt;
    return value;
}

std::optional<long> parse_int(std::string_view token) {
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);
    long value = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
    return value;
}

// ---- 2. MTL ------------------------------------------------------------------------------------

// Number of arguments each map_* option takes (MTL spec, Wavefront "Alias|Wavefront OBJ / MTL").
int map_option_arguments(std::string_view option) {
    static const std::map<std::string_view, int> kArgs = {
        {"-blendu", 1}, {"-blendv", 1},  {"-bm", 1}, {"-boost", 1},  {"-cc", 1},
        {"-clamp", 1},  {"-imfchan", 1}, {"-mm", 2}, {"-texres", 1}, {"-type", 1},
        {"-o", 3},      {"-s", 3},       {"-t", 3}};
    const auto it = kArgs.find(option);
    return it == kArgs.end() ? -1 : it->second;
}

// map_Kd's argument: options stripped (-o/-s/-t take up to three numbers), the rest is the file
// name, which may contain spaces.
std::string strip_map_options(std::string_view rest) {
    for (;;) {
        std::string_view probe = rest;
        std::string_view token = next_token(probe);
        if (token.size() < 2 || token[0] != '-') break;
        const int args = map_option_arguments(token);
        if (args < 0) break;
        rest = probe;
        for (int i = 0; i < args; ++i) {
            std::string_view peek = rest;
            std::string_view value = next_token(peek);
            // -o/-s/-t take 1 to 3 numbers; stop at the first non-number.
            if (args == 3 && i > 0 && !parse_float(value)) break;
            rest = peek;
        }
    }
    return std::string(trim(rest));
}

bool file_exists(const std::string& path) {
    struct stat st {};
    return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string join_path(const std::string& dir, const std::string& name) {
    if (name.empty() || name[0] == '/' || dir.empty()) return name;
    return dir.back() == '/' ? dir + name : dir + "/" + name;
}

// Resolves a map_Kd path as users expect: backslashes become slashes, a leading "./" is dropped,
// relative paths are taken from the MTL's folder; if that misses, the bare file name in the MTL's
// folder (exporters often write absolute paths from the author's machine).
std::string resolve_texture_path(std::string raw, const std::string& mtlDir) {
    for (char& c : raw)
        if (c == '\\') c = '/';
    while (raw.rfind("./", 0) == 0) raw.erase(0, 2);
    const std::string direct = join_path(mtlDir, raw);
    if (file_exists(direct)) return direct;
    const std::size_t slash = raw.find_last_of('/');
    if (slash != std::string::npos) {
        const std::string bare = join_path(mtlDir, raw.substr(slash + 1));
        if (file_exists(bare)) return bare;
    }
    return direct;
}

struct MtlContext {
    std::vector<Material>& materials;
    std::map<std::string, std::uint32_t>& byName;
    std::map<std::string, std::shared_ptr<const Texture>>& textureCache;
    LoadedMesh& result;
};

std::shared_ptr<const Texture> texture_for(const std::string& path, MtlContext& ctx,
                                           bool& missing) {
    auto it = ctx.textureCache.find(path);
    if (it != ctx.textureCache.end()) {
        missing = it->second == nullptr;
    } else {
        std::shared_ptr<const Texture> texture;
        try {
            texture = std::make_shared<const Texture>(load_texture(path));
        } catch (const Error& e) {
            ctx.result.warnings.push_back(std::string(e.what()) + "; using a checker texture");
            ctx.result.texturesMissing.push_back(path);
        }
        it = ctx.textureCache.emplace(path, texture).first;
        missing = texture == nullptr;
    }
    if (missing) {
        static const std::shared_ptr<const Texture> checker =
            std::make_shared<const Texture>(make_checker_texture());
        return checker;
    }
    return it->second;
}

void parse_mtl(const std::string& text, const std::string& mtlDir, const std::string& name,
               MtlContext& ctx) {
    Material* current = nullptr;
    int unknown = 0;
    for_each_line(text, [&](std::string_view line, int lineNumber, std::size_t) {
        std::string_view rest = line;
        const std::string_view key = next_token(rest);
        if (key.empty() || key[0] == '#') return;
        if (key == "newmtl") {
            const std::string materialName(trim(rest));
            auto found = ctx.byName.find(materialName);
            if (found == ctx.byName.end()) {
                ctx.materials.push_back(Material{});
                ctx.materials.back().name = materialName;
                found =
                    ctx.byName.emplace(materialName, std::uint32_t(ctx.materials.size() - 1)).first;
            }
            current = &ctx.materials[found->second];
            return;
        }
        if (!current) return;
        auto numbers = [&](int count) -> std::optional<glm::vec3> {
            glm::vec3 v(0.0f);
            std::string_view r = rest;
            for (int i = 0; i < count; ++i) {
                const auto f = parse_float(next_token(r));
                if (!f) {
                    if (i == 1) return glm::vec3(v.x);  // "Kd 0.5" means grey
                    return std::nullopt;
                }
                v[i] = *f;
            }
            return v;
        };
        if (key == "Kd" || key == "Ks") {
            const auto v = numbers(3);
            if (!v) {
                ctx.result.warnings.push_back(name + ":" + std::to_string(lineNumber) + ": " +
                                              std::string(key) + " is not three numbers; ignored");
                return;
            }
            if (key == "Kd")
                current->baseColor = saturate(*v);
            else
                current->specularIntensity = saturate((v->x + v->y + v->z) / 3.0f);
        } else if (key == "Ns" || key == "Pm" || key == "Pr") {
            const auto f = parse_float(next_token(rest));
            if (!f) {
                ctx.result.warnings.push_back(name + ":" + std::to_string(lineNumber) + ": " +
                                              std::string(key) + " is not a number; ignored");
                return;
            }
            if (key == "Ns")
                current->specularPower = std::fmax(*f, 0.0f);
            else if (key == "Pm")
                current->metallic = saturate(*f);
            else
                current->roughness = saturate(*f);
        } else if (key == "map_Kd") {
            const std::string raw = strip_map_options(rest);
            if (raw.empty()) return;
            current->texturePath = resolve_texture_path(raw, mtlDir);
            current->texture = texture_for(current->texturePath, ctx, current->textureMissing);
        } else {
            ++unknown;  // Ka, Ke, illum, d, Tr, bump maps...: not modelled
        }
    });
}

// ---- 3. Faces ----------------------------------------------------------------------------------

struct Corner {
    long position = -1;  // resolved 0-based indices, -1 = absent
    long uv = -1;
    long normal = -1;
};

enum class IndexProblem { None, Zero, OutOfRange, Malformed };

// OBJ index: 1-based, negative = relative to the end of the list so far, 0 is invalid.
IndexProblem resolve_index(std::string_view token, std::size_t count, long& out) {
    const auto v = parse_int(token);
    if (!v) return IndexProblem::Malformed;
    if (*v == 0) return IndexProblem::Zero;
    const long resolved = *v > 0 ? *v - 1 : long(count) + *v;
    if (resolved < 0 || resolved >= long(count)) return IndexProblem::OutOfRange;
    out = resolved;
    return IndexProblem::None;
}

// Counts of what was skipped, each with the first line it happened on.
struct Tally {
    std::size_t count = 0;
    int firstLine = 0;
    void add(int line) {
        if (count++ == 0) firstLine = line;
    }
};

// ---- 4. The reader: one statement at a time, then the mesh ------------------------------------

class ObjReader {
  public:
    ObjReader(const std::string& baseDir, const std::string& name)
        : baseDir_(baseDir), name_(name) {}

    void statement(std::string_view line, int lineNumber) {
        std::string_view rest = line;
        const std::string_view key = next_token(rest);
        if (key.empty() || key[0] == '#') return;
        if (key == "v" || key == "vn")
            vector(key, rest, lineNumber);
        else if (key == "vt")
            texture_coordinate(rest, lineNumber);
        else if (key == "f")
            face(rest, lineNumber);
        else if (key == "mtllib")
            material_libraries(rest);
        else if (key == "usemtl")
            use_material(rest, lineNumber);
        else if (key == "o" || key == "g" || key == "s" || key == "l" || key == "p" ||
                 key == "vp" || key == "cstype" || key == "deg" || key == "curv" || key == "parm" ||
                 key == "end" || key == "surf")
            return;  // groups, smoothing groups, lines, points and free-form geometry: not drawn
        else
            ++unknownStatements_;
    }

    // The warnings, then the mesh (or the point cloud when the file has vertices and no faces).
    LoadedMesh finish() {
        add_warnings();
        if (faceLines_ == 0 && !positions_.empty()) return point_cloud();
        if (triangles_.empty())
            throw Error(name_ + ": no drawable faces" +
                        (positions_.empty()
                             ? std::string(" (no vertices either: is this an OBJ file?)")
                             : std::string()));
        build_mesh();
        return std::move(result_);
    }

  private:
    struct Face {
        std::array<Corner, 3> corners;
        std::uint32_t material;
    };

    // v or vn: three numbers.
    void vector(std::string_view key, std::string_view rest, int lineNumber) {
        glm::vec3 v(0.0f);
        bool ok = true;
        for (int i = 0; i < 3 && ok; ++i) {
            const auto f = parse_float(next_token(rest));
            ok = f.has_value();
            if (ok) v[i] = *f;
        }
        if (key == "v") {
            positions_.push_back(v);
            positionValid_.push_back(ok);
            if (!ok) badVertex_.add(lineNumber);
        } else {
            normals_.push_back(v);
            const bool usable = ok && glm::dot(v, v) > 0.0f;
            normalValid_.push_back(usable);
            if (!usable) badNormal_.add(lineNumber);
        }
    }

    // vt: u and an optional v.
    void texture_coordinate(std::string_view rest, int lineNumber) {
        const auto u = parse_float(next_token(rest));
        std::string_view r = rest;
        const std::string_view vToken = next_token(r);
        const auto v = vToken.empty() ? std::optional<float>(0.0f) : parse_float(vToken);
        uvs_.push_back(u && v ? glm::vec2(*u, *v) : glm::vec2(0.0f));
        uvValid_.push_back(u && v);
        if (!(u && v)) badUv_.add(lineNumber);
    }

    // One corner's "p", "p/t", "p//n" or "p/t/n"; false when the face is to be skipped.
    bool corner(std::string_view token, int lineNumber, Corner& c) {
        std::string_view parts[3];
        int partCount = 0;
        std::size_t startPos = 0;
        for (;;) {
            const std::size_t slash = token.find('/', startPos);
            if (partCount == 2 || slash == std::string_view::npos) {
                parts[partCount++] = token.substr(startPos);
                break;
            }
            parts[partCount++] = token.substr(startPos, slash - startPos);
            startPos = slash + 1;
        }
        const std::size_t counts[3] = {positions_.size(), uvs_.size(), normals_.size()};
        long* targets[3] = {&c.position, &c.uv, &c.normal};
        for (int k = 0; k < partCount; ++k) {
            if (k > 0 && parts[k].empty()) continue;  // "1//3", "1//", "1/": absent
            const IndexProblem problem = resolve_index(parts[k], counts[k], *targets[k]);
            if (problem == IndexProblem::Zero) zeroIndex_.add(lineNumber);
            if (problem == IndexProblem::OutOfRange) outOfRange_.add(lineNumber);
            if (problem == IndexProblem::Malformed) malformedIndex_.add(lineNumber);
            if (problem != IndexProblem::None) return false;
        }
        if (!positionValid_[c.position]) {
            badCornerVertex_.add(lineNumber);
            return false;
        }
        if (c.uv >= 0 && !uvValid_[c.uv]) {
            badUvRef_.add(lineNumber);
            c.uv = -1;
        }
        if (c.normal >= 0 && !normalValid_[c.normal]) {
            badNormalRef_.add(lineNumber);
            c.normal = -1;
        }
        return true;
    }

    // f: its corners, triangulated; degenerate triangles dropped.
    void face(std::string_view rest, int lineNumber) {
        ++faceLines_;
        std::vector<Corner> corners;
        for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
            Corner c;
            if (!corner(token, lineNumber, c)) return;
            corners.push_back(c);
        }
        if (corners.size() < 3) {
            tooFewCorners_.add(lineNumber);
            return;
        }
        std::vector<glm::vec3> polygon;
        for (const Corner& c : corners) polygon.push_back(positions_[c.position]);
        bool fanned = false;
        const std::vector<std::array<int, 3>> tris = triangulate_polygon(polygon, fanned);
        if (fanned) fannedFaces_.add(lineNumber);
        for (const auto& tri : tris) {
            const glm::vec3 a = polygon[tri[0]], b = polygon[tri[1]], c = polygon[tri[2]];
            const glm::vec3 n = glm::cross(b - a, c - a);
            if (!(glm::dot(n, n) > 0.0f)) {
                degenerate_.add(lineNumber);
                continue;
            }
            triangles_.push_back(
                {{corners[tri[0]], corners[tri[1]], corners[tri[2]]}, currentMaterial_});
        }
        if (triangles_.size() > kMaxMeshTriangles)
            throw Error(name_ + ": more than " + std::to_string(kMaxMeshTriangles) +
                        " triangles, the loader's limit");
    }

    // mtllib: one file named with spaces, or several.
    void material_libraries(std::string_view rest) {
        const std::string whole(trim(rest));
        std::vector<std::string> files;
        if (file_exists(join_path(baseDir_, whole))) {
            files.push_back(whole);
        } else {
            for (std::string_view t = next_token(rest); !t.empty(); t = next_token(rest))
                files.emplace_back(t);
        }
        for (const std::string& file : files) {
            std::string relative = file;
            for (char& ch : relative)
                if (ch == '\\') ch = '/';
            const std::string path = join_path(baseDir_, relative);
            std::string mtlText;
            if (!read_text_file(path, mtlText)) {
                missingMtl_.push_back(path);
                continue;
            }
            const std::size_t slash = path.find_last_of('/');
            parse_mtl(mtlText, slash == std::string::npos ? "" : path.substr(0, slash), path, mtl_);
        }
    }

    void use_material(std::string_view rest, int lineNumber) {
        const std::string materialName(trim(rest));
        const auto it = materialByName_.find(materialName);
        if (it == materialByName_.end()) {
            unknownMaterial_.add(lineNumber);
            currentMaterial_ = UINT32_MAX;
        } else {
            currentMaterial_ = it->second;
        }
    }

    void add_warnings() {
        auto warn = [&](const Tally& t, const std::string& what) {
            if (t.count)
                result_.warnings.push_back(name_ + ": " + std::to_string(t.count) + " " + what +
                                           " (first at line " + std::to_string(t.firstLine) + ")");
        };
        warn(badVertex_, "vertex lines without three finite numbers kept as unusable slots");
        warn(badUv_, "texture coordinate lines without finite numbers");
        warn(badNormal_, "normal lines without three finite numbers or of zero length");
        warn(zeroIndex_, "faces skipped: index 0 (OBJ indices start at 1)");
        warn(outOfRange_, "faces skipped: index out of range");
        warn(malformedIndex_, "faces skipped: malformed index");
        warn(badCornerVertex_, "faces skipped: they use an unusable vertex");
        warn(tooFewCorners_, "faces skipped: fewer than 3 corners");
        warn(degenerate_, "degenerate triangles dropped (zero area)");
        warn(fannedFaces_, "faces of more than " + std::to_string(kEarClippingCorners) +
                               " corners triangulated as fans (right for convex faces only)");
        warn(badUvRef_, "corners use an unusable texture coordinate (set to 0, 0)");
        warn(badNormalRef_, "corners use an unusable normal (recomputed)");
        warn(unknownMaterial_, "usemtl of a material no MTL defines (default material used)");
        for (const std::string& m : missingMtl_)
            result_.warnings.push_back(name_ + ": material library " + m +
                                       " not found; default material used");
        if (unknownStatements_)
            result_.warnings.push_back(name_ + ": " + std::to_string(unknownStatements_) +
                                       " lines with unknown statements ignored");
    }

    // Vertices and no faces: a point cloud. vn lines, when there is one per v, are its normals
    // (a point cloud's faces cannot pair them).
    LoadedMesh point_cloud() {
        const bool paired = normals_.size() == positions_.size();
        std::vector<glm::vec3> cloud, cloudNormals;
        for (std::size_t i = 0; i < positions_.size(); ++i) {
            if (!positionValid_[i]) continue;
            cloud.push_back(positions_[i]);
            if (paired) cloudNormals.push_back(normalValid_[i] ? normals_[i] : glm::vec3(0.0f));
        }
        if (!materials_.empty()) result_.mesh.materials.push_back(materials_[0]);
        build_point_cloud(cloud, cloudNormals, name_, result_);
        return std::move(result_);
    }

    // Material list: the MTL's, then a default for faces without one (only if used).
    void assign_default_material() {
        Mesh& mesh = result_.mesh;
        mesh.materials = materials_;
        std::uint32_t defaultMaterial = UINT32_MAX;
        for (Face& f : triangles_)
            if (f.material == UINT32_MAX) {
                if (defaultMaterial == UINT32_MAX) {
                    defaultMaterial = std::uint32_t(mesh.materials.size());
                    mesh.materials.push_back(Material{});
                }
                f.material = defaultMaterial;
            }
    }

    // The indexed mesh: vertices split where position, UV, normal or material differ at a corner,
    // triangles grouped by material.
    void build_mesh() {
        assign_default_material();
        Mesh& mesh = result_.mesh;
        bool allNormals = true;
        bool anyNormal = false;
        bool anyUv = false;
        for (const Face& f : triangles_)
            for (const Corner& c : f.corners) {
                allNormals = allNormals && c.normal >= 0;
                anyNormal = anyNormal || c.normal >= 0;
                anyUv = anyUv || c.uv >= 0;
            }
        struct Key {
            long p, t, n;
            std::uint32_t m;
            bool operator==(const Key& o) const {
                return p == o.p && t == o.t && n == o.n && m == o.m;
            }
        };
        struct KeyHash {
            std::size_t operator()(const Key& k) const {
                std::size_t h = std::size_t(k.p) * 0x9E3779B97F4A7C15ull;
                h ^= std::size_t(k.t + 1) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
                h ^= std::size_t(k.n + 1) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
                return h ^ (std::size_t(k.m) << 1);
            }
        };
        std::unordered_map<Key, std::uint32_t, KeyHash> vertexOf;
        std::vector<std::vector<std::uint32_t>> byMaterial(mesh.materials.size());
        for (const Face& f : triangles_)
            for (const Corner& c : f.corners) {
                const Key key{c.position, c.uv, allNormals ? c.normal : -1, f.material};
                auto [it, inserted] = vertexOf.emplace(key, std::uint32_t(mesh.positions.size()));
                if (inserted) {
                    mesh.positions.push_back(positions_[c.position]);
                    mesh.uvs.push_back(c.uv >= 0 ? uvs_[c.uv] : glm::vec2(0.0f));
                    mesh.normals.push_back(allNormals ? safe_normalize(normals_[c.normal])
                                                      : glm::vec3(0.0f));
                }
                byMaterial[f.material].push_back(it->second);
            }
        for (std::uint32_t m = 0; m < byMaterial.size(); ++m) {
            if (byMaterial[m].empty()) continue;
            mesh.groups.push_back({std::uint32_t(mesh.indices.size() / 3),
                                   std::uint32_t(byMaterial[m].size() / 3), m});
            mesh.indices.insert(mesh.indices.end(), byMaterial[m].begin(), byMaterial[m].end());
        }
        if (!allNormals && anyNormal)
            result_.warnings.push_back(name_ +
                                       ": some corners have no normal; smooth normals computed "
                                       "for the whole mesh");
        mesh.uvsFromFile = anyUv;
        mesh.normalsFromFile = allNormals;
        if (!allNormals) compute_normals(mesh);
        validate_mesh(mesh);
    }

    const std::string& baseDir_;
    const std::string& name_;
    LoadedMesh result_;
    std::vector<Material> materials_;
    std::map<std::string, std::uint32_t> materialByName_;
    std::map<std::string, std::shared_ptr<const Texture>> textureCache_;
    MtlContext mtl_{materials_, materialByName_, textureCache_, result_};

    // Slots are kept for unusable values (flagged) so later indices still point at the right one.
    std::vector<glm::vec3> positions_;
    std::vector<bool> positionValid_;
    std::vector<glm::vec2> uvs_;
    std::vector<bool> uvValid_;
    std::vector<glm::vec3> normals_;
    std::vector<bool> normalValid_;

    std::vector<Face> triangles_;
    std::uint32_t currentMaterial_ = UINT32_MAX;  // UINT32_MAX = the default material
    Tally badVertex_, badUv_, badNormal_, zeroIndex_, outOfRange_, malformedIndex_, tooFewCorners_,
        badCornerVertex_, degenerate_, unknownMaterial_, badUvRef_, badNormalRef_, fannedFaces_;
    std::size_t unknownStatements_ = 0;
    std::size_t faceLines_ = 0;
    std::vector<std::string> missingMtl_;
};

}  // namespace

// ---- 5. parse_obj ------------------------------------------------------------------------------

LoadedMesh parse_obj(const std::string& text, const std::string& baseDir, const std::string& name,
                     LoadProgress* progress) {
    check_text_encoding(text, name);
    std::string_view body(text);
    if (body.substr(0, 3) == "\xEF\xBB\xBF") body.remove_prefix(3);  // UTF-8 BOM
    const std::string content(body);
    ObjReader reader(baseDir, name);
    for_each_line(content, [&](std::string_view line, int lineNumber, std::size_t offset) {
        if (progress && (lineNumber & 0xFFF) == 0) {
            progress->fraction = float(double(offset) / double(content.size()));
            if (progress->cancel) throw Error(name + ": loading cancelled");
        }
        reader.statement(line, lineNumber);
    });
    if (progress) progress->fraction = 1.0f;
    return reader.finish();
}

}  // namespace stone
