// One texture sample through the pixel stage's lanes (nearest / bilinear / trilinear, repeat /
// clamp), so the scalar form cannot drift from what the pixel stage samples.
#include "stone/pipeline/texture_sampling.h"

#include "texture_packet.h"

namespace stone {

glm::vec3 sample(const Texture& texture, glm::vec2 uv, TextureFilter filter, TextureWrap wrap,
                 bool linear, float lod) {
    return get_lane(
        sample_lanes(texture, splat(uv.x), splat(uv.y), splat(lod), filter, wrap, linear), 0);
}

}  // namespace stone
