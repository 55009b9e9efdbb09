// `stonelab-cli soak`: renders many frames while changing every parameter at random, extremes
// included, and fails on a crash, a NaN or Inf in any buffer, or resident memory that keeps
// growing after warm-up.
#pragma once

namespace app {

struct SoakCommand {
    int frames = 10000, maxWidth = 160, maxHeight = 120, seed = 1;
    bool checkMemory = true;
};

// Returns the exit status.
int run_soak(const SoakCommand& c);

}  // namespace app
