#include "host.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <vector>

namespace app {

namespace {

// The value of the first "key : value" line of /proc/cpuinfo with that key.
std::string cpuinfo(const std::string& key) {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
        const std::size_t colon = line.find(':');
        if (colon == std::string::npos) continue;
        std::string name = line.substr(0, colon);
        name.erase(name.find_last_not_of(" \t") + 1);
        if (name != key) continue;
        const std::size_t value = line.find_first_not_of(" \t", colon + 1);
        return value == std::string::npos ? "" : line.substr(value);
    }
    return "unknown";
}

}  // namespace

Host host() {
#if defined(__clang__)
    const std::string compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
    const std::string compiler = std::string("gcc ") + __VERSION__;
#else
    const std::string compiler = "unknown";
#endif
    // Virtual machines may name only the line ("AMD EPYC"): the family and model tell which.
    const std::string cpu = cpuinfo("model name") + " (family " + cpuinfo("cpu family") +
                            ", model " + cpuinfo("model") + ")";
    return {cpu, cpuinfo("vendor_id"), compiler};
}

double memset_ms(std::size_t bytes, int repeats) {
    std::vector<unsigned char> buffer(bytes, 1);
    std::vector<double> ms;
    for (int i = 0; i < repeats; ++i) {
        const auto start = std::chrono::steady_clock::now();
        std::memset(buffer.data(), i, bytes);
        // The writes are kept: the buffer escapes to memory the compiler cannot see through.
        asm volatile("" : : "r"(buffer.data()) : "memory");
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

}  // namespace app
