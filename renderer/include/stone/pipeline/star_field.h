// The star field's stars: fixed pseudo-random directions and display colours, generated from the
// scene's StarField (its count and seed), the same on every platform. The renderer places and
// draws them behind the scene; other renderers of the same scene (the lab's GPU view) draw the
// same stars from here.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "stone/model/scene.h"

namespace stone {

struct Star {
    glm::vec3 direction;  // unit; the star lies infinitely far that way
    glm::vec3 color;      // display value
};

// `field.count` stars (none when disabled or the count is not positive).
std::vector<Star> generate_stars(const StarField& field);

}  // namespace stone
