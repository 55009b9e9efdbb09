// The GPU view: the mesh and its textures uploaded once (again when the mesh changes), one draw
// per material group in the mesh's order, into a framebuffer of the frame's size read back as
// 8-bit RGBA.
#include "gl_renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <cstdio>
#include <cstring>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>
#include <map>
#include <string>
#include <vector>

#include "gl_shaders.h"
#include "stone/model/color.h"
#include "stone/model/error.h"
#include "stone/pipeline/shading.h"
#include "stone/pipeline/star_field.h"

namespace stone::gl {

namespace {

GLuint compile(GLenum stage, const std::string& source) {
    const GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        glDeleteShader(shader);
        throw Error(std::string("GPU view: a shader does not compile: ") + log);
    }
    return shader;
}

// A program of the given stages (geometry optional), each source prefixed with `header`.
GLuint link(const std::string& header, const char* vertex, const char* geometry,
            const char* fragment) {
    const GLuint program = glCreateProgram();
    std::vector<GLuint> shaders{compile(GL_VERTEX_SHADER, header + vertex),
                                compile(GL_FRAGMENT_SHADER, header + fragment)};
    if (geometry) shaders.push_back(compile(GL_GEOMETRY_SHADER, header + geometry));
    for (GLuint s : shaders) glAttachShader(program, s);
    glLinkProgram(program);
    for (GLuint s : shaders) glDeleteShader(s);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetProgramInfoLog(program, sizeof log, nullptr, log);
        glDeleteProgram(program);
        throw Error(std::string("GPU view: a shader program does not link: ") + log);
    }
    return program;
}

// Uniform setters by name (the programs are small and set once a frame).
struct Uniforms {
    GLuint program;
    GLint at(const char* name) const { return glGetUniformLocation(program, name); }
    void set(const char* name, int v) const { glUniform1i(at(name), v); }
    void set(const char* name, float v) const { glUniform1f(at(name), v); }
    void set(const char* name, glm::vec3 v) const { glUniform3fv(at(name), 1, glm::value_ptr(v)); }
    void set(const char* name, const glm::mat4& m) const {
        glUniformMatrix4fv(at(name), 1, GL_FALSE, glm::value_ptr(m));
    }
    void set(const char* name, const glm::mat3& m) const {
        glUniformMatrix3fv(at(name), 1, GL_FALSE, glm::value_ptr(m));
    }
    // Element i of the uniform array `name`.
    template <typename T>
    void set_at(const std::string& name, std::size_t i, T v) const {
        set((name + "[" + std::to_string(i) + "]").c_str(), v);
    }
};

int falloff_code(Falloff f) {
    return f == Falloff::Linear ? 0 : f == Falloff::Quadratic ? 1 : 2;
}

void set_lights(const Uniforms& u, const FrameLights& lights, glm::vec3 camera) {
    u.set("uDirectionalCount", int(lights.directional.size()));
    for (std::size_t i = 0; i < lights.directional.size(); ++i) {
        u.set_at("uDirectionalTravel", i, lights.directional[i].direction);
        u.set_at("uDirectionalRadiance", i, lights.directional[i].radiance);
    }
    u.set("uPointCount", int(lights.point.size()));
    for (std::size_t i = 0; i < lights.point.size(); ++i) {
        const FramePoint& l = lights.point[i];
        u.set_at("uPointPosition", i, l.position);
        u.set_at("uPointRadiance", i, l.radiance);
        u.set_at("uPointRadius", i, l.radius);
        u.set_at("uPointFalloff", i, falloff_code(l.falloff));
    }
    u.set("uSpotCount", int(lights.spot.size()));
    for (std::size_t i = 0; i < lights.spot.size(); ++i) {
        const FrameSpot& l = lights.spot[i];
        u.set_at("uSpotPosition", i, l.position);
        u.set_at("uSpotDirection", i, l.direction);
        u.set_at("uSpotRadiance", i, l.radiance);
        u.set_at("uSpotCosInner", i, l.cosInner);
        u.set_at("uSpotCosOuter", i, l.cosOuter);
        u.set_at("uSpotRange", i, l.range);
        u.set_at("uSpotFalloff", i, falloff_code(l.falloff));
    }
    u.set("uAmbient", lights.ambient);
    u.set("uCamera", camera);
}

GLint min_filter(TextureFilter f) {
    return f == TextureFilter::Nearest    ? GL_NEAREST
           : f == TextureFilter::Bilinear ? GL_LINEAR
                                          : GL_LINEAR_MIPMAP_LINEAR;
}

}  // namespace

struct Renderer::Impl {
    // Programs by (flat, affine): the interpolation qualifier and the geometry stage are fixed
    // when a program is built.
    std::map<std::pair<bool, bool>, GLuint> programs;
    GLuint starProgram = 0;

    std::weak_ptr<const Mesh> meshOf;  // the mesh in the buffers
    GLuint vertexArray = 0, vertexBuffer = 0, indexBuffer = 0;
    // The mesh's textures by (texture, sRGB-decoded): the physically based model's base colour
    // is decoded by the GPU before filtering, as the CPU decodes texels before it blends them.
    std::map<std::pair<const Texture*, bool>, GLuint> textures;
    GLuint sampler = 0;

    StarField starsOf;
    GLuint starArray = 0, starBuffer = 0;
    GLsizei starCount = 0;

    int width = 0, height = 0;
    GLuint framebuffer = 0, colorBuffer = 0, depthBuffer = 0;

    GLuint program(bool flat, bool affine);
    void upload_mesh(const std::shared_ptr<const Mesh>& mesh);
    GLuint texture(const Texture& t, bool srgb);
    void upload_stars(const StarField& stars);
    void size_framebuffer(int w, int h);
    void release_mesh();

    // The steps of a frame, in order.
    void clear(const Scene& scene, const RenderSettings& settings);
    void draw_stars(const StarField& field, const glm::mat4& clipFromWorld);
    void draw_mesh(const Scene& scene, const RenderSettings& settings, const FrameLights& lights,
                   const glm::mat4& clipFromWorld);
    Image8 read_back(int w, int h);
};

GLuint Renderer::Impl::program(bool flat, bool affine) {
    GLuint& p = programs[{flat, affine}];
    if (!p) {
        std::string header = "#version 330 core\n";
        header += affine ? "#define INTERP noperspective\n" : "#define INTERP smooth\n";
        if (flat) header += "#define FLAT\n";
        header += kLightingGlsl;
        p = link(header, kVertexGlsl, flat ? kFlatGeometryGlsl : nullptr, kFragmentGlsl);
    }
    return p;
}

void Renderer::Impl::release_mesh() {
    for (const auto& [key, id] : textures) glDeleteTextures(1, &id);
    textures.clear();
    glDeleteBuffers(1, &vertexBuffer);
    glDeleteBuffers(1, &indexBuffer);
    glDeleteVertexArrays(1, &vertexArray);
    vertexArray = vertexBuffer = indexBuffer = 0;
    meshOf.reset();
}

void Renderer::Impl::upload_mesh(const std::shared_ptr<const Mesh>& mesh) {
    if (meshOf.lock() == mesh && vertexArray) return;
    release_mesh();
    std::vector<float> interleaved;
    interleaved.reserve(mesh->positions.size() * 8);
    for (std::size_t i = 0; i < mesh->positions.size(); ++i) {
        const glm::vec3 p = mesh->positions[i], n = mesh->normals[i];
        const glm::vec2 uv = mesh->uvs[i];
        interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
    }
    glGenVertexArrays(1, &vertexArray);
    glBindVertexArray(vertexArray);
    glGenBuffers(1, &vertexBuffer);
    glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)),
                 interleaved.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &indexBuffer);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indexBuffer);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh->indices.size() * sizeof(std::uint32_t)),
                 mesh->indices.data(), GL_STATIC_DRAW);
    const GLsizei stride = 8 * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(6 * sizeof(float)));
    glBindVertexArray(0);
    meshOf = mesh;
}

GLuint Renderer::Impl::texture(const Texture& t, bool srgb) {
    GLuint& id = textures[{&t, srgb}];
    if (id) return id;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    const GLint format = srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
    // Texels are 0x00BBGGRR, so their bytes are R, G, B, 0; row 0 (the image's top) first. The
    // mip levels are the CPU's own, so trilinear blends the same texels.
    glTexImage2D(GL_TEXTURE_2D, 0, format, t.width, t.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 t.texels.data());
    for (std::size_t level = 0; level < t.mips.size(); ++level)
        glTexImage2D(GL_TEXTURE_2D, GLint(level + 1), format, t.mips[level].width,
                     t.mips[level].height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     t.mips[level].texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(t.mips.size()));
    return id;
}

void Renderer::Impl::upload_stars(const StarField& stars) {
    if (starArray && stars == starsOf) return;
    std::vector<float> data;
    for (const Star& s : generate_stars(stars))
        data.insert(data.end(),
                    {s.direction.x, s.direction.y, s.direction.z, s.color.x, s.color.y, s.color.z});
    if (!starArray) {
        glGenVertexArrays(1, &starArray);
        glGenBuffers(1, &starBuffer);
    }
    glBindVertexArray(starArray);
    glBindBuffer(GL_ARRAY_BUFFER, starBuffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glBindVertexArray(0);
    starCount = GLsizei(data.size() / 6);
    starsOf = stars;
}

void Renderer::Impl::size_framebuffer(int w, int h) {
    if (framebuffer && w == width && h == height) return;
    if (!framebuffer) {
        glGenFramebuffers(1, &framebuffer);
        glGenRenderbuffers(1, &colorBuffer);
        glGenRenderbuffers(1, &depthBuffer);
    }
    glBindRenderbuffer(GL_RENDERBUFFER, colorBuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, depthBuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colorBuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthBuffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("GPU view: no " + std::to_string(w) + "x" + std::to_string(h) +
                    " framebuffer on this OpenGL");
    width = w;
    height = h;
}

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
    impl_->program(false, false);  // a broken shader fails here, not mid-frame
    impl_->starProgram = link("#version 330 core\n", kStarVertexGlsl, nullptr, kStarFragmentGlsl);
    glGenSamplers(1, &impl_->sampler);
}

Renderer::~Renderer() {
    Impl& s = *impl_;
    s.release_mesh();
    for (const auto& [key, id] : s.programs) glDeleteProgram(id);
    glDeleteProgram(s.starProgram);
    glDeleteSamplers(1, &s.sampler);
    glDeleteBuffers(1, &s.starBuffer);
    glDeleteVertexArrays(1, &s.starArray);
    glDeleteRenderbuffers(1, &s.colorBuffer);
    glDeleteRenderbuffers(1, &s.depthBuffer);
    glDeleteFramebuffers(1, &s.framebuffer);
}

namespace {

// Throws stone::Error for what the GPU view does not draw.
void check_drawable(const Scene& scene, const RenderSettings& settings, const FrameLights& lights) {
    GLint largest = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &largest);
    if (settings.width < 1 || settings.height < 1 || settings.width > largest ||
        settings.height > largest)
        throw Error("the GPU view draws 1x1 to " + std::to_string(largest) + "x" +
                    std::to_string(largest) + " (got " + std::to_string(settings.width) + "x" +
                    std::to_string(settings.height) + ")");
    if (!scene.mesh) throw Error("scene has no mesh");
    if (!scene.mesh->points.empty())
        throw Error("the GPU view draws triangle meshes; this mesh is a point cloud");
    const auto tooMany = [](std::size_t n) { return n > std::size_t(Renderer::kMostLights); };
    if (tooMany(lights.directional.size()) || tooMany(lights.point.size()) ||
        tooMany(lights.spot.size()))
        throw Error("the GPU view draws at most " + std::to_string(Renderer::kMostLights) +
                    " lights of each kind");
}

}  // namespace

void Renderer::Impl::clear(const Scene& scene, const RenderSettings& settings) {
    size_framebuffer(settings.width, settings.height);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glViewport(0, 0, settings.width, settings.height);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    // The background as the resolve writes it: a display value (the physically based model's
    // linear background encodes back to it).
    glClearColor(scene.background.x, scene.background.y, scene.background.z, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Renderer::Impl::draw_stars(const StarField& field, const glm::mat4& clipFromWorld) {
    upload_stars(field);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    if (starCount == 0) return;
    glUseProgram(starProgram);
    Uniforms{starProgram}.set("uClipFromWorld", clipFromWorld);
    glBindVertexArray(starArray);
    glDrawArrays(GL_POINTS, 0, starCount);
}

void Renderer::Impl::draw_mesh(const Scene& scene, const RenderSettings& settings,
                               const FrameLights& lights, const glm::mat4& clipFromWorld) {
    const bool pbr = scene.shading == ShadingModel::Pbr;
    upload_mesh(scene.mesh);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    if (settings.backfaceCulling) {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        glFrontFace(GL_CCW);
    }
    const GLuint id = program(scene.shading == ShadingModel::Flat, !settings.perspectiveCorrect);
    glUseProgram(id);
    const Uniforms u{id};
    u.set("uClipFromWorld", clipFromWorld);
    u.set("uWorldFromObject", scene.worldFromObject);
    u.set("uWorldNormalFromObject",
          glm::mat3(glm::transpose(glm::inverse(glm::mat3(scene.worldFromObject)))));
    u.set("uModel", int(scene.shading == ShadingModel::Flat      ? 0
                        : scene.shading == ShadingModel::Gouraud ? 1
                        : scene.shading == ShadingModel::Phong   ? 2
                                                                 : 3));
    u.set("uFastMath", settings.fastMath ? 1 : 0);
    set_lights(u, lights, scene.camera.eye);
    u.set("uTexture", 0);
    u.set("uMetallicRoughness", 1);
    const GLint wrap = settings.wrap == TextureWrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glSamplerParameteri(sampler, GL_TEXTURE_WRAP_S, wrap);
    glSamplerParameteri(sampler, GL_TEXTURE_WRAP_T, wrap);
    glSamplerParameteri(sampler, GL_TEXTURE_MIN_FILTER, min_filter(settings.filter));
    glSamplerParameteri(sampler, GL_TEXTURE_MAG_FILTER,
                        settings.filter == TextureFilter::Nearest ? GL_NEAREST : GL_LINEAR);
    glBindSampler(0, sampler);
    glBindSampler(1, sampler);

    glBindVertexArray(vertexArray);
    for (const MaterialGroup& group : scene.mesh->groups) {
        const Material m =
            apply_override(scene.mesh->materials[group.material], scene.materialOverride);
        u.set("uBaseColor", pbr ? srgb_to_linear(m.baseColor) : m.baseColor);
        u.set("uSpecularIntensity", m.specularIntensity);
        u.set("uSpecularPower", m.specularPower);
        u.set("uMetallic", m.metallic);
        u.set("uRoughness", m.roughness);
        const Texture* color = settings.textures ? m.texture.get() : nullptr;
        const Texture* data = pbr && settings.textures ? m.metallicRoughnessTexture.get() : nullptr;
        u.set("uTextured", color && color->width > 0 ? 1 : 0);
        u.set("uHasMetallicRoughness", data && data->width > 0 ? 1 : 0);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, color && color->width > 0 ? texture(*color, pbr) : 0);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D, data && data->width > 0 ? texture(*data, false) : 0);
        glDrawElements(GL_TRIANGLES, GLsizei(group.triangleCount * 3), GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(std::size_t(group.firstTriangle) * 3 *
                                                     sizeof(std::uint32_t)));
    }
    glBindVertexArray(0);
    glActiveTexture(GL_TEXTURE0);
}

Image8 Renderer::Impl::read_back(int w, int h) {
    // Bottom row first, into rows from the top.
    Image8 image{w, h, std::vector<std::uint8_t>(4 * std::size_t(w) * std::size_t(h))};
    std::vector<std::uint8_t> rows(image.rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    const std::size_t rowBytes = 4 * std::size_t(w);
    for (int y = 0; y < h; ++y)
        std::memcpy(&image.rgba[std::size_t(y) * rowBytes],
                    &rows[std::size_t(h - 1 - y) * rowBytes], rowBytes);
    // Leave the state as a caller drawing its own window (the lab's ImGui) expects it.
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindSampler(0, 0);
    glBindSampler(1, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glUseProgram(0);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
        char hex[16];
        std::snprintf(hex, sizeof hex, "%04X", error);
        throw Error(std::string("GPU view: OpenGL error 0x") + hex);
    }
    return image;
}

Image8 Renderer::render(const Scene& scene, const RenderSettings& settings) {
    Impl& s = *impl_;
    const FrameLights lights = resolve_lights(scene.lights, settings.timeSeconds);
    check_drawable(scene, settings, lights);
    const float aspect = float(settings.width) / float(settings.height);
    const glm::mat4 clipFromWorld =
        clip_from_view(scene.camera, aspect) * view_from_world(scene.camera);
    s.clear(scene, settings);
    // Stars first, where nothing is yet; the scene then covers them where it lies.
    s.draw_stars(scene.stars, clipFromWorld);
    s.draw_mesh(scene, settings, lights, clipFromWorld);
    return s.read_back(settings.width, settings.height);
}

std::string renderer_name() {
    const auto text = [](GLenum name) {
        const GLubyte* s = glGetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("unknown");
    };
    return text(GL_RENDERER) + ", " + text(GL_VERSION);
}

}  // namespace stone::gl
