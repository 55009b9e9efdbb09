// Small maths helpers shared by every pipeline stage: saturate and a normalize that is defined
// everywhere. Vector types come from GLM.
#pragma once

#include <cmath>
#include <glm/vec3.hpp>
#include <limits>

namespace stone {

// Clamps to [0, 1]. NaN maps to 0, so a NaN that slipped through never reaches a colour buffer.
inline float saturate(float x) {
    return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
}

inline glm::vec3 saturate(glm::vec3 v) {
    return {saturate(v.x), saturate(v.y), saturate(v.z)};
}

// Unit vector along v. A zero-length or non-finite v has no direction; it yields `fallback`
// (itself assumed unit length), so shading code never divides by zero. Inline: the pixel stage
// calls it several times per pixel.
inline glm::vec3 safe_normalize(glm::vec3 v, glm::vec3 fallback = glm::vec3(0.0f, 0.0f, 1.0f)) {
    const float lengthSquared = v.x * v.x + v.y * v.y + v.z * v.z;
    // Below ~1e-30 the square underflows towards denormals and 1/sqrt loses all precision.
    if (!(lengthSquared > 1e-30f) || !(lengthSquared <= std::numeric_limits<float>::max()))
        return fallback;
    return v * (1.0f / std::sqrt(lengthSquared));
}

inline bool is_finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace stone
