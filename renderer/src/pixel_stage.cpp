#include "pixel_stage.h"

#include "stone/texture.h"

namespace stone {

STONE_PACKET_CLONES
void shade_batch(const FrameUniforms& u, const RasterTriangle& t, const FragmentBatch& batch,
                 Framebuffer& fb) {
    // Interpolation: every attribute, every lane.
    float a[kAttrCount][kLanes];
    for (int k = 0; k < kAttrCount; ++k)
        for (int i = 0; i < kLanes; ++i)
            a[k][i] = batch.b0[i] * t.attr[0][k] + batch.b1[i] * t.attr[1][k] +
                      batch.b2[i] * t.attr[2][k];

    // Material: base colour, times the texture where there is one.
    const FrameMaterial& m = u.materials[t.material];
    const bool pbr = u.shading == ShadingModel::Pbr;
    SurfacePacket s;
    s.baseColor = broadcast(m.baseColor);
    if (m.texture)
        for (int i = 0; i < batch.count; ++i) {
            const glm::vec3 texel = sample(*m.texture, {a[kAttrUv][i], a[kAttrUv + 1][i]},
                                           u.settings.filter, u.settings.wrap, pbr);
            s.baseColor.x[i] *= texel.x;
            s.baseColor.y[i] *= texel.y;
            s.baseColor.z[i] *= texel.z;
        }
    Vec3Packet rawNormal;
    for (int i = 0; i < kLanes; ++i) {
        rawNormal.x[i] = a[kAttrNormal][i];
        rawNormal.y[i] = a[kAttrNormal + 1][i];
        rawNormal.z[i] = a[kAttrNormal + 2][i];
        s.position.x[i] = a[kAttrWorldPos][i];
        s.position.y[i] = a[kAttrWorldPos + 1][i];
        s.position.z[i] = a[kAttrWorldPos + 2][i];
    }
    normalize_lanes(rawNormal, broadcast({0.0f, 0.0f, 1.0f}), s.normal);
    s.specularIntensity = m.specularIntensity;
    s.specularPower = m.specularPower;
    s.metallic = m.metallic;
    s.roughness = m.roughness;
    s.fastMath = u.settings.fastMath;

    // Shading model.
    Vec3Packet color, lighting;
    if (pbr) {
        shade_pbr_packet(u.lights, s, u.cameraPosition, color, lighting);
    } else {
        Vec3Packet diffuse, specular;
        if (u.shading == ShadingModel::Phong) {
            shade_blinn_phong_packet(u.lights, s, u.cameraPosition, diffuse, specular);
        } else {  // flat and Gouraud: light computed per face or per vertex, interpolated
            for (int i = 0; i < kLanes; ++i) {
                diffuse.x[i] = a[kAttrDiffuse][i];
                diffuse.y[i] = a[kAttrDiffuse + 1][i];
                diffuse.z[i] = a[kAttrDiffuse + 2][i];
                specular.x[i] = a[kAttrSpecular][i];
                specular.y[i] = a[kAttrSpecular + 1][i];
                specular.z[i] = a[kAttrSpecular + 2][i];
            }
        }
        for (int i = 0; i < kLanes; ++i) {
            color.x[i] = diffuse.x[i] * s.baseColor.x[i] + specular.x[i];
            color.y[i] = diffuse.y[i] * s.baseColor.y[i] + specular.y[i];
            color.z[i] = diffuse.z[i] * s.baseColor.z[i] + specular.z[i];
            lighting.x[i] = diffuse.x[i] + specular.x[i];
            lighting.y[i] = diffuse.y[i] + specular.y[i];
            lighting.z[i] = diffuse.z[i] + specular.z[i];
        }
    }

    // Output merge (the depth test already passed when the fragment joined the batch).
    const std::uint32_t buffers = fb.buffers;
    for (int i = 0; i < batch.count; ++i) {
        const std::uint32_t p = batch.pixel[i];
        fb.color[p] = {color.x[i], color.y[i], color.z[i]};
        if (buffers & kBufferNormals) fb.normal[p] = {s.normal.x[i], s.normal.y[i], s.normal.z[i]};
        if (buffers & kBufferLighting)
            fb.lighting[p] = {lighting.x[i], lighting.y[i], lighting.z[i]};
        if (buffers & kBufferUv) fb.uv[p] = {a[kAttrUv][i], a[kAttrUv + 1][i]};
    }
}

}  // namespace stone
