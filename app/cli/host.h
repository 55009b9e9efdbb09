// Where a benchmark ran: the CPU, the compiler that built this binary, and a bandwidth probe
// timed in the same process, so every figure carries its own floor.
#pragma once

#include <cstddef>
#include <string>

namespace app {

struct Host {
    std::string cpu;       // /proc/cpuinfo's model name, family and model ("unknown" if none)
    std::string vendor;    // vendor_id: GenuineIntel, AuthenticAMD, ...
    std::string compiler;  // of this binary
};

Host host();

// Median milliseconds of memset over a buffer of `bytes` (written once beforehand, so page
// faults are not counted), over `repeats` runs.
double memset_ms(std::size_t bytes, int repeats = 31);

}  // namespace app
