// Small maths helpers shared by every pipeline stage: saturate and a normalize that is defined
// everywhere. Vector types come from GLM.
#pragma once

#include <glm/vec3.hpp>

namespace stone {

// Clamps to [0, 1]. NaN maps to 0, so a NaN that slipped through never reaches a colour buffer.
inline float saturate(float x) {
    return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
}

glm::vec3 saturate(glm::vec3 v);

// Unit vector along v. A zero-length or non-finite v has no direction; it yields `fallback`
// (itself assumed unit length), so shading code never divides by zero.
glm::vec3 safe_normalize(glm::vec3 v, glm::vec3 fallback = glm::vec3(0.0f, 0.0f, 1.0f));

bool is_finite(glm::vec3 v);

}  // namespace stone
