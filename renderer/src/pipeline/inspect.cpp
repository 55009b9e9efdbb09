// The pixel inspector's account of a pixel, from the pixel stage's trace of its fragment
// (trace_fragment): the terms come from the shading code that drew the pixel, read off its lanes.
#include <cstring>
#include <glm/geometric.hpp>

#include "pipeline.h"
#include "resolve_rect.h"
#include "stone/model/color.h"

namespace stone {

namespace {

// The scene's index of the `enabled`-th enabled light of a list.
template <typename L>
int scene_index(const std::vector<L>& lights, int enabled) {
    for (std::size_t i = 0; i < lights.size(); ++i)
        if (lights[i].enabled && enabled-- == 0) return int(i);
    return -1;
}

// A traced value at the fragment: its own lane, or (Gouraud) the corners' lanes 0 to 2 weighted
// as the pixel stage weights the corners' light.
struct Reader {
    bool corners;
    int lane;
    float b[3];

    float operator()(Lanes v) const {
        return corners ? b[0] * v[0] + b[1] * v[1] + b[2] * v[2] : v[lane];
    }
    glm::vec3 operator()(const Vec3Packet& p) const {
        return {(*this)(p.x), (*this)(p.y), (*this)(p.z)};
    }
    glm::vec3 unit(const Vec3Packet& p) const { return safe_normalize((*this)(p)); }
};

// The value as the colour view writes it (resolve's own encoding).
std::array<std::uint8_t, 3> output_bytes(glm::vec3 value, bool linear) {
    const std::uint32_t word = color_word(value, linear);
    std::uint8_t rgba[4];
    std::memcpy(rgba, &word, 4);
    return {rgba[0], rgba[1], rgba[2]};
}

}  // namespace

const char* to_string(LightKind kind) {
    switch (kind) {
        case LightKind::Directional:
            return "directional";
        case LightKind::Point:
            return "point";
        case LightKind::Spot:
            return "spot";
    }
    return "directional";
}

PixelInspection inspection_of(const Scene& scene, const FrameUniforms& u,
                              const FragmentTrace* fragment, int x, int y) {
    PixelInspection out;
    out.inside = true;
    out.x = x;
    out.y = y;
    out.model = u.shading;
    out.ambient = u.lights.ambient;
    if (!fragment) return out;
    const FragmentTrace& f = *fragment;
    const RasterTriangle& t = *f.triangle;
    const int lane = f.lane;
    const float b[3] = {f.b0[lane], f.b1[lane], f.b2[lane]};
    out.surface = true;
    glm::vec3 corner[3];
    for (int k = 0; k < 3; ++k)
        corner[k] = {t.attr[k][kAttrWorldPos], t.attr[k][kAttrWorldPos + 1],
                     t.attr[k][kAttrWorldPos + 2]};
    out.position = b[0] * corner[0] + b[1] * corner[1] + b[2] * corner[2];
    out.normal = get_lane(f.surface.normal, lane);
    // Corners are counter-clockwise on screen: the reverse of a front face's winding.
    const glm::vec3 onScreen =
        safe_normalize(glm::cross(corner[1] - corner[0], corner[2] - corner[0]));
    out.faceNormal = t.backFacing ? onScreen : -onScreen;
    out.backFace = t.backFacing;
    out.uv = f.uv;
    out.depth = f.depth;
    out.textured = f.textured;
    out.texel = f.textured ? get_lane(f.texel, lane) : glm::vec3(1.0f);
    out.baseColor = get_lane(f.surface.baseColor, lane);
    out.toViewer = safe_normalize(u.cameraPosition - out.position, out.normal);
    out.value = get_lane(f.color, lane);
    out.displayValue =
        u.shading == ShadingModel::Pbr ? linear_to_srgb(saturate(out.value)) : saturate(out.value);
    out.fragmentColor = output_bytes(out.value, u.shading == ShadingModel::Pbr);

    const bool gouraud = u.shading == ShadingModel::Gouraud;
    const bool flat = u.shading == ShadingModel::Flat;
    const Reader read{gouraud, flat ? 0 : lane, {b[0], b[1], b[2]}};
    const LightSet& lights = scene.lights;
    glm::vec3 diffuse = u.lights.ambient;  // the Blinn-Phong models' sum before the clamp
    for (const LightTracePacket& l : f.shading.lights) {
        LightTerms terms;
        terms.kind = l.kind;
        switch (l.kind) {
            case LightKind::Directional:
                terms.index = scene_index(lights.directional, l.index);
                break;
            case LightKind::Point:
                terms.index = scene_index(lights.point, l.index);
                terms.falloff = u.lights.point[std::size_t(l.index)].falloff;
                break;
            case LightKind::Spot:
                terms.index = scene_index(lights.spot, l.index);
                terms.falloff = u.lights.spot[std::size_t(l.index)].falloff;
                break;
        }
        terms.toLight = -read.unit(l.travel);
        terms.nDotL = read(l.nDotL);
        terms.attenuation = read(l.attenuation);
        terms.cone = read(l.cone);
        terms.half = read.unit(l.half);
        terms.nDotH = read(l.nDotH);
        terms.highlight = read(l.highlight);
        terms.diffuse = read(l.diffuse);
        terms.specular = read(l.specular);
        diffuse += terms.diffuse;
        out.lights.push_back(terms);
    }
    if (u.shading != ShadingModel::Pbr) {
        out.diffuseSum = diffuse;
        out.diffuseClamped = get_lane(f.diffuse, lane);
        out.specularSum = get_lane(f.specular, lane);
    }
    return out;
}

}  // namespace stone
