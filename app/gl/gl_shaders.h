// The GPU view's GLSL (OpenGL 3.3 core): the CPU renderer's formulas, term for term as
// renderer/src/pipeline/shading.cpp writes them (DESIGN.md lists them).
#pragma once

namespace stone::gl {

// Lights, material and the three shading models; prepended to every stage that lights.
inline constexpr const char* kLightingGlsl = R"(
#define MOST_LIGHTS 16
uniform int uDirectionalCount;
uniform vec3 uDirectionalTravel[MOST_LIGHTS];
uniform vec3 uDirectionalRadiance[MOST_LIGHTS];
uniform int uPointCount;
uniform vec3 uPointPosition[MOST_LIGHTS];
uniform vec3 uPointRadiance[MOST_LIGHTS];
uniform float uPointRadius[MOST_LIGHTS];
uniform int uPointFalloff[MOST_LIGHTS];
uniform int uSpotCount;
uniform vec3 uSpotPosition[MOST_LIGHTS];
uniform vec3 uSpotDirection[MOST_LIGHTS];
uniform vec3 uSpotRadiance[MOST_LIGHTS];
uniform float uSpotCosInner[MOST_LIGHTS];
uniform float uSpotCosOuter[MOST_LIGHTS];
uniform float uSpotRange[MOST_LIGHTS];
uniform int uSpotFalloff[MOST_LIGHTS];
uniform vec3 uAmbient;
uniform vec3 uCamera;

uniform vec3 uBaseColor;  // linear light for the physically based model
uniform float uSpecularIntensity;
uniform float uSpecularPower;
uniform float uMetallic;
uniform float uRoughness;
uniform bool uFastMath;

const float PI = 3.14159265358979;

float sat(float x) { return clamp(x, 0.0, 1.0); }

// safe_normalize: the fallback below a squared length of 1e-30.
vec3 unit_or(vec3 v, vec3 fallback) {
    float d2 = dot(v, v);
    return d2 > 1e-30 ? v / sqrt(d2) : fallback;
}

// Falloff 0 linear, 1 quadratic, 2 inverse square (lights.h).
float attenuation(float d, float r, int falloff) {
    if (!(r > 0.0) || isinf(r)) return 0.0;
    float x = sat(d / r);
    if (falloff == 0) return 1.0 - x;
    if (falloff == 1) return (1.0 - x) * (1.0 - x);
    float x2 = x * x;
    float window = sat(1.0 - x2 * x2);
    float dc = max(d, 0.01);
    return window * window / (dc * dc);
}

float cone(float ratio, float cosInner, float cosOuter) {
    float edge = cosInner - cosOuter;
    if (!(edge > 1e-6)) return ratio >= cosOuter ? 1.0 : 0.0;
    return 1.0 - sat((cosInner - ratio) / edge);
}

int light_count() { return uDirectionalCount + uPointCount + uSpotCount; }

// Light k (directional, then point, then spot) at p: the way it travels, its weight
// (attenuation times cone) and radiance.
void incident(int k, vec3 p, out vec3 travel, out float weight, out vec3 radiance) {
    if (k < uDirectionalCount) {
        travel = uDirectionalTravel[k];
        weight = 1.0;
        radiance = uDirectionalRadiance[k];
        return;
    }
    k -= uDirectionalCount;
    if (k < uPointCount) {
        vec3 d = p - uPointPosition[k];
        float distance = length(d);
        travel = unit_or(d, vec3(0.0, -1.0, 0.0));
        weight = attenuation(distance, uPointRadius[k], uPointFalloff[k]);
        radiance = uPointRadiance[k];
        return;
    }
    k -= uPointCount;
    vec3 d = p - uSpotPosition[k];
    float distance = length(d);
    travel = unit_or(d, uSpotDirection[k]);
    weight = attenuation(distance, uSpotRange[k], uSpotFalloff[k]) *
             cone(sat(dot(travel, uSpotDirection[k])), uSpotCosInner[k], uSpotCosOuter[k]);
    radiance = uSpotRadiance[k];
}

float highlight(float nh) {
    if (!(uSpecularPower > 0.0)) return 1.0;
    float n = min(uSpecularPower, 1e30);
    if (uFastMath) return nh / (n - n * nh + nh);
    return nh > 0.0 ? pow(nh, n) : 0.0;
}

// Blinn-Phong: the saturated diffuse light (ambient included) and the specular light.
void blinn_phong(vec3 p, vec3 n, out vec3 diffuse, out vec3 specular) {
    vec3 v = unit_or(uCamera - p, n);
    diffuse = uAmbient;
    specular = vec3(0.0);
    for (int k = 0; k < light_count(); ++k) {
        vec3 travel, radiance;
        float weight;
        incident(k, p, travel, weight, radiance);
        float r = sat(-dot(travel, n));
        if (!(r > 0.0) || !(weight > 0.0)) continue;
        diffuse += radiance * (weight * r);
        if (!(uSpecularIntensity > 0.0)) continue;
        vec3 h = unit_or(v - travel, n);
        specular += radiance * (weight * (uSpecularIntensity * highlight(sat(dot(n, h)))));
    }
    diffuse = clamp(diffuse, 0.0, 1.0);
}

// Cook-Torrance (GGX, height-correlated Smith, Schlick), linear light.
vec3 cook_torrance(vec3 p, vec3 n, vec3 base, float metallic, float roughness) {
    vec3 v = unit_or(uCamera - p, n);
    metallic = sat(metallic);
    roughness = sat(roughness);
    float alpha = roughness * roughness;
    vec3 diffuseColor = base * (1.0 - metallic);
    vec3 f0 = vec3(0.04 * (1.0 - metallic)) + base * metallic;
    float NoV = dot(n, v);
    vec3 color = uAmbient * (diffuseColor + f0);
    for (int k = 0; k < light_count(); ++k) {
        vec3 travel, radiance;
        float weight;
        incident(k, p, travel, weight, radiance);
        float NoL = sat(-dot(n, travel));
        if (!(NoL > 0.0) || !(weight > 0.0)) continue;
        vec3 h = unit_or(v - travel, n);
        float NoH = sat(dot(n, h));
        float VoH = sat(dot(v, h));
        float a = max(alpha, 0.002);
        float a2 = a * a;
        float f = (NoH * a2 - NoH) * NoH + 1.0;
        float D = a2 / (PI * f * f);
        float nv = max(sat(NoV), 1e-4);
        float nl = max(NoL, 1e-4);
        float al2 = alpha * alpha;
        float V = 0.5 / (nl * sqrt(nv * nv * (1.0 - al2) + al2) +
                         nv * sqrt(nl * nl * (1.0 - al2) + al2));
        float m = 1.0 - VoH;
        float fresnel = m * m * m * m * m;
        vec3 F = f0 + (vec3(1.0) - f0) * fresnel;
        color += (diffuseColor / PI + D * V * F) * (PI * NoL * weight) * radiance;
    }
    return color;
}
)";

// The surface stage of the lit models; INTERP (smooth or noperspective) and FLAT are defined
// before it. Model: 0 flat, 1 Gouraud, 2 Phong, 3 physically based.
inline constexpr const char* kVertexGlsl = R"(
uniform mat4 uClipFromWorld;
uniform mat4 uWorldFromObject;
uniform mat3 uWorldNormalFromObject;
uniform int uModel;
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
#ifdef FLAT
out vec3 gWorld;
out vec2 gUv;
#else
INTERP out vec3 vWorld;
INTERP out vec3 vNormal;
INTERP out vec2 vUv;
INTERP out vec3 vDiffuse;
INTERP out vec3 vSpecular;
#endif
void main() {
    vec3 world = (uWorldFromObject * vec4(aPosition, 1.0)).xyz;
    gl_Position = uClipFromWorld * vec4(world, 1.0);
#ifdef FLAT
    gWorld = world;
    gUv = aUv;
#else
    vec3 normal = unit_or(uWorldNormalFromObject * aNormal, vec3(0.0, 0.0, 1.0));
    vWorld = world;
    vNormal = normal;
    vUv = aUv;
    vDiffuse = vec3(0.0);
    vSpecular = vec3(0.0);
    if (uModel == 1) blinn_phong(world, normal, vDiffuse, vSpecular);
#endif
}
)";

// Flat shading: each face lit once, at its centroid with its own normal.
inline constexpr const char* kFlatGeometryGlsl = R"(
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 gWorld[];
in vec2 gUv[];
INTERP out vec3 vWorld;
INTERP out vec3 vNormal;
INTERP out vec2 vUv;
flat out vec3 vDiffuse;
flat out vec3 vSpecular;
void main() {
    vec3 normal = unit_or(cross(gWorld[1] - gWorld[0], gWorld[2] - gWorld[0]),
                          vec3(0.0, 0.0, 1.0));
    vec3 middle = (gWorld[0] + gWorld[1] + gWorld[2]) / 3.0;
    vec3 diffuse, specular;
    blinn_phong(middle, normal, diffuse, specular);
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        vWorld = gWorld[i];
        vNormal = normal;
        vUv = gUv[i];
        vDiffuse = diffuse;
        vSpecular = specular;
        EmitVertex();
    }
    EndPrimitive();
}
)";

inline constexpr const char* kFragmentGlsl = R"(
uniform int uModel;
uniform bool uTextured;
uniform sampler2D uTexture;  // sRGB-decoded by the GPU for the physically based model
uniform bool uHasMetallicRoughness;
uniform sampler2D uMetallicRoughness;
INTERP in vec3 vWorld;
INTERP in vec3 vNormal;
INTERP in vec2 vUv;
#ifdef FLAT
flat in vec3 vDiffuse;
flat in vec3 vSpecular;
#else
INTERP in vec3 vDiffuse;
INTERP in vec3 vSpecular;
#endif
out vec4 fragColor;

// linear_to_srgb, as the resolve encodes the physically based model's colour.
vec3 encode_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, c * 12.92, lessThanEqual(c, vec3(0.0031308)));
}

void main() {
    // Texture rows run from the top (v = 1) down.
    vec2 at = vec2(vUv.x, 1.0 - vUv.y);
    vec3 base = uBaseColor;
    if (uTextured) base *= texture(uTexture, at).rgb;
    if (uModel == 3) {
        float metallic = uMetallic, roughness = uRoughness;
        if (uHasMetallicRoughness) {
            vec3 data = texture(uMetallicRoughness, at).rgb;
            roughness *= data.g;
            metallic *= data.b;
        }
        vec3 n = unit_or(vNormal, vec3(0.0, 0.0, 1.0));
        fragColor = vec4(encode_srgb(cook_torrance(vWorld, n, base, metallic, roughness)), 1.0);
        return;
    }
    vec3 diffuse = vDiffuse, specular = vSpecular;
    if (uModel == 2) blinn_phong(vWorld, unit_or(vNormal, vec3(0.0, 0.0, 1.0)), diffuse, specular);
    fragColor = vec4(diffuse * base + specular, 1.0);
}
)";

// The star field: points infinitely far (w = 0 in), each a pixel, drawn before the scene.
inline constexpr const char* kStarVertexGlsl = R"(
uniform mat4 uClipFromWorld;
layout(location = 0) in vec3 aDirection;
layout(location = 1) in vec3 aColor;
out vec3 vColor;
void main() {
    vec4 clip = uClipFromWorld * vec4(aDirection, 0.0);
    // Behind the camera: outside the view volume. In front: at depth 0 (drawn unconditionally).
    gl_Position = clip.w > 1e-6 ? vec4(clip.xy, 0.0, clip.w) : vec4(2.0, 2.0, 2.0, 1.0);
    vColor = aColor;
}
)";

inline constexpr const char* kStarFragmentGlsl = R"(
in vec3 vColor;
out vec4 fragColor;
void main() { fragColor = vec4(vColor, 1.0); }
)";

}  // namespace stone::gl
