// Maths helpers: saturate and a normalize defined for every input.
#include "stone/math.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace stone {

glm::vec3 saturate(glm::vec3 v) {
    return {saturate(v.x), saturate(v.y), saturate(v.z)};
}

bool is_finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::vec3 safe_normalize(glm::vec3 v, glm::vec3 fallback) {
    const float lengthSquared = glm::dot(v, v);
    // Below ~1e-30 the square underflows towards denormals and 1/sqrt loses all precision.
    if (!(lengthSquared > 1e-30f) || !std::isfinite(lengthSquared)) return fallback;
    return v / std::sqrt(lengthSquared);
}

}  // namespace stone
