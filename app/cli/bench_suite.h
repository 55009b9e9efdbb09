// `stonelab-cli bench-suite`: the benchmark report (`make bench`). Each case runs as its own
// `stonelab-cli bench --json` process so its peak memory is its own.
#pragma once

#include <string>
#include <vector>

// `self` is this executable; `args` the options after the subcommand. Returns the exit status.
int run_bench_suite(const std::string& self, const std::vector<std::string>& args);
