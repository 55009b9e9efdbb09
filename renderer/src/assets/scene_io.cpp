// Scene files: JSON through nlohmann-json. The format is documented in docs/scene-format.md.
// Every value is checked for type and range; errors name the key path ("lights.point[0].radius").
#include "stone/assets/scene_io.h"

#include <sys/stat.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "stone/assets/file_io.h"
#include "stone/assets/mesh_io.h"
#include "stone/model/color.h"
#include "stone/model/error.h"

#ifndef STONE_ASSET_DIR
#define STONE_ASSET_DIR "assets"
#endif

namespace stone {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxSceneFileBytes = 16u << 20;
constexpr int kMaxStars = 1'000'000;
constexpr std::size_t kMaxLightsPerType = 64;

// Reads one JSON object, remembering which keys were used so the rest can be reported.
class ObjectReader {
  public:
    ObjectReader(const json& object, std::string path, std::vector<std::string>& warnings,
                 const std::string& file)
        : object_(object), path_(std::move(path)), warnings_(warnings), file_(file) {
        if (!object_.is_object()) fail(path_.empty() ? "the scene" : path_, "must be an object");
    }

    ~ObjectReader() noexcept(false) {
        if (std::uncaught_exceptions() > 0) return;
        for (const auto& [key, value] : object_.items())
            if (!used_.count(key))
                warnings_.push_back(file_ + ": unknown key '" + join(key) + "' ignored");
    }

    bool has(const std::string& key) {
        used_.insert(key);
        return object_.contains(key);
    }

    const json& raw(const std::string& key) {
        used_.insert(key);
        return object_.at(key);
    }

    std::string join(const std::string& key) const {
        return path_.empty() ? key : path_ + "." + key;
    }

    [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
        throw Error(file_ + ": " + where + " " + problem);
    }

    void number(const std::string& key, float& out, float lo, float hi) {
        if (!has(key)) return;
        const json& v = raw(key);
        if (!v.is_number())
            fail(join(key), "must be a number (got " + std::string(v.type_name()) + ")");
        const double d = v.get<double>();
        if (!std::isfinite(d) || d < lo || d > hi)
            fail(join(key),
                 "must be between " + fmt(lo) + " and " + fmt(hi) + " (got " + v.dump() + ")");
        out = float(d);
    }

    void integer(const std::string& key, int& out, int lo, int hi) {
        if (!has(key)) return;
        const json& v = raw(key);
        if (!v.is_number_integer()) fail(join(key), "must be an integer (got " + v.dump() + ")");
        const long long i = v.get<long long>();
        if (i < lo || i > hi)
            fail(join(key), "must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                                " (got " + v.dump() + ")");
        out = int(i);
    }

    void boolean(const std::string& key, bool& out) {
        if (!has(key)) return;
        const json& v = raw(key);
        if (!v.is_boolean()) fail(join(key), "must be true or false (got " + v.dump() + ")");
        out = v.get<bool>();
    }

    void string(const std::string& key, std::string& out) {
        if (!has(key)) return;
        const json& v = raw(key);
        if (!v.is_string()) fail(join(key), "must be a string (got " + v.dump() + ")");
        out = v.get<std::string>();
    }

    void vec3(const std::string& key, glm::vec3& out, float limit = 1e6f) {
        if (!has(key)) return;
        const json& v = raw(key);
        if (!v.is_array() || v.size() != 3)
            fail(join(key), "must be an array of three numbers (got " + v.dump() + ")");
        for (int i = 0; i < 3; ++i) {
            if (!v[i].is_number()) fail(join(key), "must hold numbers only (got " + v.dump() + ")");
            const double d = v[i].get<double>();
            if (!std::isfinite(d) || std::fabs(d) > limit)
                fail(join(key),
                     "must hold numbers within +-" + fmt(limit) + " (got " + v.dump() + ")");
            out[i] = float(d);
        }
    }

    // [r, g, b] in [0, 1], "0xAARRGGBB" or "#RRGGBB".
    void color(const std::string& key, glm::vec3& out) {
        if (!has(key)) return;
        const json& v = raw(key);
        if (v.is_string()) {
            const std::string s = v.get<std::string>();
            std::string hex;
            if (s.size() == 10 && (s.rfind("0x", 0) == 0 || s.rfind("0X", 0) == 0))
                hex = s.substr(2);
            else if (s.size() == 7 && s[0] == '#')
                hex = "FF" + s.substr(1);
            if (hex.size() != 8 ||
                hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
                fail(join(key),
                     "must be [r, g, b], \"0xAARRGGBB\" or \"#RRGGBB\" (got " + v.dump() + ")");
            out = unpack_color(PackedColor(std::stoul(hex, nullptr, 16)));
            return;
        }
        glm::vec3 c(0.0f);
        vec3(key, c);
        for (int i = 0; i < 3; ++i)
            if (c[i] < 0.0f || c[i] > 1.0f)
                fail(join(key), "components must be between 0 and 1 (got " + v.dump() + ")");
        out = c;
    }

    void falloff(const std::string& key, Falloff& out) {
        std::string name;
        string(key, name);
        if (name.empty()) return;
        if (name == "linear")
            out = Falloff::Linear;
        else if (name == "quadratic")
            out = Falloff::Quadratic;
        else if (name == "inverse_square")
            out = Falloff::InverseSquare;
        else
            fail(join(key),
                 "must be \"linear\", \"quadratic\" or \"inverse_square\" (got \"" + name + "\")");
    }

    template <typename T, typename F>
    void array(const std::string& key, std::vector<T>& out, F&& readOne) {
        if (!has(key)) return;
        const json& v = raw(key);
        if (!v.is_array())
            fail(join(key), "must be an array (got " + std::string(v.type_name()) + ")");
        if (v.size() > kMaxLightsPerType)
            fail(join(key), "holds " + std::to_string(v.size()) + " entries, above the limit of " +
                                std::to_string(kMaxLightsPerType));
        out.clear();
        for (std::size_t i = 0; i < v.size(); ++i) {
            ObjectReader item(v[i], join(key) + "[" + std::to_string(i) + "]", warnings_, file_);
            T value{};
            readOne(item, value);
            out.push_back(value);
        }
    }

    ObjectReader child(const std::string& key) {
        return ObjectReader(raw(key), join(key), warnings_, file_);
    }

  private:
    static std::string fmt(float f) {
        std::ostringstream s;
        s << f;
        return s.str();
    }

    const json& object_;
    std::string path_;
    std::vector<std::string>& warnings_;
    const std::string& file_;
    std::set<std::string> used_;
};

constexpr float kBig = 1e6f;

void read_directional(ObjectReader& r, DirectionalLight& l) {
    r.boolean("enabled", l.enabled);
    r.vec3("direction", l.direction);
    r.color("color", l.color);
    r.number("intensity", l.intensity, 0.0f, 1000.0f);
}

void read_point(ObjectReader& r, PointLight& l) {
    r.boolean("enabled", l.enabled);
    r.vec3("position", l.position);
    r.color("color", l.color);
    r.number("intensity", l.intensity, 0.0f, 1000.0f);
    r.number("radius", l.radius, 0.0f, kBig);
    r.falloff("falloff", l.falloff);
    if (r.has("pulse")) {
        ObjectReader p = r.child("pulse");
        p.boolean("enabled", l.pulse.enabled);
        p.number("min_radius", l.pulse.minRadius, 0.0f, kBig);
        p.number("max_radius", l.pulse.maxRadius, 0.0f, kBig);
        p.number("period", l.pulse.periodSeconds, 0.0f, kBig);
    }
}

void read_spot(ObjectReader& r, SpotLight& l) {
    r.boolean("enabled", l.enabled);
    r.vec3("position", l.position);
    r.vec3("direction", l.direction);
    r.color("color", l.color);
    r.number("intensity", l.intensity, 0.0f, 1000.0f);
    r.number("inner_angle", l.innerAngleDegrees, 0.0f, 180.0f);
    r.number("outer_angle", l.outerAngleDegrees, 0.0f, 180.0f);
    r.number("range", l.range, 0.0f, kBig);
    r.falloff("falloff", l.falloff);
    if (l.outerAngleDegrees < l.innerAngleDegrees)
        r.fail(r.join("outer_angle"), "must not be smaller than inner_angle");
}

// Each key of the "settings" section is one RenderSettings field.
void read_settings(ObjectReader& r, RenderSettings& s) {
    r.boolean("backface_culling", s.backfaceCulling);
    r.boolean("textures", s.textures);
    std::string name;
    r.string("filter", name);
    if (!name.empty()) {
        const auto filter = parse_texture_filter(name);
        if (!filter)
            r.fail(r.join("filter"),
                   "must be \"nearest\", \"bilinear\" or \"trilinear\" (got \"" + name + "\")");
        s.filter = *filter;
    }
    name.clear();
    r.string("wrap", name);
    if (!name.empty()) {
        const auto wrap = parse_texture_wrap(name);
        if (!wrap) r.fail(r.join("wrap"), "must be \"repeat\" or \"clamp\" (got \"" + name + "\")");
        s.wrap = *wrap;
    }
    r.boolean("perspective_correct", s.perspectiveCorrect);
    r.integer("subpixel_bits", s.subpixelBits, 4, 8);
    if (s.subpixelBits != 4 && s.subpixelBits != 8)
        r.fail(r.join("subpixel_bits"), "must be 4 or 8");
    r.integer("supersample", s.supersample, 1, 4);
    if (s.supersample == 3) r.fail(r.join("supersample"), "must be 1, 2 or 4");
    r.number("render_scale", s.renderScale, 1.0f / 16.0f, 1.0f);
    r.boolean("fast_math", s.fastMath);
    r.number("point_size", s.pointSize, 1.0f, 64.0f);
}

json settings_json(const RenderSettings& s) {
    return {{"backface_culling", s.backfaceCulling},
            {"textures", s.textures},
            {"filter", to_string(s.filter)},
            {"wrap", to_string(s.wrap)},
            {"perspective_correct", s.perspectiveCorrect},
            {"subpixel_bits", s.subpixelBits},
            {"supersample", s.supersample},
            {"render_scale", s.renderScale},
            {"fast_math", s.fastMath},
            {"point_size", s.pointSize}};
}

std::string line_and_column(const std::string& text, std::size_t byte) {
    int line = 1, column = 1;
    for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

json vec(glm::vec3 v) {
    return json::array({v.x, v.y, v.z});
}

// The text as JSON; a syntax error names its line and column.
json parse_json(const std::string& text, const std::string& file) {
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        std::string what = e.what();
        const std::size_t colon = what.rfind(": ");
        throw Error(file + ": invalid JSON at " +
                    line_and_column(text, e.byte == 0 ? 0 : e.byte - 1) +
                    (colon == std::string::npos ? "" : " (" + what.substr(colon + 2) + ")"));
    } catch (const json::exception& e) {
        // Found by fuzzing: a number too large for a double ("5E8888") is out_of_range, not a
        // parse_error.
        std::string what = e.what();
        const std::size_t bracket = what.find("] ");
        throw Error(file + ": invalid JSON (" +
                    (bracket == std::string::npos ? what : what.substr(bracket + 2)) + ")");
    }
}

void read_camera(ObjectReader& c, Camera& camera) {
    c.vec3("eye", camera.eye);
    c.vec3("target", camera.target);
    c.vec3("up", camera.up);
    c.number("fov", camera.fovYDegrees, 1.0f, 179.0f);
    c.number("near", camera.nearPlane, 1e-6f, kBig);
    c.number("far", camera.farPlane, 1e-6f, 1e9f);
    if (!(camera.farPlane > camera.nearPlane))
        c.fail("camera.far", "must be greater than camera.near");
}

// The material values that replace every material's own: only those the file gives.
void read_material_override(ObjectReader& m, MaterialOverride& o) {
    auto opt = [&](const std::string& key, std::optional<float>& out, float lo, float hi) {
        float v = 0.0f;
        if (!m.has(key)) return;
        m.number(key, v, lo, hi);
        out = v;
    };
    if (m.has("base_color")) {
        glm::vec3 c(1.0f);
        m.color("base_color", c);
        o.baseColor = c;
    }
    opt("specular_intensity", o.specularIntensity, 0.0f, 100.0f);
    opt("specular_power", o.specularPower, 0.0f, 1e6f);
    opt("metallic", o.metallic, 0.0f, 1.0f);
    opt("roughness", o.roughness, 0.0f, 1.0f);
}

void read_stars(ObjectReader& s, StarField& stars) {
    s.boolean("enabled", stars.enabled);
    s.integer("count", stars.count, 0, kMaxStars);
    int seed = int(stars.seed);
    s.integer("seed", seed, 0, 2147483647);
    stars.seed = std::uint32_t(seed);
}

}  // namespace

LoadedScene parse_scene(const std::string& text, const std::string& baseDir,
                        const std::string& file, LoadProgress* progress) {
    const json root = parse_json(text, file);
    LoadedScene result;
    Scene& scene = result.scene;
    bool cameraGiven = false;
    {
        ObjectReader r(root, "", result.warnings, file);
        r.string("mesh", scene.meshPath);
        if (scene.meshPath.empty())
            r.fail("mesh", "is required (a path relative to the scene file)");
        std::string shading;
        r.string("shading", shading);
        if (!shading.empty()) {
            const auto model = parse_shading_model(shading);
            if (!model)
                r.fail("shading", "must be flat, gouraud, phong or pbr (got \"" + shading + "\")");
            scene.shading = *model;
        }
        r.color("background", scene.background);
        if (r.has("camera")) {
            cameraGiven = true;
            ObjectReader c = r.child("camera");
            read_camera(c, scene.camera);
        }
        if (r.has("ambient")) {
            ObjectReader a = r.child("ambient");
            a.color("color", scene.lights.ambient.color);
            a.number("strength", scene.lights.ambient.strength, 0.0f, 1000.0f);
        }
        if (r.has("lights")) {
            ObjectReader l = r.child("lights");
            l.array("directional", scene.lights.directional, read_directional);
            l.array("point", scene.lights.point, read_point);
            l.array("spot", scene.lights.spot, read_spot);
        }
        if (r.has("material")) {
            ObjectReader m = r.child("material");
            read_material_override(m, scene.materialOverride);
        }
        if (r.has("stars")) {
            ObjectReader s = r.child("stars");
            read_stars(s, scene.stars);
        }
        if (r.has("settings")) {
            ObjectReader s = r.child("settings");
            read_settings(s, result.settings.emplace());
        }
    }
    const std::string meshFile = scene.meshPath[0] == '/' || baseDir.empty()
                                     ? scene.meshPath
                                     : baseDir + "/" + scene.meshPath;
    LoadedMesh mesh = load_mesh(meshFile, progress);
    result.warnings.insert(result.warnings.end(), mesh.warnings.begin(), mesh.warnings.end());
    scene.mesh = std::make_shared<const Mesh>(std::move(mesh.mesh));
    if (!cameraGiven) frame_mesh(scene, 16.0f / 9.0f);
    return result;
}

LoadedScene load_scene(const std::string& path, LoadProgress* progress) {
    const std::optional<std::uint64_t> size = regular_file_size(path);
    if (!size) throw Error(path + ": scene file not found");
    if (*size > kMaxSceneFileBytes)
        throw Error(path + ": scene file is larger than " + std::to_string(kMaxSceneFileBytes) +
                    " bytes");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open scene file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::size_t slash = path.find_last_of('/');
    return parse_scene(buffer.str(), slash == std::string::npos ? "" : path.substr(0, slash), path,
                       progress);
}

std::string serialize_scene(const Scene& scene, const std::optional<RenderSettings>& settings) {
    json root;
    root["mesh"] = scene.meshPath;
    root["shading"] = to_string(scene.shading);
    root["background"] = vec(scene.background);
    const Camera& c = scene.camera;
    root["camera"] = {{"eye", vec(c.eye)},    {"target", vec(c.target)}, {"up", vec(c.up)},
                      {"fov", c.fovYDegrees}, {"near", c.nearPlane},     {"far", c.farPlane}};
    root["ambient"] = {{"color", vec(scene.lights.ambient.color)},
                       {"strength", scene.lights.ambient.strength}};
    json directional = json::array(), point = json::array(), spot = json::array();
    for (const DirectionalLight& l : scene.lights.directional)
        directional.push_back({{"enabled", l.enabled},
                               {"direction", vec(l.direction)},
                               {"color", vec(l.color)},
                               {"intensity", l.intensity}});
    for (const PointLight& l : scene.lights.point)
        point.push_back({{"enabled", l.enabled},
                         {"position", vec(l.position)},
                         {"color", vec(l.color)},
                         {"intensity", l.intensity},
                         {"radius", l.radius},
                         {"falloff", to_string(l.falloff)},
                         {"pulse",
                          {{"enabled", l.pulse.enabled},
                           {"min_radius", l.pulse.minRadius},
                           {"max_radius", l.pulse.maxRadius},
                           {"period", l.pulse.periodSeconds}}}});
    for (const SpotLight& l : scene.lights.spot)
        spot.push_back({{"enabled", l.enabled},
                        {"position", vec(l.position)},
                        {"direction", vec(l.direction)},
                        {"color", vec(l.color)},
                        {"intensity", l.intensity},
                        {"inner_angle", l.innerAngleDegrees},
                        {"outer_angle", l.outerAngleDegrees},
                        {"range", l.range},
                        {"falloff", to_string(l.falloff)}});
    root["lights"] = {{"directional", directional}, {"point", point}, {"spot", spot}};
    json material = json::object();
    const MaterialOverride& o = scene.materialOverride;
    if (o.baseColor) material["base_color"] = vec(*o.baseColor);
    if (o.specularIntensity) material["specular_intensity"] = *o.specularIntensity;
    if (o.specularPower) material["specular_power"] = *o.specularPower;
    if (o.metallic) material["metallic"] = *o.metallic;
    if (o.roughness) material["roughness"] = *o.roughness;
    if (!material.empty()) root["material"] = material;
    root["stars"] = {
        {"enabled", scene.stars.enabled}, {"count", scene.stars.count}, {"seed", scene.stars.seed}};
    if (settings) root["settings"] = settings_json(*settings);
    return root.dump(2, ' ', false, json::error_handler_t::replace) +
           "\n";  // paths may not be UTF-8
}

void save_scene(const std::string& path, const Scene& scene,
                const std::optional<RenderSettings>& settings) {
    write_file(path, serialize_scene(scene, settings));
}

void copy_scene_settings(const RenderSettings& from, RenderSettings& to) {
    RenderSettings kept = from;
    kept.width = to.width;
    kept.height = to.height;
    kept.threads = to.threads;
    kept.timeSeconds = to.timeSeconds;
    kept.specialisePixelStage = to.specialisePixelStage;
    to = kept;
}

std::string asset_dir() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path installed =
            exe.parent_path().parent_path() / "share" / "raster-surface-stone" / "assets";
        if (std::filesystem::is_regular_file(installed / "stone_circle.json", ec))
            return installed.string();
    }
    return STONE_ASSET_DIR;
}

std::string builtin_scene_path() {
    const std::string path = asset_dir() + "/stone_circle.json";
    struct stat st {};
    if (stat(path.c_str(), &st) != 0)
        throw Error(path +
                    ": the built-in scene is missing (install with cmake --install, or run from a "
                    "complete source tree)");
    return path;
}

}  // namespace stone
