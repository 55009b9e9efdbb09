// glTF 2.0 (.gltf with its buffers and images, .glb) through tinygltf (libtinygltf-dev): the
// default scene's meshes with their node transforms baked in, and the metallic-roughness
// materials mapped onto ours (base colour and metallic-roughness textures included). tinygltf
// parses the JSON and reads the buffers; every accessor is checked against its buffer here before a
// byte is read, images are decoded by our own decode_texture (its texture budget included), and
// files are read through regular_file_size's checks.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "mesh_loading.h"
#include "stone/assets/file_io.h"
#include "stone/assets/image_io.h"
#include "stone/model/color.h"
#include "stone/model/error.h"

namespace stone {

namespace {

constexpr int kMaxNodeDepth = 64;

// Images keep their encoded bytes until a material uses them (our decoder, our budget).
struct ImageBytes {
    std::map<int, std::string> bytes;
};

bool keep_image_bytes(tinygltf::Image*, const int index, std::string*, std::string*, int, int,
                      const unsigned char* data, int size, void* user) {
    static_cast<ImageBytes*>(user)->bytes[index].assign(reinterpret_cast<const char*>(data),
                                                        std::size_t(std::max(size, 0)));
    return true;
}

bool file_exists(const std::string& path, void*) {
    return regular_file_size(path).has_value();
}

// Paths are used as written: no shell-style expansion of "~" or "$VAR".
std::string path_as_is(const std::string& path, void*) {
    return path;
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void*) {
    std::string data;
    try {
        if (!read_text_file(path, data)) {
            *err = path + ": cannot open file";
            return false;
        }
    } catch (const Error& e) {
        *err = e.what();
        return false;
    }
    out->assign(data.begin(), data.end());
    return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    *err = "writing is not supported";
    return false;
}

// The first line of tinygltf's messages (they can run to many lines).
std::string first_line(const std::string& text) {
    std::string line = text.substr(0, text.find('\n'));
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    return line;
}

int component_bytes(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
    }
    return 0;
}

int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
    }
    return 0;
}

// One accessor's elements, checked against its buffer, read as floats (normalised integers
// mapped to 0..1 or -1..1) or as unsigned integers.
class AccessorReader {
  public:
    AccessorReader(const tinygltf::Model& model, int index, const std::string& what,
                   const std::string& path) {
        auto fail = [&](const std::string& problem) {
            throw Error(path + ": " + what + " (accessor " + std::to_string(index) + ") " +
                        problem);
        };
        if (index < 0 || std::size_t(index) >= model.accessors.size()) fail("does not exist");
        const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
        if (a.sparse.isSparse) fail("is sparse, which is not supported");
        type_ = a.componentType;
        normalized_ = a.normalized;
        components_ = component_count(a.type);
        const int size = component_bytes(a.componentType);
        if (components_ == 0 || size == 0) fail("has an unsupported type");
        count_ = a.count;
        if (count_ > kMaxMeshFileBytes) fail("declares more elements than a file can hold");
        if (a.bufferView < 0) {  // all zeros, by the specification
            zeros_ = true;
            return;
        }
        if (std::size_t(a.bufferView) >= model.bufferViews.size()) fail("names no buffer view");
        const tinygltf::BufferView& v = model.bufferViews[std::size_t(a.bufferView)];
        if (v.buffer < 0 || std::size_t(v.buffer) >= model.buffers.size()) fail("names no buffer");
        const std::vector<unsigned char>& buffer = model.buffers[std::size_t(v.buffer)].data;
        const std::size_t element = std::size_t(size) * std::size_t(components_);
        stride_ = v.byteStride ? v.byteStride : element;
        if (stride_ < element || stride_ > 252) fail("has an invalid byte stride");
        if (v.byteOffset > buffer.size() || v.byteLength > buffer.size() - v.byteOffset)
            fail("lies outside its buffer");
        if (a.byteOffset > v.byteLength) fail("starts past the end of its buffer view");
        const std::size_t available = v.byteLength - a.byteOffset;
        if (count_ > 0 && (count_ - 1) * stride_ + element > available)
            fail("reads past the end of its buffer view");
        const std::size_t start = v.byteOffset + a.byteOffset;
        data_ = buffer.data() + start;
    }

    std::size_t count() const { return count_; }
    int components() const { return components_; }
    bool is_float_like() const { return type_ == TINYGLTF_COMPONENT_TYPE_FLOAT || normalized_; }
    bool is_unsigned_integer() const {
        return !normalized_ && (type_ == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                type_ == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                                type_ == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    }

    // Element i's first three components, as real().
    glm::vec3 vec3(std::size_t i) const { return {real(i, 0), real(i, 1), real(i, 2)}; }

    float real(std::size_t i, int c) const {
        if (zeros_) return 0.0f;
        const unsigned char* p = data_ + i * stride_ + std::size_t(c) * component_bytes(type_);
        switch (type_) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: {
                float f;
                std::memcpy(&f, p, 4);
                return f;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                return float(*p) / 255.0f;
            case TINYGLTF_COMPONENT_TYPE_BYTE:
                return std::max(float(std::int8_t(*p)) / 127.0f, -1.0f);
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                std::uint16_t u;
                std::memcpy(&u, p, 2);
                return float(u) / 65535.0f;
            }
            case TINYGLTF_COMPONENT_TYPE_SHORT: {
                std::int16_t s;
                std::memcpy(&s, p, 2);
                return std::max(float(s) / 32767.0f, -1.0f);
            }
        }
        return 0.0f;
    }

    std::uint32_t integer(std::size_t i) const {
        if (zeros_) return 0;
        const unsigned char* p = data_ + i * stride_;
        switch (type_) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                return *p;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                std::uint16_t u;
                std::memcpy(&u, p, 2);
                return u;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
                std::uint32_t u;
                std::memcpy(&u, p, 4);
                return u;
            }
        }
        return 0;
    }

  private:
    const unsigned char* data_ = nullptr;
    std::size_t count_ = 0;
    std::size_t stride_ = 0;
    int type_ = 0;
    int components_ = 0;
    bool normalized_ = false;
    bool zeros_ = false;
};

glm::mat4 local_transform(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) {
        glm::mat4 m;
        for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(node.matrix[std::size_t(i)]);
        return m;  // column-major in both
    }
    glm::mat4 m(1.0f);
    if (node.translation.size() == 3)
        m = glm::translate(m, glm::vec3(float(node.translation[0]), float(node.translation[1]),
                                        float(node.translation[2])));
    if (node.rotation.size() == 4)
        m *= glm::mat4_cast(glm::normalize(
            glm::quat(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]),
                      float(node.rotation[2]))));  // glTF stores x, y, z, w
    if (node.scale.size() == 3)
        m = glm::scale(m,
                       glm::vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2])));
    return m;
}

class GltfBuilder {
  public:
    GltfBuilder(const tinygltf::Model& model, const ImageBytes& images, const std::string& path,
                LoadedMesh& result)
        : model_(model), images_(images), path_(path), result_(result) {}

    void build() {
        read_materials();
        std::vector<int> roots;
        if (!model_.scenes.empty()) {
            const int s =
                model_.defaultScene >= 0 && std::size_t(model_.defaultScene) < model_.scenes.size()
                    ? model_.defaultScene
                    : 0;
            roots = model_.scenes[std::size_t(s)].nodes;
        } else {
            // No scene: every node that is nobody's child.
            std::vector<bool> child(model_.nodes.size(), false);
            for (const tinygltf::Node& n : model_.nodes)
                for (int c : n.children)
                    if (c >= 0 && std::size_t(c) < child.size()) child[std::size_t(c)] = true;
            for (std::size_t i = 0; i < model_.nodes.size(); ++i)
                if (!child[i]) roots.push_back(int(i));
        }
        for (int r : roots) visit(r, glm::mat4(1.0f), 0);
        finish();
    }

  private:
    void warn_once(const std::string& message) {
        if (warned_.insert(message).second) result_.warnings.push_back(path_ + ": " + message);
    }

    std::shared_ptr<const Texture> texture(int index, bool& missing) {
        missing = false;
        if (index < 0 || std::size_t(index) >= model_.textures.size()) {
            missing = true;
            return nullptr;
        }
        const int source = model_.textures[std::size_t(index)].source;
        if (const auto it = textures_.find(source); it != textures_.end()) {
            missing = !it->second.second;
            return it->second.first;
        }
        std::shared_ptr<const Texture> t;
        const std::string name = path_ + " image " + std::to_string(source);
        try {
            const auto bytes = images_.bytes.find(source);
            if (bytes == images_.bytes.end()) throw Error(name + ": not found");
            t = std::make_shared<const Texture>(decode_texture(bytes->second, name));
        } catch (const Error& e) {
            result_.warnings.push_back(std::string(e.what()) + "; using a checker texture");
            static const std::shared_ptr<const Texture> checker =
                std::make_shared<const Texture>(make_checker_texture());
            t = checker;
            missing = true;
        }
        textures_[source] = {t, !missing};
        return t;
    }

    // glTF's metallic-roughness material onto ours. Its base colour factor is linear; ours is a
    // display value. The Blinn-Phong terms (for the other shading models) follow roughness: the
    // power whose lobe matches GGX's at alpha = roughness^2 (2 / alpha^2 - 2), and the specular
    // intensity of a dielectric (0.04) rising to 1 for a metal.
    void read_materials() {
        for (const tinygltf::Material& g : model_.materials) {
            Material m;
            m.name = g.name.empty() ? "material " + std::to_string(result_.mesh.materials.size())
                                    : g.name;
            const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
            if (pbr.baseColorFactor.size() >= 3)
                m.baseColor = linear_to_srgb(glm::clamp(
                    glm::vec3(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                              float(pbr.baseColorFactor[2])),
                    0.0f, 1.0f));
            m.metallic = std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f);
            m.roughness = std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f);
            const float alpha = std::max(m.roughness * m.roughness, 0.01f);
            m.specularPower = std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, 10000.0f);
            m.specularIntensity = 0.04f + 0.96f * m.metallic;
            if (pbr.baseColorTexture.index >= 0) {
                if (pbr.baseColorTexture.texCoord != 0)
                    warn_once("a base colour texture on TEXCOORD_" +
                              std::to_string(pbr.baseColorTexture.texCoord) +
                              " is sampled with TEXCOORD_0");
                m.texturePath = path_ + " texture " + std::to_string(pbr.baseColorTexture.index);
                m.texture = texture(pbr.baseColorTexture.index, m.textureMissing);
            }
            if (pbr.metallicRoughnessTexture.index >= 0) {
                // Data, not colour: a missing one leaves the factors alone (no checker).
                bool missing = false;
                auto t = texture(pbr.metallicRoughnessTexture.index, missing);
                if (!missing) m.metallicRoughnessTexture = std::move(t);
                if (pbr.metallicRoughnessTexture.texCoord != 0)
                    warn_once("a metallic-roughness texture on TEXCOORD_" +
                              std::to_string(pbr.metallicRoughnessTexture.texCoord) +
                              " is sampled with TEXCOORD_0");
            }
            if (g.normalTexture.index >= 0) warn_once("normal maps are not applied");
            if (g.emissiveTexture.index >= 0 ||
                (g.emissiveFactor.size() == 3 &&
                 (g.emissiveFactor[0] > 0 || g.emissiveFactor[1] > 0 || g.emissiveFactor[2] > 0)))
                warn_once("emission is not drawn");
            if (g.alphaMode == "BLEND" || g.alphaMode == "MASK")
                warn_once("transparency (alphaMode " + g.alphaMode + ") is drawn opaque");
            result_.mesh.materials.push_back(m);
        }
    }

    void visit(int index, const glm::mat4& parent, int depth) {
        if (index < 0 || std::size_t(index) >= model_.nodes.size())
            throw Error(path_ + ": node " + std::to_string(index) + " does not exist");
        if (depth > kMaxNodeDepth)
            throw Error(path_ + ": nodes nest deeper than " + std::to_string(kMaxNodeDepth) +
                        " (a cycle?)");
        const tinygltf::Node& node = model_.nodes[std::size_t(index)];
        const glm::mat4 world = parent * local_transform(node);
        if (node.mesh >= 0) {
            if (std::size_t(node.mesh) >= model_.meshes.size())
                throw Error(path_ + ": node " + std::to_string(index) + " names mesh " +
                            std::to_string(node.mesh) + ", which does not exist");
            for (const tinygltf::Primitive& p : model_.meshes[std::size_t(node.mesh)].primitives)
                add_primitive(p, world);
        }
        for (int c : node.children) visit(c, world, depth + 1);
    }

    // The primitive's attribute `name`, when it has one: `components` floats (or normalised
    // integers) an element, and `count` elements where count > 0; else an error saying it must
    // be `expected`.
    std::optional<AccessorReader> attribute(const tinygltf::Primitive& p, const std::string& name,
                                            int components, std::size_t count,
                                            const std::string& expected) const {
        const auto it = p.attributes.find(name);
        if (it == p.attributes.end()) return std::nullopt;
        std::optional<AccessorReader> a(std::in_place, model_, it->second, name, path_);
        if (a->components() != components || !a->is_float_like() ||
            (count > 0 && a->count() != count))
            throw Error(path_ + ": " + name + " must be " + expected);
        return a;
    }

    // A POINTS primitive's points, in world space, for a file of points only (a point cloud).
    void add_points(const tinygltf::Primitive& p, const glm::mat4& world) {
        const std::optional<AccessorReader> pos = attribute(p, "POSITION", 3, 0, "a float VEC3");
        if (!pos) {
            ++skippedPrimitives_;
            return;
        }
        const std::optional<AccessorReader> nor =
            attribute(p, "NORMAL", 3, pos->count(), "a float VEC3 per position");
        if (pointPositions_.size() + pos->count() > kMaxMeshTriangles / 2)
            throw Error(path_ + ": more than " + std::to_string(kMaxMeshTriangles / 2) +
                        " points in the scene");
        const glm::mat3 normalFromObject = glm::transpose(glm::inverse(glm::mat3(world)));
        for (std::size_t i = 0; i < pos->count(); ++i) {
            pointPositions_.push_back(glm::vec3(world * glm::vec4(pos->vec3(i), 1.0f)));
            if (nor) pointNormals_.push_back(normalFromObject * nor->vec3(i));
        }
        allPointNormals_ &= nor.has_value();
        if (!pointMaterial_ && p.material >= 0 && std::size_t(p.material) < model_.materials.size())
            pointMaterial_ = std::uint32_t(p.material);
    }

    void add_primitive(const tinygltf::Primitive& p, const glm::mat4& world) {
        if (p.mode == TINYGLTF_MODE_POINTS) {
            ++pointPrimitiveCount_;
            add_points(p, world);
            return;
        }
        if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            p.mode != TINYGLTF_MODE_TRIANGLE_FAN && p.mode != -1) {
            ++skippedPrimitives_;
            return;
        }
        const std::optional<AccessorReader> position =
            attribute(p, "POSITION", 3, 0, "a float VEC3");
        if (!position) {
            ++skippedPrimitives_;
            return;
        }
        const AccessorReader& pos = *position;
        const std::optional<AccessorReader> nor =
            attribute(p, "NORMAL", 3, pos.count(), "a float VEC3 per position");
        const std::optional<AccessorReader> uv =
            attribute(p, "TEXCOORD_0", 2, pos.count(), "a float or normalised VEC2 per position");
        // The primitive's corners, as indices into its own vertices.
        std::vector<std::uint32_t> corners;
        if (p.indices >= 0) {
            const AccessorReader idx(model_, p.indices, "indices", path_);
            if (idx.components() != 1 || !idx.is_unsigned_integer())
                throw Error(path_ + ": indices must be unsigned integer scalars");
            corners.resize(idx.count());
            for (std::size_t i = 0; i < idx.count(); ++i) corners[i] = idx.integer(i);
        } else {
            corners.resize(pos.count());
            for (std::size_t i = 0; i < pos.count(); ++i) corners[i] = std::uint32_t(i);
        }
        std::vector<std::uint32_t> triangles;
        if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (std::size_t i = 2; i < corners.size(); ++i) {
                const bool odd = i % 2;  // every other triangle of a strip is wound the other way
                triangles.insert(triangles.end(),
                                 {corners[i - 2 + odd], corners[i - 1 - odd], corners[i]});
            }
        } else if (p.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
            for (std::size_t i = 2; i < corners.size(); ++i)
                triangles.insert(triangles.end(), {corners[0], corners[i - 1], corners[i]});
        } else {
            triangles.assign(corners.begin(), corners.end() - corners.size() % 3);
        }
        if (result_.mesh.indices.size() / 3 + triangles.size() / 3 > kMaxMeshTriangles)
            throw Error(path_ + ": more than " + std::to_string(kMaxMeshTriangles) +
                        " triangles in the scene");

        const glm::mat3 normalFromObject = glm::transpose(glm::inverse(glm::mat3(world)));
        const bool mirrored = glm::determinant(glm::mat3(world)) < 0.0f;
        const std::uint32_t base = std::uint32_t(result_.mesh.positions.size());
        for (std::size_t i = 0; i < pos.count(); ++i) {
            result_.mesh.positions.push_back(glm::vec3(world * glm::vec4(pos.vec3(i), 1.0f)));
            if (nor) normals_.push_back(normalFromObject * nor->vec3(i));
            // glTF's v runs down the image; ours (OBJ's) up.
            uvs_.push_back(uv ? glm::vec2(uv->real(i, 0), 1.0f - uv->real(i, 1)) : glm::vec2(0));
        }
        allNormals_ &= nor.has_value();
        anyUvs_ |= uv.has_value();
        const std::uint32_t material =
            p.material >= 0 && std::size_t(p.material) < model_.materials.size()
                ? std::uint32_t(p.material)
                : default_material();
        const std::uint32_t first = std::uint32_t(result_.mesh.indices.size() / 3);
        std::size_t kept = 0;
        for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
            std::uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
            if (a >= pos.count() || b >= pos.count() || c >= pos.count()) {
                ++outOfRange_;
                continue;
            }
            if (mirrored) std::swap(b, c);
            result_.mesh.indices.insert(result_.mesh.indices.end(), {base + a, base + b, base + c});
            ++kept;
        }
        if (kept > 0) result_.mesh.groups.push_back({first, std::uint32_t(kept), material});
    }

    std::uint32_t default_material() {
        if (!defaultMaterial_) {
            defaultMaterial_ = std::uint32_t(result_.mesh.materials.size());
            Material m;  // glTF's default: white, fully metallic and rough
            m.metallic = 1.0f;
            m.roughness = 1.0f;
            result_.mesh.materials.push_back(m);
        }
        return *defaultMaterial_;
    }

    void finish() {
        Mesh& mesh = result_.mesh;
        if (mesh.indices.empty() && !pointPositions_.empty()) {
            // Points only: a point cloud, in the first point primitive's material.
            const std::vector<Material> materials = std::move(mesh.materials);
            mesh = Mesh{};
            if (pointMaterial_) mesh.materials.push_back(materials[*pointMaterial_]);
            build_point_cloud(pointPositions_,
                              allPointNormals_ ? pointNormals_ : std::vector<glm::vec3>{}, path_,
                              result_);
            return;
        }
        skippedPrimitives_ += pointPrimitiveCount_;
        if (skippedPrimitives_ > 0)
            result_.warnings.push_back(path_ + ": " + std::to_string(skippedPrimitives_) +
                                       " primitives that are not triangles (lines, or points "
                                       "beside triangles) or have no positions skipped");
        if (outOfRange_ > 0)
            result_.warnings.push_back(path_ + ": " + std::to_string(outOfRange_) +
                                       " triangles with out-of-range indices dropped");
        if (mesh.indices.empty())
            throw Error(path_ + ": no drawable faces (the scene holds no triangles)");
        if (mesh.materials.empty()) default_material();
        mesh.uvs = std::move(uvs_);
        mesh.uvsFromFile = anyUvs_;
        bool finite = true;
        for (const glm::vec3& p : mesh.positions)
            finite &= std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        for (const glm::vec2& t : mesh.uvs) finite &= std::isfinite(t.x) && std::isfinite(t.y);
        if (!finite) throw Error(path_ + ": positions or texture coordinates are not finite");
        if (allNormals_) {
            mesh.normals.resize(normals_.size());
            bool usable = true;
            for (std::size_t i = 0; i < normals_.size(); ++i) {
                const float len = glm::length(normals_[i]);
                usable &= std::isfinite(len) && len > 1e-20f;
                mesh.normals[i] = usable ? normals_[i] / len : glm::vec3(0, 1, 0);
            }
            mesh.normalsFromFile = usable;
            if (!usable) {
                result_.warnings.push_back(path_ + ": normals of zero length; computed instead");
                compute_normals(mesh);
            }
        } else {
            compute_normals(mesh);
        }
    }

    const tinygltf::Model& model_;
    const ImageBytes& images_;
    const std::string& path_;
    LoadedMesh& result_;
    std::vector<glm::vec3> normals_;
    std::vector<glm::vec2> uvs_;
    bool allNormals_ = true;
    bool anyUvs_ = false;
    std::size_t skippedPrimitives_ = 0;
    std::size_t outOfRange_ = 0;
    std::optional<std::uint32_t> defaultMaterial_;
    std::vector<glm::vec3> pointPositions_, pointNormals_;
    bool allPointNormals_ = true;
    std::size_t pointPrimitiveCount_ = 0;
    std::optional<std::uint32_t> pointMaterial_;
    std::map<int, std::pair<std::shared_ptr<const Texture>, bool>> textures_;
    std::set<std::string> warned_;
};

}  // namespace

LoadedMesh load_gltf(const std::string& path, const std::string& data, bool binary) {
    tinygltf::TinyGLTF loader;
    ImageBytes images;
    loader.SetImageLoader(keep_image_bytes, &images);
    loader.SetFsCallbacks({file_exists, path_as_is, read_whole_file, refuse_write, nullptr});
    const std::size_t slash = path.find_last_of('/');
    const std::string baseDir = slash == std::string::npos ? "." : path.substr(0, slash);
    tinygltf::Model model;
    std::string err, warn;
    if (data.size() > std::numeric_limits<unsigned int>::max())
        throw Error(path + ": file is too large for the glTF reader");
    const bool ok =
        binary ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                             reinterpret_cast<const unsigned char*>(data.data()),
                                             unsigned(data.size()), baseDir)
               : loader.LoadASCIIFromString(&model, &err, &warn, data.data(), unsigned(data.size()),
                                            baseDir);
    if (!ok)
        throw Error(path + ": not a readable glTF file (" +
                    (err.empty() ? std::string("unknown error") : first_line(err)) + ")");
    LoadedMesh result;
    if (!warn.empty()) result.warnings.push_back(path + ": " + first_line(warn));
    GltfBuilder(model, images, path, result).build();
    validate_mesh(result.mesh);
    return result;
}

}  // namespace stone
