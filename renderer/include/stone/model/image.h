// An 8-bit RGBA image: what a frame's views resolve to, what image files hold.
#pragma once

#include <cstdint>
#include <vector>

namespace stone {

struct Image8 {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // row 0 = top
};

}  // namespace stone
