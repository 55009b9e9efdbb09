// stone-circle-gen: writes the built-in Stone Circle scene (OBJ, MTL, texture PNG, scene JSON).
// Deterministic: the same build writes the same bytes, and the committed assets/ are its output
// (a test regenerates them and compares). Run: stone-circle-gen OUTDIR
//
// The layout follows Stonehenge loosely: an outer ring of 30 uprights with a lintel ring (some
// stones missing), an inner horseshoe of five trilithons opening to the north-east, an altar
// stone, fallen stones, all on a ground disc about 3 units across, centred on the origin, y up.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <vector>

#include "stone/assets/file_io.h"
#include "stone/assets/image_io.h"
#include "stone/model/color.h"

namespace {

constexpr float kPi = 3.14159265358979f;

// ---- Deterministic randomness: a 32-bit integer hash (Wellons' "lowbias32") --------------------

std::uint32_t hash32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

float rand01(std::uint32_t a, std::uint32_t b = 0) {
    return float(hash32(a * 0x9E3779B9u ^ hash32(b + 0x632BE5ABu)) >> 8) / 16777216.0f;
}

float rand_range(float lo, float hi, std::uint32_t a, std::uint32_t b = 0) {
    return lo + (hi - lo) * rand01(a, b);
}

// ---- Mesh under construction -------------------------------------------------------------------

struct Builder {
    std::vector<glm::vec3> v;
    std::vector<glm::vec2> vt;
    std::vector<glm::vec3> vn;
    struct Face {
        int v[4], t[4], n[4];
        int count;
    };
    std::vector<Face> stoneFaces, groundFaces;

    int vertex(glm::vec3 p) {
        v.push_back(p);
        return int(v.size());
    }
    int uv(glm::vec2 t) {
        vt.push_back(t);
        return int(vt.size());
    }
    int normal(glm::vec3 n) {
        vn.push_back(glm::normalize(n));
        return int(vn.size());
    }
};

// A weathered block: a box tapered towards the top, its corners jittered, placed by `world`.
// Weathering rounds the edges: a face's corner normal leans 40% towards the two other faces that
// meet there, so normals vary across every face (and flat, Gouraud and Phong shading differ, as
// they do on real stone) while the edges still read. UVs in world units keep the texture's scale.
void add_block(Builder& b, const glm::mat4& world, glm::vec3 size, float taper,
               std::uint32_t seed) {
    glm::vec3 corner[8];
    for (int i = 0; i < 8; ++i) {
        const float sx = (i & 1) ? 0.5f : -0.5f;
        const float sy = (i & 2) ? 1.0f : 0.0f;
        const float sz = (i & 4) ? 0.5f : -0.5f;
        const float shrink = (i & 2) ? taper : 1.0f;
        glm::vec3 p(sx * size.x * shrink, sy * size.y, sz * size.z * shrink);
        p += glm::vec3(rand_range(-0.012f, 0.012f, seed, 3 * i),
                       rand_range(-0.01f, 0.01f, seed, 3 * i + 1),
                       rand_range(-0.012f, 0.012f, seed, 3 * i + 2));
        corner[i] = glm::vec3(world * glm::vec4(p, 1.0f));
    }
    // Faces as corner indices, counter-clockwise seen from outside.
    static const int kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    int ids[8];
    for (int i = 0; i < 8; ++i) ids[i] = b.vertex(corner[i]);
    const glm::vec2 offset(rand01(seed, 40), rand01(seed, 41));
    glm::vec3 faceNormal[6];
    for (int f = 0; f < 6; ++f) {
        const glm::vec3 p0 = corner[kFaces[f][0]], p1 = corner[kFaces[f][1]],
                        p2 = corner[kFaces[f][2]], p3 = corner[kFaces[f][3]];
        faceNormal[f] = glm::normalize(glm::cross(p1 - p0, p3 - p0) + glm::cross(p3 - p2, p1 - p2));
    }
    for (int f = 0; f < 6; ++f) {
        const int* c = kFaces[f];
        const glm::vec3 p0 = corner[c[0]];
        const glm::vec3 e1 = glm::normalize(corner[c[1]] - p0);
        const glm::vec3 e2 = glm::normalize(glm::cross(faceNormal[f], e1));
        Builder::Face face{};
        face.count = 4;
        for (int k = 0; k < 4; ++k) {
            glm::vec3 others(0.0f);  // the two other faces sharing this corner
            for (int g = 0; g < 6; ++g)
                if (g != f && std::count(kFaces[g], kFaces[g] + 4, c[k])) others += faceNormal[g];
            const glm::vec3 d = corner[c[k]] - p0;
            face.v[k] = ids[c[k]];
            face.t[k] = b.uv(offset + glm::vec2(glm::dot(d, e1), glm::dot(d, e2)) * 1.6f);
            face.n[k] = b.normal(faceNormal[f] + 0.4f * 0.5f * others);
        }
        b.stoneFaces.push_back(face);
    }
}

glm::mat4 placed(glm::vec3 position, float yawRadians) {
    return glm::rotate(glm::translate(glm::mat4(1.0f), position), yawRadians, glm::vec3(0, 1, 0));
}

void build_circle(Builder& b) {
    // Outer ring: 30 uprights, a few missing, lintels where both neighbours stand.
    constexpr int kUprights = 30;
    constexpr float kRing = 1.3f;
    constexpr float kUprightHeight = 0.55f;
    bool standing[kUprights];
    for (int i = 0; i < kUprights; ++i) standing[i] = rand01(1000 + i) > 0.18f;
    for (int i = 0; i < kUprights; ++i) {
        if (!standing[i]) continue;
        const float a = 2.0f * kPi * float(i) / kUprights;
        const glm::vec3 pos(kRing * std::cos(a), 0.0f, kRing * std::sin(a));
        glm::mat4 m = placed(pos, -a + kPi * 0.5f);
        m = glm::rotate(m, rand_range(-0.03f, 0.03f, 1100 + i), glm::vec3(1, 0, 0));
        add_block(b, m, {0.2f, kUprightHeight * rand_range(0.97f, 1.03f, 1200 + i), 0.11f}, 0.9f,
                  1300 + i);
    }
    for (int i = 0; i < kUprights; ++i) {
        const int j = (i + 1) % kUprights;
        if (!standing[i] || !standing[j] || rand01(1400 + i) < 0.25f) continue;
        const float a = 2.0f * kPi * (float(i) + 0.5f) / kUprights;
        const float chord = 2.0f * kRing * std::sin(kPi / kUprights);
        const glm::vec3 pos(kRing * std::cos(a), kUprightHeight + 0.005f, kRing * std::sin(a));
        add_block(b, placed(pos, -a + kPi * 0.5f), {chord * 1.02f, 0.075f, 0.1f}, 1.0f, 1500 + i);
    }

    // Inner horseshoe: five trilithons, the tallest at the closed end (south-west).
    constexpr int kTrilithons = 5;
    constexpr float kInner = 0.72f;
    const float open = kPi * 0.25f;  // the horseshoe opens towards +x +z
    for (int i = 0; i < kTrilithons; ++i) {
        const float a = open + kPi * (0.35f + 1.3f * float(i) / (kTrilithons - 1));
        const float height = 0.7f + 0.12f * (1.0f - std::fabs(float(i) - 2.0f) / 2.0f);
        const glm::vec3 center(kInner * std::cos(a), 0.0f, kInner * std::sin(a));
        const glm::vec3 tangent(-std::sin(a), 0.0f, std::cos(a));
        const float yaw = -a + kPi * 0.5f;
        const bool fallenLintel = i == 3;
        for (int side = -1; side <= 1; side += 2) {
            glm::mat4 m = placed(center + tangent * (0.12f * float(side)), yaw);
            add_block(b, m, {0.2f, height, 0.14f}, 0.85f, 2000 + 10 * i + side + 1);
        }
        if (!fallenLintel) {
            add_block(b, placed(center + glm::vec3(0.0f, height + 0.004f, 0.0f), yaw),
                      {0.46f, 0.09f, 0.13f}, 1.0f, 2100 + i);
        } else {
            // Its lintel lies on the ground beside it, tipped over.
            glm::mat4 m = placed(center * 0.78f + glm::vec3(0.0f, 0.0f, 0.0f), yaw + 0.5f);
            add_block(b, m, {0.46f, 0.09f, 0.13f}, 1.0f, 2100 + i);
        }
    }

    // The altar stone and fallen sarsens.
    add_block(b, placed(glm::vec3(-0.1f, 0.0f, -0.05f), 0.4f), {0.42f, 0.06f, 0.12f}, 1.0f, 3000);
    for (int i = 0; i < 4; ++i) {
        const float a = rand_range(0.0f, 2.0f * kPi, 3100 + i);
        const float r = rand_range(0.95f, 1.6f, 3200 + i);
        glm::mat4 m = placed(glm::vec3(r * std::cos(a), 0.0f, r * std::sin(a)),
                             rand_range(0.0f, kPi, 3300 + i));
        // Lying on its side: the block's long axis along the ground.
        m = glm::translate(m, glm::vec3(0.0f, 0.055f, 0.0f));
        m = glm::rotate(m, kPi * 0.5f, glm::vec3(0, 0, 1));
        m = glm::translate(m, glm::vec3(0.0f, -0.25f, 0.0f));
        add_block(b, m, {0.11f, 0.5f, 0.19f}, 0.9f, 3400 + i);
    }

    // Ground disc (1.9 radius, so the circle is ~3 units across its ground), a fan of quads.
    constexpr int kSegments = 64;
    constexpr int kRings = 4;
    constexpr float kGround = 1.9f;
    const int up = b.normal({0, 1, 0});
    std::vector<int> ringIds((kRings + 1) * kSegments);
    std::vector<int> ringUv((kRings + 1) * kSegments);
    const int centerId = b.vertex({0, 0, 0});
    const int centerUv = b.uv({0, 0});
    for (int r = 1; r <= kRings; ++r)
        for (int s = 0; s < kSegments; ++s) {
            const float a = 2.0f * kPi * float(s) / kSegments;
            const float rr = kGround * float(r) / kRings;
            const glm::vec3 p(rr * std::cos(a), 0.0f, rr * std::sin(a));
            ringIds[r * kSegments + s] = b.vertex(p);
            ringUv[r * kSegments + s] = b.uv(glm::vec2(p.x, -p.z) * 1.2f);
        }
    for (int s = 0; s < kSegments; ++s) {
        const int n = (s + 1) % kSegments;
        // Counter-clockwise seen from above (+y): centre, next, current.
        b.groundFaces.push_back({{centerId, ringIds[kSegments + n], ringIds[kSegments + s], 0},
                                 {centerUv, ringUv[kSegments + n], ringUv[kSegments + s], 0},
                                 {up, up, up, up},
                                 3});
        for (int r = 1; r < kRings; ++r) {
            const int a0 = r * kSegments + s, a1 = r * kSegments + n;
            const int b0 = (r + 1) * kSegments + s, b1 = (r + 1) * kSegments + n;
            b.groundFaces.push_back({{ringIds[a0], ringIds[a1], ringIds[b1], ringIds[b0]},
                                     {ringUv[a0], ringUv[a1], ringUv[b1], ringUv[b0]},
                                     {up, up, up, up},
                                     4});
        }
    }
}

// ---- Weathered stone texture: tileable value-noise fBm with cracks and lichen -----------------

float lattice(int x, int y, int period, std::uint32_t seed) {
    x = ((x % period) + period) % period;
    y = ((y % period) + period) % period;
    return rand01(std::uint32_t(x) * 7919u + std::uint32_t(y) * 104729u, seed);
}

float value_noise(float x, float y, int period, std::uint32_t seed) {
    const int ix = int(std::floor(x)), iy = int(std::floor(y));
    const float fx = x - float(ix), fy = y - float(iy);
    const float sx = fx * fx * (3.0f - 2.0f * fx), sy = fy * fy * (3.0f - 2.0f * fy);
    const float a = lattice(ix, iy, period, seed), b = lattice(ix + 1, iy, period, seed);
    const float c = lattice(ix, iy + 1, period, seed), d = lattice(ix + 1, iy + 1, period, seed);
    return (a + (b - a) * sx) * (1.0f - sy) + (c + (d - c) * sx) * sy;
}

float fbm(float u, float v, int basePeriod, int octaves, std::uint32_t seed) {
    float sum = 0.0f, amplitude = 0.5f, norm = 0.0f;
    int period = basePeriod;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * value_noise(u * float(period), v * float(period), period, seed + o);
        norm += amplitude;
        amplitude *= 0.5f;
        period *= 2;
    }
    return sum / norm;
}

stone::Image8 stone_texture(int size) {
    stone::Image8 image;
    image.width = image.height = size;
    image.rgba.resize(std::size_t(size) * size * 4);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float u = (float(x) + 0.5f) / float(size), v = (float(y) + 0.5f) / float(size);
            const float grain = fbm(u, v, 8, 6, 11);
            const float blotch = fbm(u, v, 3, 4, 23);
            // Cracks: thin valleys where a ridged noise is near zero.
            const float ridge = std::fabs(fbm(u, v, 4, 5, 37) - 0.5f);
            const float crackMask = fbm(u, v, 2, 3, 43) > 0.5f ? 1.0f : 0.0f;
            const float crack = ridge < 0.01f ? (1.0f - ridge / 0.01f) * crackMask : 0.0f;
            const float lichen = std::fmax(0.0f, fbm(u, v, 6, 4, 51) - 0.62f) * 4.0f;
            glm::vec3 c = glm::vec3(0.62f, 0.59f, 0.53f) * (0.65f + 0.55f * grain);
            c *= 0.8f + 0.35f * blotch;
            c = glm::mix(c, glm::vec3(0.55f, 0.58f, 0.38f), std::fmin(lichen, 0.7f));
            c *= 1.0f - 0.55f * crack;
            const std::uint32_t p = stone::pack_color(c);
            std::uint8_t* px = &image.rgba[(std::size_t(y) * size + x) * 4];
            px[0] = std::uint8_t(p >> 16);
            px[1] = std::uint8_t(p >> 8);
            px[2] = std::uint8_t(p);
            px[3] = 255;
        }
    return image;
}

// ---- Output ------------------------------------------------------------------------------------

std::string obj_text(const Builder& b) {
    std::string s =
        "# Stone Circle, written by stone-circle-gen (app/gen). Do not edit by hand.\n"
        "mtllib stone_circle.mtl\n";
    char line[160];
    for (const glm::vec3& p : b.v) {
        std::snprintf(line, sizeof line, "v %.5f %.5f %.5f\n", p.x, p.y, p.z);
        s += line;
    }
    for (const glm::vec2& t : b.vt) {
        std::snprintf(line, sizeof line, "vt %.5f %.5f\n", t.x, t.y);
        s += line;
    }
    for (const glm::vec3& n : b.vn) {
        std::snprintf(line, sizeof line, "vn %.5f %.5f %.5f\n", n.x, n.y, n.z);
        s += line;
    }
    auto faces = [&](const char* material, const std::vector<Builder::Face>& list) {
        s += std::string("usemtl ") + material + "\n";
        for (const Builder::Face& f : list) {
            s += "f";
            for (int k = 0; k < f.count; ++k) {
                std::snprintf(line, sizeof line, " %d/%d/%d", f.v[k], f.t[k], f.n[k]);
                s += line;
            }
            s += "\n";
        }
    };
    faces("stone", b.stoneFaces);
    faces("ground", b.groundFaces);
    return s;
}

const char* kMtl =
    "# Stone Circle materials, written by stone-circle-gen.\n"
    "newmtl stone\n"
    "Kd 1.0 1.0 1.0\n"
    "Ks 0.6 0.6 0.6\n"
    "Ns 40\n"
    "Pm 0.0\n"
    "Pr 0.8\n"
    "map_Kd stone.png\n"
    "\n"
    "newmtl ground\n"
    "Kd 0.55 0.62 0.4\n"
    "Ks 0.05 0.05 0.05\n"
    "Ns 8\n"
    "Pm 0.0\n"
    "Pr 0.95\n"
    "map_Kd stone.png\n";

// The original lab's lights: directional (-0.577, -0.577, 0.577) 0xFFC0C0F0 and a yellow point
// light 0xFFFFFF00 at (-1, 0.5, 1) whose radius pulses. The original lab is left-handed (+z into
// the screen), so that light falls on the faces its viewer sees; here (right-handed) the camera
// looks from +x, across the light's travel, so it falls on most of the faces seen, and the point
// light glows on the stones at the back left.
const char* kScene = R"({
  "mesh": "stone_circle.obj",
  "shading": "phong",
  "background": [0.01, 0.01, 0.03],
  "camera": {
    "eye": [3.5, 1.6, 0.7],
    "target": [-0.4, 0.3, 0.4],
    "up": [0.0, 1.0, 0.0],
    "fov": 45,
    "near": 0.05,
    "far": 50
  },
  "ambient": { "color": [1.0, 1.0, 1.0], "strength": 0.12 },
  "lights": {
    "directional": [
      { "direction": [-0.577, -0.577, 0.577], "color": "0xFFC0C0F0", "intensity": 1.0 }
    ],
    "point": [
      {
        "position": [-1.0, 0.5, 1.0],
        "color": "0xFFFFFF00",
        "intensity": 1.0,
        "radius": 1.6,
        "falloff": "quadratic",
        "pulse": { "enabled": true, "min_radius": 1.2, "max_radius": 2.2, "period": 4.0 }
      }
    ],
    "spot": []
  },
  "stars": { "enabled": true, "count": 3000, "seed": 1 }
}
)";

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: stone-circle-gen OUTDIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    Builder b;
    build_circle(b);
    try {
        stone::write_png(dir + "/stone.png", stone_texture(512));
        stone::write_file(dir + "/stone_circle.obj", obj_text(b));
        stone::write_file(dir + "/stone_circle.mtl", kMtl);
        stone::write_file(dir + "/stone_circle.json", kScene);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    std::printf("wrote %s/stone_circle.{obj,mtl,json} and stone.png (%zu vertices, %zu faces)\n",
                dir.c_str(), b.v.size(), b.stoneFaces.size() + b.groundFaces.size());
    return 0;
}
