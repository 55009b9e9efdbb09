// Primitive setup: drops non-finite triangles, clips in homogeneous space (near and far planes
// always, x/y against the guard band only when needed), divides by w, maps to the viewport, snaps
// to 16.8 fixed point, culls back faces by their snapped winding and drops degenerate results.
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "pipeline.h"
#include "stone/model/math.h"

namespace stone {

namespace {

// Clipping runs in double precision: an intersection computed from vertices at 1e12 still lands
// on the guard band to well under a subpixel.
struct PolyVertex {
    glm::dvec4 clip;
    std::array<float, kAttrCount> attr;
    bool onNear = false;  // made by clipping against the near plane
};

PolyVertex lerp(const PolyVertex& a, const PolyVertex& b, double t) {
    PolyVertex r;
    r.clip = a.clip + (b.clip - a.clip) * t;
    for (int i = 0; i < kAttrCount; ++i)
        r.attr[i] = float(double(a.attr[i]) + (double(b.attr[i]) - a.attr[i]) * t);
    return r;
}

// Sutherland-Hodgman against every plane in `planesToClip`; returns the vertex count.
int clip_polygon(const ClipPlanes& planes, unsigned planesToClip, PolyVertex* poly, int count) {
    PolyVertex scratch[kMaxClipVertices];
    PolyVertex* in = poly;
    PolyVertex* out = scratch;
    for (int p = 0; p < kPlaneCount && count > 0; ++p) {
        if (!(planesToClip & (1u << p))) continue;
        int outCount = 0;
        for (int i = 0; i < count; ++i) {
            const PolyVertex& a = in[i];
            const PolyVertex& b = in[(i + 1) % count];
            const double da = planes.distance(p, a.clip);
            const double db = planes.distance(p, b.clip);
            if (da >= 0.0) out[outCount++] = a;
            if ((da >= 0.0) != (db >= 0.0)) {
                // Interpolate from the inside vertex: from a vertex at 1e22 the step to a nearby
                // intersection is lost to rounding (t rounds to 1 and w cancels to 0), found by
                // fuzzing; from the inside vertex the step is small and exact enough.
                const bool aInside = da >= 0.0;
                const PolyVertex& inside = aInside ? a : b;
                const PolyVertex& outside = aInside ? b : a;
                const double dIn = aInside ? da : db, dOut = aInside ? db : da;
                PolyVertex v = lerp(inside, outside, dIn / (dIn - dOut));
                // Land exactly on the near plane so rounding never leaves w below it.
                if (p == 0) v.clip.w = std::fmax(v.clip.w, planes.nearPlane);
                v.onNear = p == 0;
                out[outCount++] = v;
            }
        }
        count = outCount;
        std::swap(in, out);
    }
    if (in != poly)
        for (int i = 0; i < count; ++i) poly[i] = in[i];
    return count;
}

// Pixel index range whose centres (i + 0.5) can lie in [lo, hi] (fixed point).
std::int32_t first_pixel(std::int32_t lo) {
    return (lo - kSubpixelOne / 2 + kSubpixelOne - 1) >> kSubpixelBits;
}
std::int32_t last_pixel(std::int32_t hi) {
    return (hi - kSubpixelOne / 2) >> kSubpixelBits;
}

// Flat shading: faces lit eight to a packet (runs of one material).
void light_faces(const Mesh& mesh, const FrameUniforms& u, const std::vector<ClipVertex>& vertices,
                 const std::vector<std::uint32_t>& triangleMaterial, std::size_t first,
                 std::size_t last, std::vector<FaceLight>& out) {
    out.resize(last - first);
    for (std::size_t t = first; t < last;) {
        const std::uint32_t material = triangleMaterial[t];
        std::size_t end = t + 1;
        while (end < last && end - t < std::size_t(kLanes) && triangleMaterial[end] == material)
            ++end;
        const FrameMaterial& m = u.materials[material];
        SurfacePacket s{};  // unused lanes stay zero
        for (std::size_t f = t; f < end; ++f) {
            glm::vec3 p[3];
            for (int i = 0; i < 3; ++i) {
                const float* a = vertices[mesh.indices[3 * f + i]].attr.data();
                p[i] = {a[kAttrWorldPos], a[kAttrWorldPos + 1], a[kAttrWorldPos + 2]};
            }
            const glm::vec3 normal = safe_normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
            const glm::vec3 centroid = (p[0] + p[1] + p[2]) / 3.0f;
            set_lane(s.position, int(f - t), centroid);
            set_lane(s.normal, int(f - t), normal);
            out[f - first].normal = normal;
            out[f - first].centroid = centroid;
        }
        set_material(s, m);
        Vec3Packet diffuse, specular;
        shade_blinn_phong_packet(u.lights, s, u.cameraPosition, diffuse, specular);
        for (std::size_t f = t; f < end; ++f) {
            out[f - first].diffuse = get_lane(diffuse, int(f - t));
            out[f - first].specular = get_lane(specular, int(f - t));
        }
        t = end;
    }
}

// One triangle of corners p[0..2] (snapped positions and where their attributes live): culled,
// dropped (no area, or no pixel centre covered) or appended to `out`.
enum class Outcome { Drawn, Culled, Dropped };

// What a chunk's triangles are emitted into, with the frame's choices that shape them.
struct Emitter {
    const FrameUniforms& u;
    std::vector<RasterTriangle>& out;
    SetupStorage& storage;
    std::size_t first;  // the chunk's first triangle (storage.faceLights[0] is its face)
    bool flat;
    bool perspective;

    // Inlined into both callers: the unclipped one is the loop's common path. nearEdges: bit k
    // set where the edge opposite corner k lies on the near plane.
    __attribute__((always_inline)) inline Outcome emit(const ScreenVertex* const p[3],
                                                       const float* const attr[3], std::size_t t,
                                                       std::uint32_t material, bool clipped,
                                                       unsigned nearEdges) {
        const std::int64_t area2 = std::int64_t(p[1]->x - p[0]->x) * (p[2]->y - p[0]->y) -
                                   std::int64_t(p[1]->y - p[0]->y) * (p[2]->x - p[0]->x);
        if (area2 == 0) return Outcome::Dropped;
        // Counter-clockwise in NDC (front) is clockwise on the y-down screen: negative here.
        const bool backFacing = area2 > 0;
        if (backFacing && u.settings.backfaceCulling) return Outcome::Culled;
        // Bounds first: most triangles of a dense mesh cover no pixel centre at all, and those
        // are dropped before anything is written.
        const std::int32_t minX = std::min({p[0]->x, p[1]->x, p[2]->x});
        const std::int32_t maxX = std::max({p[0]->x, p[1]->x, p[2]->x});
        const std::int32_t minY = std::min({p[0]->y, p[1]->y, p[2]->y});
        const std::int32_t maxY = std::max({p[0]->y, p[1]->y, p[2]->y});
        const std::int32_t x0 = std::max(first_pixel(minX), 0);
        const std::int32_t y0 = std::max(first_pixel(minY), 0);
        const std::int32_t x1 = std::min(last_pixel(maxX), u.settings.width - 1);
        const std::int32_t y1 = std::min(last_pixel(maxY), u.settings.height - 1);
        if (x0 > x1 || y0 > y1) return Outcome::Dropped;  // covers no pixel centre
        // Built here and copied in: emplace_back() would zero it first, and the string store
        // that does so costs a small triangle's setup about a tenth of its time.
        RasterTriangle r;
        r.minX = x0;
        r.minY = y0;
        r.maxX = x1;
        r.maxY = y1;
        r.area2 = backFacing ? area2 : -area2;
        r.small = maxX - minX <= kSmallTriangleSpan * kSubpixelOne &&
                  maxY - minY <= kSmallTriangleSpan * kSubpixelOne;
        // Counter-clockwise on screen: a front face's corners 1 and 2 swap.
        const int order[3] = {0, backFacing ? 1 : 2, backFacing ? 2 : 1};
        for (int k = 0; k < 3; ++k) {
            const ScreenVertex& sv = *p[order[k]];
            r.x[k] = sv.x;
            r.y[k] = sv.y;
            r.z[k] = sv.z;
            r.invW[k] = perspective ? sv.invW : 1.0f;
            r.attr[k] = attr[order[k]];
        }
        r.face = flat ? &storage.faceLights[t - first] : nullptr;
        r.material = material;
        r.backFacing = backFacing;
        r.clipped = clipped;
        r.nearEdges = 0;
        for (int k = 0; k < 3; ++k)
            if (nearEdges & (1u << order[k])) r.nearEdges |= std::uint8_t(1u << k);
        out.push_back(r);
        return Outcome::Drawn;
    }

    // A triangle that crosses a plane: clipped, put back on the planes it was cut at, divided by
    // w and drawn as a fan of the polygon's corners (their attributes kept with the chunk).
    Outcome emit_clipped(const ClipVertex* const corner[3], unsigned planesToClip, std::size_t t,
                         std::uint32_t material, const ClipPlanes& planes) {
        PolyVertex poly[kMaxClipVertices];
        for (int i = 0; i < 3; ++i) poly[i] = {glm::dvec4(corner[i]->clip), corner[i]->attr};
        const int count = clip_polygon(planes, planesToClip, poly, 3);
        // The guarantees the rasterizer relies on: every vertex in front of the near plane, and
        // inside the guard band, so snapped coordinates fit their integers. Intersections of
        // edges between points at 1e30 carry rounding errors of 1e14 even in double (found by
        // fuzzing); they belong on the plane they were cut at, so they are put there.
        bool behind = false;
        for (int i = 0; i < count; ++i) {
            glm::dvec4& c = poly[i].clip;
            behind |= !(c.w >= planes.nearPlane * (1.0 - 1e-9));
            c.x = std::clamp(c.x, -planes.gx * c.w, planes.gx * c.w);
            c.y = std::clamp(c.y, -planes.gy * c.w, planes.gy * c.w);
            c.z = std::clamp(c.z, -c.w, c.w);
        }
        if (behind) return Outcome::Dropped;
        ScreenVertex s[kMaxClipVertices];
        const float* cornerAttr[kMaxClipVertices];
        for (int i = 0; i < count; ++i) {
            s[i] = to_screen(poly[i].clip, u.settings.width, u.settings.height,
                             u.settings.subpixelBits);
            cornerAttr[i] = storage.clipped.emplace_back(poly[i].attr).data();
        }
        Outcome outcome = Outcome::Dropped;
        for (int i = 1; i + 1 < count; ++i) {
            const ScreenVertex* p[3] = {&s[0], &s[i], &s[i + 1]};
            const float* attr[3] = {cornerAttr[0], cornerAttr[i], cornerAttr[i + 1]};
            // The fan's edges that are the polygon's, with both ends on the near plane: (i, i+1)
            // opposite corner 0, (i+1, 0) opposite 1 when it closes the polygon, (0, i) opposite
            // 2 when it opens it.
            const auto near = [&](int a, int b) { return poly[a].onNear && poly[b].onNear; };
            const unsigned nearEdges = (near(i, i + 1) ? 1u : 0u) |
                                       (i + 2 == count && near(i + 1, 0) ? 2u : 0u) |
                                       (i == 1 && near(0, 1) ? 4u : 0u);
            const Outcome o = emit(p, attr, t, material, true, nearEdges);
            if (o == Outcome::Drawn || (o == Outcome::Culled && outcome == Outcome::Dropped))
                outcome = o;
        }
        return outcome;
    }
};

}  // namespace

void run_primitive_setup(const Mesh& mesh, const FrameUniforms& u,
                         const TransformedVertices& transformed,
                         const std::vector<std::uint32_t>& triangleMaterial, std::size_t first,
                         std::size_t last, std::vector<RasterTriangle>& out, SetupStorage& storage,
                         SetupCounts& counts) {
    const std::vector<ClipVertex>& vertices = transformed.vertices;
    const std::vector<VertexCorner>& corners = transformed.corners;
    const ClipPlanes planes = clip_planes_for(u);
    const bool flat = u.shading == ShadingModel::Flat;
    storage.clipped.clear();
    storage.faceLights.clear();
    if (flat) light_faces(mesh, u, vertices, triangleMaterial, first, last, storage.faceLights);
    Emitter emitter{u, out, storage, first, flat, u.settings.perspectiveCorrect};
    const auto count_outcome = [&](Outcome o) {
        ++(o == Outcome::Drawn    ? counts.drawn
           : o == Outcome::Culled ? counts.culled
                                  : counts.dropped);
    };

    for (std::size_t t = first; t < last; ++t) {
        std::uint32_t index[3];
        const VertexCorner* corner[3];
        bool finite = true;
        unsigned orCode = 0;
        unsigned andCode = ~0u;
        unsigned andViewport = ~0u;
        for (int i = 0; i < 3; ++i) {
            index[i] = mesh.indices[3 * t + i];
            corner[i] = &corners[index[i]];
            finite = finite && corner[i]->finite;
            orCode |= corner[i]->outcode;
            andCode &= corner[i]->outcode;
            andViewport &= corner[i]->viewportOut;
        }
        // Wholly beyond one plane, or beyond one viewport edge in front of the eye.
        if (!finite || andCode != 0 || (andViewport != 0 && (orCode & 1u) == 0)) {
            ++counts.dropped;
            continue;
        }
        const std::uint32_t material = triangleMaterial[t];
        if (orCode == 0) {
            // Inside every plane: the corners' own snapped positions and attributes.
            const ScreenVertex* p[3] = {&corner[0]->screen, &corner[1]->screen, &corner[2]->screen};
            const float* attr[3] = {vertices[index[0]].attr.data(), vertices[index[1]].attr.data(),
                                    vertices[index[2]].attr.data()};
            count_outcome(emitter.emit(p, attr, t, material, false, 0));
        } else {
            ++counts.clipped;
            const ClipVertex* clip[3] = {&vertices[index[0]], &vertices[index[1]],
                                         &vertices[index[2]]};
            count_outcome(emitter.emit_clipped(clip, orCode, t, material, planes));
        }
    }
}

}  // namespace stone
