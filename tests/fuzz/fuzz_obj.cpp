// The OBJ reader on arbitrary text: it may refuse with stone::Error, never crash, and whatever it
// returns passes validate_mesh.
#include <cstdint>
#include <string>

#include "stone/assets/mesh_io.h"
#include "stone/model/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const stone::LoadedMesh m = stone::parse_obj(text, "/nonexistent", "fuzz.obj");
        stone::validate_mesh(m.mesh);
    } catch (const stone::Error&) {
    }
    return 0;
}
