#include "host.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <thread>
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

std::string describe(const Host& h) {
    return "CPU: " + h.cpu + " (" + h.vendor + "). Built by " + h.compiler + ".";
}

int threads_used(int requested) {
    return requested > 0 ? requested : int(std::max(1u, std::thread::hardware_concurrency()));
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

double core_round_trip_ns() {
    if (std::thread::hardware_concurrency() < 2) return 0.0;
    constexpr int kBatches = 9, kTrips = 2000;
    // The ball: odd when the probe has served, even when the other thread has returned it.
    alignas(64) std::atomic<std::uint32_t> ball{0};
    std::atomic<bool> stop{false};
    std::thread other([&] {
        for (std::uint32_t seen = 0; !stop.load(std::memory_order_relaxed);) {
            const std::uint32_t b = ball.load(std::memory_order_acquire);
            if (b != seen && (b & 1u)) {
                ball.store(b + 1, std::memory_order_release);
                seen = b + 1;
            }
        }
    });
    std::vector<double> ns;
    std::uint32_t next = 1;
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    for (int batch = 0; batch < kBatches; ++batch) {
        const auto start = std::chrono::steady_clock::now();
        bool answered = true;
        for (int i = 0; i < kTrips && answered; ++i, next += 2) {
            ball.store(next, std::memory_order_release);
            for (int spin = 1; ball.load(std::memory_order_acquire) != next + 1; ++spin)
                if (spin % 4096 == 0 && std::chrono::steady_clock::now() > giveUp) {
                    answered = false;
                    break;
                }
        }
        if (!answered) break;
        ns.push_back(
            std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start)
                .count() /
            kTrips);
    }
    stop.store(true, std::memory_order_relaxed);
    other.join();
    if (ns.size() < std::size_t(kBatches)) return 0.0;
    std::sort(ns.begin(), ns.end());
    return ns[ns.size() / 2];
}

}  // namespace app
