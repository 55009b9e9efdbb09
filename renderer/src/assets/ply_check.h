// PLY structure check before OpenMesh's reader sees a file (internal to the renderer).
//
// OpenMesh 9.0's PLY reader hangs or crashes on input it does not expect (all found by fuzzing):
// an unknown property type, a non-numeric count, a property before any element, a keyword inside
// a free-text header line, a list count that overflows its type, a number that does not parse.
// So the header must follow the PLY grammar, and the body is walked once, token by token (ASCII)
// or byte by byte (binary), against the header's elements: every count fits its type, every list
// is followed by its values, nothing ends early. The walk allocates nothing and reads each byte
// once, so a hostile file costs no more than its size.
#pragma once

#include <cstddef>
#include <string>

namespace stone {

struct PlyCounts {
    std::size_t vertices = 0;  // the "vertex" element's count
    std::size_t faces = 0;     // the "face" element's count
};

// Throws stone::Error naming `path`, the header line or the element and its index, and the
// problem.
PlyCounts check_ply(const std::string& data, const std::string& path);

}  // namespace stone
