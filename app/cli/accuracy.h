// `stonelab-cli accuracy`: the speed/accuracy ladder measured. Each rung (a preset, or the
// balanced preset with one setting changed) renders three scenes; its median time and its error
// against the reference renderer (PSNR, maximum error, mean FLIP) go into a Markdown table, a
// JSON report, a time-against-error plot per scene with the Pareto front marked, and a FLIP
// heatmap per rung and scene.
#pragma once

#include <string>

namespace app {

struct AccuracyCommand {
    std::string outDir = "accuracy";
    std::string modelPath = "/usr/share/assimp/models/OBJ/spider.obj";
    bool asJson = false;
    int width = 640, height = 360, frames = 3, rounds = 7, threads = 0;
};

// Returns the exit status.
int run_accuracy(const AccuracyCommand& c);

}  // namespace app
