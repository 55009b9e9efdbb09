// `stonelab-cli bench-suite`: the benchmark report (`make bench`). Each case runs as its own
// `stonelab-cli bench --json` process so its peak memory is its own.
#pragma once

#include <string>

namespace app {

struct BenchSuiteCommand {
    std::string outDir;
    bool quick = false;
};

// `self` is this executable. Returns the exit status.
int run_bench_suite(const std::string& self, const BenchSuiteCommand& c);

}  // namespace app
