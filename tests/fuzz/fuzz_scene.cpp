// Scene JSON: wrong types and values must become stone::Error naming the key. The mesh path
// resolves against a folder that does not exist, so only the JSON handling is exercised.
#include <cstdint>
#include <string>

#include "stone/assets/scene_io.h"
#include "stone/model/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        stone::parse_scene(text, "/nonexistent-fuzz-dir", "fuzz.json");
    } catch (const stone::Error&) {
    }
    return 0;
}
