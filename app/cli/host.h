// Where a benchmark ran: the CPU, the compiler that built this binary, a bandwidth probe and a
// core-to-core latency probe timed in the same process, so every figure carries its own floor.
#pragma once

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace app {

struct Host {
    std::string cpu;       // /proc/cpuinfo's model name, family and model ("unknown" if none)
    std::string vendor;    // vendor_id: GenuineIntel, AuthenticAMD, ...
    std::string compiler;  // of this binary
};

Host host();

// "CPU: <cpu> (<vendor>). Built by <compiler>.": how a report says where it ran.
std::string describe(const Host& h);

// The threads a render with RenderSettings::threads = `requested` runs on (0 or less: one per
// hardware thread, as the renderer's pool counts them).
int threads_used(int requested);

// Median milliseconds of memset over a buffer of `bytes` (written once beforehand, so page
// faults are not counted), over `repeats` runs.
double memset_ms(std::size_t bytes, int repeats = 31);

// The same memset on `threads` threads at once, each over a buffer of `bytes` of its own, the
// threads started together each round (median over `repeats` rounds of the round's slowest
// thread's ms). Against memset_ms(bytes), how much memory bandwidth the other threads add: a
// virtual machine's CPUs may share one path to memory (with each other and with other guests),
// and a stage that streams memory then gains little from more threads. memset_ms's figure for
// one thread.
double memset_together_ms(std::size_t bytes, int threads, int repeats = 15);

// The bytes a second that `threads` threads write at once over what one writes alone, from the
// two timings above (1 for one thread or an untimed probe).
double bandwidth_scaling(double aloneMs, double togetherMs, int threads);

// Median nanoseconds for two threads to hand one cache line there and back, over batches of
// round trips: what each hand-over between the renderer's threads costs at least (a virtual
// machine's two CPUs may share a core's caches or sit on different dies, and the host may move
// them). 0 when the machine runs one thread at a time or the other thread does not answer.
double core_round_trip_ns();

// The same fixed arithmetic timed on each CPU this process may run on, a thread pinned to each in
// turn (median ms of several runs): a virtual machine's CPUs need not be equally fast (the host
// may give one of them a core that another guest shares), and a frame split between two threads
// waits for the slower. Empty where threads cannot be pinned (outside Linux, or refused).
struct CpuSpeed {
    int cpu;
    double ms;
};
std::vector<CpuSpeed> cpu_speeds();

// The slowest CPU's time over the fastest's (1 for one CPU or none).
double slowest_over_fastest(const std::vector<CpuSpeed>& speeds);

// "cpu0 0.412 ms, cpu1 0.611 ms: the slowest 1.48x the fastest", or "not measured".
std::string describe(const std::vector<CpuSpeed>& speeds);

// The reports' `cpu_probe_ms`: an array of {"cpu", "ms"}, and back.
nlohmann::json to_json(const std::vector<CpuSpeed>& speeds);
std::vector<CpuSpeed> cpu_speeds_from_json(const nlohmann::json& array);

}  // namespace app
