#include "host.h"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>
#if defined(__linux__)
#include <sched.h>
#endif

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

double memset_together_ms(std::size_t bytes, int threads, int repeats) {
    if (threads < 2) return memset_ms(bytes, repeats);
    repeats = std::max(repeats, 1);
    // Written once beforehand, as memset_ms's buffer: page faults are not counted.
    std::vector<std::vector<unsigned char>> buffers(std::size_t(threads),
                                                    std::vector<unsigned char>(bytes, 1));
    // [round][thread]; round 0 is untimed (every thread started and its buffer in place).
    std::vector<std::vector<double>> ms(std::size_t(repeats) + 1,
                                        std::vector<double>(std::size_t(threads)));
    std::barrier sync(threads);
    const auto run = [&](int t) {
        unsigned char* data = buffers[std::size_t(t)].data();
        for (int round = 0; round <= repeats; ++round) {
            sync.arrive_and_wait();
            const auto start = std::chrono::steady_clock::now();
            std::memset(data, round, bytes);
            asm volatile("" : : "r"(data) : "memory");  // the writes are kept, as in memset_ms
            ms[std::size_t(round)][std::size_t(t)] =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
        }
    };
    std::vector<std::thread> others;
    for (int t = 1; t < threads; ++t) others.emplace_back(run, t);
    run(0);
    for (std::thread& t : others) t.join();
    std::vector<double> slowest;
    for (std::size_t round = 1; round < ms.size(); ++round)
        slowest.push_back(*std::max_element(ms[round].begin(), ms[round].end()));
    std::sort(slowest.begin(), slowest.end());
    return slowest[slowest.size() / 2];
}

double bandwidth_scaling(double aloneMs, double togetherMs, int threads) {
    if (threads < 2 || !(aloneMs > 0.0) || !(togetherMs > 0.0)) return 1.0;
    return double(threads) * aloneMs / togetherMs;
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

namespace {

// About a third of a millisecond of arithmetic on one core: eight independent float chains,
// enough to keep its floating-point units busy (so that a neighbour sharing them shows, as well as
// the core's clock), and an integer hash.
double arithmetic_ms() {
    constexpr int kSteps = 200000, kChains = 8;
    const auto start = std::chrono::steady_clock::now();
    float chain[kChains];
    for (int k = 0; k < kChains; ++k) chain[k] = float(k + 1);
    std::uint32_t h = 2166136261u;
    for (int i = 0; i < kSteps; ++i) {
        for (int k = 0; k < kChains; ++k) chain[k] = chain[k] * 0.9999991f + 1e-6f * float(k + 1);
        h = (h ^ std::uint32_t(i)) * 16777619u;
    }
    // The results are kept: they escape to memory the compiler cannot see through.
    asm volatile("" : : "r"(h), "r"(chain) : "memory");
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

}  // namespace

std::vector<CpuSpeed> cpu_speeds() {
    std::vector<CpuSpeed> speeds;
#if defined(__linux__)
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return speeds;
    constexpr int kRuns = 9;
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
        if (!CPU_ISSET(cpu, &allowed)) continue;
        double ms = -1.0;
        // A thread of its own, pinned (0: the calling thread), so this one's CPUs stay as they
        // were.
        std::thread probe([&] {
            cpu_set_t one;
            CPU_ZERO(&one);
            CPU_SET(cpu, &one);
            if (sched_setaffinity(0, sizeof one, &one) != 0) return;
            arithmetic_ms();  // the core up to speed
            std::vector<double> runs;
            for (int i = 0; i < kRuns; ++i) runs.push_back(arithmetic_ms());
            std::sort(runs.begin(), runs.end());
            ms = runs[runs.size() / 2];
        });
        probe.join();
        if (ms > 0.0) speeds.push_back({cpu, ms});
    }
#endif
    return speeds;
}

double slowest_over_fastest(const std::vector<CpuSpeed>& speeds) {
    if (speeds.empty()) return 1.0;
    const auto [fastest, slowest] =
        std::minmax_element(speeds.begin(), speeds.end(),
                            [](const CpuSpeed& x, const CpuSpeed& y) { return x.ms < y.ms; });
    return slowest->ms / fastest->ms;
}

std::string describe(const std::vector<CpuSpeed>& speeds) {
    if (speeds.empty()) return "not measured";
    std::string out;
    char cell[64];
    for (const CpuSpeed& s : speeds) {
        std::snprintf(cell, sizeof cell, "%scpu%d %.3f ms", out.empty() ? "" : ", ", s.cpu, s.ms);
        out += cell;
    }
    std::snprintf(cell, sizeof cell, ": the slowest %.2fx the fastest",
                  slowest_over_fastest(speeds));
    return out + cell;
}

nlohmann::json to_json(const std::vector<CpuSpeed>& speeds) {
    nlohmann::json array = nlohmann::json::array();
    for (const CpuSpeed& s : speeds) array.push_back({{"cpu", s.cpu}, {"ms", s.ms}});
    return array;
}

std::vector<CpuSpeed> cpu_speeds_from_json(const nlohmann::json& array) {
    std::vector<CpuSpeed> speeds;
    for (const nlohmann::json& s : array) speeds.push_back({s["cpu"], s["ms"]});
    return speeds;
}

}  // namespace app
