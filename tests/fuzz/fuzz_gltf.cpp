// glTF 2.0 through tinygltf and our accessor checks. The first byte picks .gltf or .glb.
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "stone/error.h"
#include "stone/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::string path =
        stone::fuzz::write_input(data + 1, size - 1, data[0] % 2 ? ".glb" : ".gltf");
    try {
        const stone::LoadedMesh m = stone::load_mesh(path);
        stone::validate_mesh(m.mesh);
    } catch (const stone::Error&) {
    }
    std::remove(path.c_str());
    return 0;
}
