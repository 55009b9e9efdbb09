// `stonelab-cli soak`: renders many frames while changing every parameter at random, extremes
// included, and fails on a crash, a NaN or Inf in any buffer, or resident memory that keeps
// growing after warm-up.
#pragma once

#include <string>
#include <vector>

int run_soak(const std::vector<std::string>& args);
