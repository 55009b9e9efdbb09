// The loaders under test read paths; the fuzz input goes to a per-process temporary file first.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace stone::fuzz {

inline std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& ext) {
    const std::string path = "/tmp/stone-fuzz-" + std::to_string(getpid()) + ext;
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    return path;
}

}  // namespace stone::fuzz
