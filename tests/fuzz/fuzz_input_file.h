// The loaders under test read paths; the fuzz input goes to a per-process temporary file first.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "stone/assets/mesh_io.h"
#include "stone/model/error.h"

namespace stone::fuzz {

inline std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& ext) {
    const std::string path = "/tmp/stone-fuzz-" + std::to_string(getpid()) + ext;
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    return path;
}

// The mesh loaders' target: the input as a file of extension `ext`, loaded and validated; a
// stone::Error is the expected outcome of bad input, anything else reaches the fuzzer.
inline void load_mesh_input(const std::uint8_t* data, std::size_t size, const std::string& ext) {
    const std::string path = write_input(data, size, ext);
    try {
        const LoadedMesh m = load_mesh(path);
        validate_mesh(m.mesh);
    } catch (const Error&) {
    }
    std::remove(path.c_str());
}

}  // namespace stone::fuzz
