// The reference renderer (see reference_render.h): a scalar double-precision pipeline that shares
// only the coverage rule with the fast one.
#include "stone/measure/reference_render.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "pipeline/pipeline.h"
#include "pipeline/point_sprites.h"
#include "stone/model/color.h"
#include "stone/model/error.h"

namespace stone {

namespace {

using glm::dvec2;
using glm::dvec3;
using glm::dvec4;

constexpr double kPiD = 3.14159265358979323846;

double sat(double x) {
    return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0;
}

dvec3 unit_or(dvec3 v, dvec3 fallback) {
    const double len = glm::length(v);
    return len > 1e-300 && std::isfinite(len) ? v / len : fallback;
}

// ---- Lighting in double, the formulas of shading.h --------------------------------------------

double attenuation(double d, double radius, Falloff falloff) {
    if (!(radius > 0.0) || !std::isfinite(radius)) return 0.0;
    const double x = sat(d / radius);
    switch (falloff) {
        case Falloff::Linear:
            return 1.0 - x;
        case Falloff::Quadratic:
            return (1.0 - x) * (1.0 - x);
        case Falloff::InverseSquare: {
            const double window = sat(1.0 - x * x * x * x);
            const double dc = std::max(d, 0.01);
            return window * window / (dc * dc);
        }
    }
    return 0.0;
}

struct Incident {
    dvec3 travel;  // unit, the way the light travels
    double weight;
    dvec3 radiance;
};

template <typename F>
void for_each_light(const FrameLights& lights, dvec3 p, F&& f) {
    for (const FrameDirectional& l : lights.directional)
        f(Incident{dvec3(l.direction), 1.0, dvec3(l.radiance)});
    for (const FramePoint& l : lights.point) {
        const dvec3 d = p - dvec3(l.position);
        f(Incident{unit_or(d, {0, -1, 0}), attenuation(glm::length(d), l.radius, l.falloff),
                   dvec3(l.radiance)});
    }
    for (const FrameSpot& l : lights.spot) {
        const dvec3 d = p - dvec3(l.position);
        const dvec3 travel = unit_or(d, dvec3(l.direction));
        const double ratio = sat(glm::dot(travel, dvec3(l.direction)));
        const double edge = double(l.cosInner) - double(l.cosOuter);
        const double cone = !(edge > 1e-6) ? (ratio >= l.cosOuter ? 1.0 : 0.0)
                                           : 1.0 - sat((double(l.cosInner) - ratio) / edge);
        f(Incident{travel, attenuation(glm::length(d), l.range, l.falloff) * cone,
                   dvec3(l.radiance)});
    }
}

struct Surface {
    dvec3 position, normal, base;
    double metallic, roughness;  // the material's, times its metallic-roughness texture
    const FrameMaterial* m;
};

// Blinn-Phong: saturate(ambient + sum diffuse) * base + sum specular (display values).
dvec3 blinn_phong(const FrameLights& lights, const Surface& s, dvec3 camera) {
    const dvec3 v = unit_or(camera - s.position, s.normal);
    dvec3 diffuse(lights.ambient), specular(0.0);
    for_each_light(lights, s.position, [&](const Incident& in) {
        const double ratio = sat(-glm::dot(in.travel, s.normal));
        if (!(ratio > 0.0) || !(in.weight > 0.0)) return;
        diffuse += in.radiance * (in.weight * ratio);
        if (!(s.m->specularIntensity > 0.0f)) return;
        const dvec3 h = unit_or(v - in.travel, s.normal);
        const double power = std::min(double(s.m->specularPower), 1e30);
        const double highlight = power > 0.0 ? std::pow(sat(glm::dot(s.normal, h)), power) : 1.0;
        specular += in.radiance * (in.weight * s.m->specularIntensity * highlight);
    });
    diffuse = {sat(diffuse.x), sat(diffuse.y), sat(diffuse.z)};
    return diffuse * s.base + specular;
}

// Cook-Torrance, linear light (shade_pbr's terms in double).
dvec3 cook_torrance(const FrameLights& lights, const Surface& s, dvec3 camera) {
    const dvec3 v = unit_or(camera - s.position, s.normal);
    const double metallic = sat(s.metallic);
    const double roughness = sat(s.roughness);
    const double alpha = roughness * roughness;
    const dvec3 diffuseColor = s.base * (1.0 - metallic);
    const dvec3 f0 = dvec3(0.04) * (1.0 - metallic) + s.base * metallic;
    const double NoV = glm::dot(s.normal, v);
    dvec3 color = dvec3(lights.ambient) * (diffuseColor + f0);
    for_each_light(lights, s.position, [&](const Incident& in) {
        const dvec3 h = unit_or(v - in.travel, s.normal);
        const double NoL = sat(-glm::dot(s.normal, in.travel));
        if (!(NoL > 0.0) || !(in.weight > 0.0)) return;
        const double NoH = sat(glm::dot(s.normal, h));
        const double VoH = sat(glm::dot(v, h));
        const double a = std::max(alpha, 0.002), a2 = a * a;
        const double f = (NoH * a2 - NoH) * NoH + 1.0;
        const double D = a2 / (kPiD * f * f);
        const double nv = std::max(sat(NoV), 1e-4), nl = std::max(NoL, 1e-4);
        const double al2 = alpha * alpha;
        const double V = 0.5 / (nl * std::sqrt(nv * nv * (1.0 - al2) + al2) +
                                nv * std::sqrt(nl * nl * (1.0 - al2) + al2));
        const dvec3 F = f0 + (dvec3(1.0) - f0) * std::pow(1.0 - VoH, 5.0);
        color += (diffuseColor / kPiD + D * V * F) * (kPiD * NoL * in.weight) * in.radiance;
    });
    return color;
}

// ---- Texture reconstruction in double ---------------------------------------------------------

int wrap_index(long long i, int size, TextureWrap wrap) {
    if (wrap == TextureWrap::Clamp) return int(std::clamp<long long>(i, 0, size - 1));
    const long long m = i % size;
    return int(m < 0 ? m + size : m);
}

dvec3 bilinear(const Texture& t, dvec2 uv, TextureWrap wrap, bool linear) {
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return dvec3(texel(t, 0, linear));
    const auto reduce = [&](double x) {
        return wrap == TextureWrap::Clamp ? sat(x) : x - std::floor(x);
    };
    const double x = reduce(uv.x) * t.width - 0.5;
    const double y = (1.0 - reduce(uv.y)) * t.height - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    const long long x0 = (long long)fx, y0 = (long long)fy;
    const auto at = [&](long long ix, long long iy) {
        const std::size_t i = std::size_t(wrap_index(iy, t.height, wrap)) * t.width +
                              std::size_t(wrap_index(ix, t.width, wrap));
        return dvec3(texel(t, i, linear));
    };
    return (at(x0, y0) * (1 - ax) + at(x0 + 1, y0) * ax) * (1 - ay) +
           (at(x0, y0 + 1) * (1 - ax) + at(x0 + 1, y0 + 1) * ax) * ay;
}

// ---- Geometry -----------------------------------------------------------------------------------

struct RefVertex {
    dvec4 clip;
    dvec3 world, normal;
    dvec2 uv;
};

RefVertex lerp(const RefVertex& a, const RefVertex& b, double t) {
    return {a.clip + (b.clip - a.clip) * t, a.world + (b.world - a.world) * t,
            a.normal + (b.normal - a.normal) * t, a.uv + (b.uv - a.uv) * t};
}

// Near (w = near), far (z = w), guard band x and y, as primitive setup clips.
int clip_polygon(RefVertex* poly, int count, const ClipPlanes& planes) {
    RefVertex buffer[2][12];
    RefVertex* in = poly;
    for (int p = 0; p < 6 && count > 0; ++p) {
        RefVertex* out = buffer[p % 2];
        int n = 0;
        for (int i = 0; i < count; ++i) {
            const RefVertex& a = in[i];
            const RefVertex& b = in[(i + 1) % count];
            const double da = planes.distance(p, a.clip), db = planes.distance(p, b.clip);
            if (da >= 0.0) out[n++] = a;
            if ((da >= 0.0) != (db >= 0.0)) out[n++] = lerp(a, b, da / (da - db));
        }
        in = out;
        count = n;
    }
    for (int i = 0; i < count; ++i) poly[i] = in[i];
    return count;
}

struct Corner {
    std::int64_t x, y;  // 16.8 fixed point
    double z, invW;
    const RefVertex* v;
};

std::int64_t edge(const Corner& a, const Corner& b, std::int64_t px, std::int64_t py) {
    return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

bool top_left(const Corner& a, const Corner& b) {
    const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
    return (dy == 0 && dx > 0) || dy < 0;
}

struct Target {
    int width, height;
    std::vector<double> depth;
    std::vector<dvec3> color;
};

// One sample at each pixel centre into `target`.
void draw(const Scene& scene, const RenderSettings& settings, const FrameUniforms& u,
          const std::vector<RefVertex>& vertices, const std::vector<std::uint32_t>& triMaterial,
          dvec3 background, Target& target) {
    constexpr std::int64_t centre = kSubpixelOne / 2;
    const Mesh& mesh = *scene.mesh;
    const int W = settings.width, H = settings.height;
    std::fill(target.depth.begin(), target.depth.end(), 1.0);
    std::fill(target.color.begin(), target.color.end(), background);
    const ClipPlanes planes{scene.camera.nearPlane, (W * 0.5 + kGuardBandPixels) / (W * 0.5),
                            (H * 0.5 + kGuardBandPixels) / (H * 0.5)};
    const bool pbr = scene.shading == ShadingModel::Pbr;
    const dvec3 camera(scene.camera.eye);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        RefVertex poly[12];
        bool finite = true;
        for (int i = 0; i < 3; ++i) {
            poly[i] = vertices[mesh.indices[3 * t + i]];
            for (int k = 0; k < 4; ++k) finite = finite && std::isfinite(poly[i].clip[k]);
        }
        if (!finite) continue;
        const int count = clip_polygon(poly, 3, planes);
        Corner c[12];
        for (int i = 0; i < count; ++i) {
            const dvec4& p = poly[i].clip;
            const double invW = 1.0 / p.w;
            c[i] = {std::llrint((p.x * invW * 0.5 + 0.5) * W * kSubpixelOne),
                    std::llrint((0.5 - p.y * invW * 0.5) * H * kSubpixelOne),
                    std::clamp(p.z * invW * 0.5 + 0.5, 0.0, 1.0), invW, &poly[i]};
        }
        const FrameMaterial& m = u.materials[triMaterial[t]];
        for (int i = 1; i + 1 < count; ++i) {
            Corner k0 = c[0], k1 = c[i], k2 = c[i + 1];
            const std::int64_t area = edge(k0, k1, k2.x, k2.y);
            if (area == 0) continue;
            if (area > 0 && settings.backfaceCulling) continue;  // clockwise in NDC: back
            if (area < 0) std::swap(k1, k2);
            const double area2 = double(std::abs(area));
            const std::int64_t minX = std::min({k0.x, k1.x, k2.x}),
                               maxX = std::max({k0.x, k1.x, k2.x});
            const std::int64_t minY = std::min({k0.y, k1.y, k2.y}),
                               maxY = std::max({k0.y, k1.y, k2.y});
            const int x0 = int(std::max<std::int64_t>(0, (minX - centre) / kSubpixelOne - 1));
            const int x1 = int(std::min<std::int64_t>(W - 1, (maxX - centre) / kSubpixelOne + 1));
            const int y0 = int(std::max<std::int64_t>(0, (minY - centre) / kSubpixelOne - 1));
            const int y1 = int(std::min<std::int64_t>(H - 1, (maxY - centre) / kSubpixelOne + 1));
            const bool tl0 = top_left(k1, k2), tl1 = top_left(k2, k0), tl2 = top_left(k0, k1);
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const std::int64_t px = std::int64_t(x) * kSubpixelOne + centre;
                    const std::int64_t py = std::int64_t(y) * kSubpixelOne + centre;
                    const std::int64_t w0 = edge(k1, k2, px, py), w1 = edge(k2, k0, px, py),
                                       w2 = edge(k0, k1, px, py);
                    if (w0 < 0 || w1 < 0 || w2 < 0) continue;
                    if ((w0 == 0 && !tl0) || (w1 == 0 && !tl1) || (w2 == 0 && !tl2)) continue;
                    const double l0 = w0 / area2, l1 = w1 / area2, l2 = w2 / area2;
                    const double z = l0 * k0.z + l1 * k1.z + l2 * k2.z;
                    const std::size_t idx = std::size_t(y) * W + x;
                    if (!(z < target.depth[idx])) continue;
                    target.depth[idx] = z;
                    const double q0 = l0 * k0.invW, q1 = l1 * k1.invW, q2 = l2 * k2.invW;
                    const double qs = q0 + q1 + q2;
                    const double b0 = q0 / qs, b1 = q1 / qs, b2 = q2 / qs;
                    const RefVertex& a = *k0.v;
                    const RefVertex& b = *k1.v;
                    const RefVertex& d = *k2.v;
                    Surface s;
                    s.position = a.world * b0 + b.world * b1 + d.world * b2;
                    s.normal = unit_or(a.normal * b0 + b.normal * b1 + d.normal * b2, {0, 0, 1});
                    s.base = dvec3(m.baseColor);
                    s.m = &m;
                    const dvec2 uv = a.uv * b0 + b.uv * b1 + d.uv * b2;
                    if (m.texture) s.base *= bilinear(*m.texture, uv, settings.wrap, pbr);
                    s.metallic = m.metallic;
                    s.roughness = m.roughness;
                    if (m.metallicRoughness) {
                        const dvec3 data = bilinear(*m.metallicRoughness, uv, settings.wrap, false);
                        s.roughness *= data.y;
                        s.metallic *= data.z;
                    }
                    target.color[idx] =
                        pbr ? cook_torrance(u.lights, s, camera) : blinn_phong(u.lights, s, camera);
                }
        }
    }
}

// The camera's matrices in double (view_from_world and clip_from_view's rules).
glm::dmat4 clip_from_world(const Camera& c, double aspect) {
    clip_from_view(c, float(aspect));  // the same validation
    const dvec3 eye(c.eye);
    const dvec3 forward = unit_or(dvec3(c.target) - eye, {0, 0, -1});
    dvec3 up = unit_or(dvec3(c.up), {0, 1, 0});
    if (std::fabs(glm::dot(forward, up)) > 0.9999)
        up = std::fabs(forward.y) < 0.9 ? dvec3(0, 1, 0) : dvec3(0, 0, 1);
    return glm::perspective(glm::radians(double(c.fovYDegrees)), aspect, double(c.nearPlane),
                            double(c.farPlane)) *
           glm::lookAt(eye, eye + forward, up);
}

}  // namespace

Image8 render_reference(const Scene& given, const RenderSettings& settings, int samplesPerAxis) {
    if (samplesPerAxis != 1 && samplesPerAxis != 2 && samplesPerAxis != 4)
        throw Error("reference samples per axis must be 1, 2 or 4 (got " +
                    std::to_string(samplesPerAxis) + ")");
    check_frame_size(settings.width, settings.height);
    if (!given.mesh) throw Error("scene has no mesh");
    Scene squares;
    const Scene& scene = with_point_sprites(given, settings, squares);
    const Mesh& mesh = *scene.mesh;
    const bool pbr = scene.shading == ShadingModel::Pbr;

    // Lights and materials as the fast renderer resolves them (scene values, not approximations).
    FrameUniforms u;
    u.lights = resolve_lights(scene.lights, settings.timeSeconds);
    u.materials = frame_materials(scene, settings);
    std::vector<std::uint32_t> triMaterial;
    triangle_materials(mesh, triMaterial);

    const glm::dmat4 clipFromWorld =
        clip_from_world(scene.camera, double(settings.width) / settings.height);
    const glm::dmat4 world(scene.worldFromObject);
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(world)));
    std::vector<RefVertex> vertices(mesh.positions.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        RefVertex& v = vertices[i];
        v.world = dvec3(world * dvec4(dvec3(mesh.positions[i]), 1.0));
        v.clip = clipFromWorld * dvec4(v.world, 1.0);
        v.normal = unit_or(normalMatrix * dvec3(mesh.normals[i]), {0, 0, 1});
        v.uv = dvec2(mesh.uvs[i]);
    }

    // Supersampling draws one sample per pixel of a frame n times larger, as the fast renderer's
    // supersampling does, so both put their samples (and snap their vertices) on the same grid.
    const int n = samplesPerAxis;
    RenderSettings big = settings;
    big.width *= n;
    big.height *= n;
    if (big.width > kMaxFramebufferSide || big.height > kMaxFramebufferSide)
        throw Error("supersampled reference exceeds the largest frame");
    const glm::vec3 bg = pbr ? srgb_to_linear(scene.background) : scene.background;
    Target target{big.width, big.height, std::vector<double>(std::size_t(big.width) * big.height),
                  std::vector<dvec3>(std::size_t(big.width) * big.height)};
    draw(scene, big, u, vertices, triMaterial, dvec3(bg), target);

    const int W = settings.width, H = settings.height;
    Framebuffer fb;
    fb.resize(W, H, 0);
    fb.linearColor = pbr;
    fb.nearPlane = scene.camera.nearPlane;
    fb.farPlane = scene.camera.farPlane;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            dvec3 sum(0.0);
            for (int dy = 0; dy < n; ++dy)
                for (int dx = 0; dx < n; ++dx)
                    sum += target.color[std::size_t(y * n + dy) * big.width + x * n + dx];
            fb.color[std::size_t(y) * W + x] = glm::vec3(sum / double(n * n));
        }
    return resolve(fb, View::Color);
}

}  // namespace stone
