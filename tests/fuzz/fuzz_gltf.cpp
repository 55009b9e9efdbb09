// glTF 2.0 through tinygltf and our accessor checks. The first byte picks .gltf or .glb.
#include <cstdint>

#include "fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    stone::fuzz::load_mesh_input(data + 1, size - 1, data[0] % 2 ? ".glb" : ".gltf");
    return 0;
}
