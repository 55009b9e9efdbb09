// `stonelab-cli bench-suite`: the benchmark report (`make bench`). Each case runs as its own
// `stonelab-cli bench --json` process so its peak memory is its own.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace app {

struct BenchSuiteCommand {
    CLI::App* command = nullptr;
    std::string outDir;
    bool quick = false;
};

void add_bench_suite(CLI::App& cli, BenchSuiteCommand& c);
// `self` is this executable. Returns the exit status.
int run_bench_suite(const std::string& self, const BenchSuiteCommand& c);

}  // namespace app
