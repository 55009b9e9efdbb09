// PLY, OFF and STL through OpenMesh's readers and our checks. The first byte picks the format.
#include <cstdint>

#include "fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const char* extensions[] = {".ply", ".off", ".stl"};
    stone::fuzz::load_mesh_input(data + 1, size - 1, extensions[data[0] % 3]);
    return 0;
}
