// Decimation on whatever the OBJ reader makes of arbitrary text (the last byte picks the share
// kept): it may refuse with stone::Error, never crash; what it returns passes validate_mesh, has
// no more triangles than it was given, and only vertices it was given.
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <tuple>

#include "stone/assets/mesh_io.h"
#include "stone/assets/mesh_lod.h"
#include "stone/model/error.h"

namespace {

using Key = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;

Key key_of(const glm::vec3& p) {
    Key k;
    std::memcpy(&std::get<0>(k), &p.x, 4);
    std::memcpy(&std::get<1>(k), &p.y, 4);
    std::memcpy(&std::get<2>(k), &p.z, 4);
    return k;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string text(reinterpret_cast<const char*>(data), size - 1);
    const float keep = float(1 + data[size - 1] % 4) / 4.0f;
    try {
        const stone::LoadedMesh m = stone::parse_obj(text, "/nonexistent", "fuzz.obj");
        if (m.mesh.triangle_count() == 0) return 0;
        const stone::Mesh lod = stone::decimate_mesh(m.mesh, keep);
        stone::validate_mesh(lod);
        if (lod.triangle_count() > m.mesh.triangle_count()) __builtin_trap();
        std::set<Key> given;
        for (const glm::vec3& p : m.mesh.positions) given.insert(key_of(p));
        for (const glm::vec3& p : lod.positions)
            if (!given.count(key_of(p))) __builtin_trap();
    } catch (const stone::Error&) {
    }
    return 0;
}
