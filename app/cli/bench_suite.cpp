#include "bench_suite.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "format.h"
#include "host.h"
#include "stone/assets/file_io.h"
#include "stone/model/error.h"

namespace {

using nlohmann::json;
using stone::Error;

// A frame in which nothing is drawn: the camera looks away from the scene, nothing else on.
constexpr const char* kEmpty =
    "--eye 0,100,0 --target 0,0,0.01 --no-stars --no-texture --shading flat";

struct Case {
    std::string group;
    std::string name;
    std::string args;
    bool heavy = false;  // fewer frames
};

// `command`'s standard output; throws naming `what` when it fails.
std::string output_of(const std::string& command, const std::string& what) {
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw Error("cannot run " + command);
    std::string out;
    char buffer[4096];
    for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
    if (pclose(pipe) != 0) throw Error("benchmark case '" + what + "' failed: " + command);
    return out;
}

json run_case(const std::string& self, const Case& c, bool quick) {
    const int frames = quick ? 3 : (c.heavy ? 8 : 30);
    const int warmup = quick ? 1 : (c.heavy ? 1 : 3);
    const std::string cmd = "'" + self + "' bench --json --frames " + std::to_string(frames) +
                            " --warmup " + std::to_string(warmup) + " " + c.args;
    std::fprintf(stderr, "bench: %-10s %s\n", c.group.c_str(), c.name.c_str());
    json j = json::parse(output_of(cmd, c.name));
    j["group"] = c.group;
    j["name"] = c.name;
    j["args"] = c.args;
    return j;
}

// The cases drawn through OpenGL as well (the built-in scene in every model at 720p, the
// spheres), each CPU frame's anchor on this machine.
bool anchored(const json& r) {
    return (r["group"] == "builtin" && r["size"][0] == 1280) || r["group"] == "sphere" ||
           r["group"] == "triangles";
}

// The same case through OpenGL (bench --gl), into r["opengl_ms"]; false when there is no
// OpenGL to be had (the reason is then in `why`).
bool run_gl_case(const std::string& self, json& r, bool quick, std::string& why) {
    const bool heavy = r["triangles"].get<std::size_t>() >= 1000000;
    const std::string cmd = "'" + self + "' bench --gl --json --frames " +
                            std::to_string(quick ? 2 : (heavy ? 3 : 10)) + " --warmup 1 " +
                            r["args"].get<std::string>() + " 2>&1";
    std::fprintf(stderr, "bench: %-10s %s, OpenGL\n", r["group"].get<std::string>().c_str(),
                 r["name"].get<std::string>().c_str());
    try {
        const json gl = json::parse(output_of(cmd, r["name"].get<std::string>() + ", OpenGL"));
        r["opengl_ms"] = gl["median_ms"];
        r["opengl"] = gl["opengl"];
        return true;
    } catch (const std::exception& e) {
        why = e.what();
        return false;
    }
}

const char* const kModels[] = {"flat", "gouraud", "phong", "pbr"};
const char* const kSizes[] = {"640x360", "1280x720", "1920x1080", "3840x2160"};

// The cases the targets read (an empty frame, the built-in scene and the 1M sphere on 1 and on 2
// threads, the 100k sphere) run three times, at the start, the middle and the end of the suite,
// and their targets take the median of the three: the host's speed drifts over minutes, and one
// run can land in a slow spell. A speed-up is the median of the three runs' ratios, each of two
// runs one after the other.
std::vector<Case> target_runs(int round) {
    const std::string n = " #" + std::to_string(round);
    return {
        {"empty", "1280x720, 1 thread" + n, std::string(kEmpty) + " --size 1280x720 --threads 1"},
        {"threads", "1" + n, "--size 1280x720 --threads 1"},
        {"threads", "2" + n, "--size 1280x720 --threads 2"},
        {"target sphere", "100k sphere" + n, "--sphere 100000 --size 1280x720"},
        {"target 1M", "1 thread" + n, "--sphere 1000000 --size 1920x1080 --threads 1", true},
        {"target 1M", "2 threads" + n, "--sphere 1000000 --size 1920x1080 --threads 2", true}};
}

// Every case in the order run.
std::vector<Case> suite_cases() {
    std::vector<Case> cases = target_runs(1);
    for (const char* size : kSizes)
        for (const char* model : kModels)
            cases.push_back({"builtin", std::string(size) + " " + model,
                             std::string("--size ") + size + " --shading " + model,
                             std::string(size) == "3840x2160"});
    cases.push_back({"sphere", "100k sphere 1280x720 phong", "--sphere 100000 --size 1280x720"});
    cases.push_back(
        {"sphere", "1M sphere 1920x1080 phong", "--sphere 1000000 --size 1920x1080", true});
    for (const char* size : {"1280x720", "1920x1080"})
        for (const char* threads : {"1", "2"})
            cases.push_back({"floor", std::string(size) + ", " + threads + " thread(s)",
                             std::string(kEmpty) + " --size " + size + " --threads " + threads});
    for (const Case& c : target_runs(2)) cases.push_back(c);
    for (std::size_t n : {1000, 4000, 16000, 64000, 256000, 1000000, 4000000})
        cases.push_back({"triangles", std::to_string(n),
                         "--sphere " + std::to_string(n) + " --size 1280x720", n >= 1000000});
    for (const char* size : {"320x180", "640x360", "1280x720", "2560x1440"})
        cases.push_back({"pixels", size, std::string("--size ") + size});
    for (const Case& c : target_runs(3)) cases.push_back(c);
    return cases;
}

const json& find_case(const json& results, const std::string& group, const std::string& name) {
    for (const json& r : results)
        if (r["group"] == group && r["name"] == name) return r;
    throw Error("bench-suite: missing case " + group + "/" + name);
}

void write_header(std::ostream& md, const json& results, bool quick) {
    const json& first = results.front();
    md << "# Benchmark report\n\n"
       << app::describe({first["cpu"].get<std::string>(), first["vendor"].get<std::string>(),
                         first["compiler"].get<std::string>()})
       << "\n\nEvery figure is the median of "
       << (quick ? "3 frames" : "30 frames (8 for the heavy cases: 4K, 1M and 4M triangles)")
       << " after warm-up, in ms per whole frame (up to the 8-bit image), on this machine ("
       << find_case(results, "builtin", "1280x720 phong")["threads"].get<int>()
       << " threads unless stated).\n\n";
    // The host may move its CPUs between dies while the suite runs: the range shows it.
    std::vector<double> trips;
    for (const json& r : results)
        if (r.contains("core_round_trip_ns") && r["core_round_trip_ns"].get<double>() > 0.0)
            trips.push_back(r["core_round_trip_ns"]);
    std::sort(trips.begin(), trips.end());
    if (trips.empty())
        md << "Core-to-core round trip: not measured (one CPU).\n\n";
    else
        md << "Core-to-core round trip (two threads passing a cache line, each case's run): "
           << app::fixed(trips[trips.size() / 2], 0) << " ns median, "
           << app::fixed(trips.front(), 0) << "-" << app::fixed(trips.back(), 0)
           << " ns. Two-thread figures gain less from the second thread the longer it is.\n\n";
    // And may share one path to memory between its CPUs (and with other guests).
    std::vector<double> scalings;
    for (const json& r : results)
        if (r["threads"].get<int>() > 1 && r["memset_ms"].contains("floats_all_threads"))
            scalings.push_back(app::bandwidth_scaling(
                r["memset_ms"]["floats"], r["memset_ms"]["floats_all_threads"], r["threads"]));
    std::sort(scalings.begin(), scalings.end());
    if (!scalings.empty())
        md << "Memory bandwidth with every thread writing at once (memset of 16 B/px a thread, "
              "each case's run): the threads together wrote "
           << app::fixed(scalings[scalings.size() / 2], 2)
           << "x the bytes a second of one thread alone (median; "
           << app::fixed(scalings.front(), 2) << "-" << app::fixed(scalings.back(), 2)
           << "x). A stage bound by memory runs at most that much faster on the threads than on "
              "one.\n\n";
    // And may give one CPU a core that another guest shares, for a while.
    std::vector<double> spreads;
    for (const json& r : results)
        if (r.contains("cpu_probe_ms") && r["cpu_probe_ms"].size() >= 2)
            spreads.push_back(
                app::slowest_over_fastest(app::cpu_speeds_from_json(r["cpu_probe_ms"])));
    std::sort(spreads.begin(), spreads.end());
    if (!spreads.empty())
        md << "The same arithmetic pinned to each CPU (each case's run): the slowest CPU took "
           << app::fixed(spreads[spreads.size() / 2], 2) << "x the fastest's time (median; "
           << app::fixed(spreads.front(), 2) << "-" << app::fixed(spreads.back(), 2)
           << "x). Well above 1, a two-thread frame waits for the slower CPU.\n\n";
}

// A case's OpenGL time and CPU / OpenGL, as two more cells ("-" where not measured).
std::string gl_cells(const json& r) {
    if (!r.contains("opengl_ms")) return " | - | -";
    const double cpu = r["median_ms"], gl = r["opengl_ms"];
    return " | " + app::fixed(gl) + " | " + app::fixed(cpu / gl, 2);
}

// The floor, the built-in scene, the meshes, and the cost against triangles and pixels; the
// OpenGL anchor beside each case it ran for.
void write_tables(std::ostream& md, const json& results) {
    md << "## The floor: a frame in which nothing is drawn, and memset in the same process\n\n"
          "| case | empty frame | memset of its 8-bit image | memset of 16 B/px | frame / image "
          "memset |\n|---|---|---|---|---|\n";
    for (const json& r : results) {
        if (r["group"] != "floor") continue;
        const double image = r["memset_ms"]["image"], floats = r["memset_ms"]["floats"];
        md << "| " << r["name"].get<std::string>() << " | " << app::fixed(r["median_ms"], 3)
           << " | " << app::fixed(image, 3) << " | " << app::fixed(floats, 3) << " | "
           << app::fixed(r["median_ms"].get<double>() / image, 1) << "x |\n";
    }
    md << "\n";
    md << "## Built-in Stone Circle\n\n| size | flat | gouraud | phong | pbr | peak RSS MB "
          "|\n|---|---|---|---|---|---|\n";
    for (const char* size : kSizes) {
        md << "| " << size;
        double rss = 0.0;
        for (const char* model : kModels) {
            const json& r = find_case(results, "builtin", std::string(size) + " " + model);
            md << " | " << app::fixed(r["median_ms"].get<double>());
            rss = std::max(rss, r["peak_rss_mb"].get<double>());
        }
        md << " | " << app::fixed(rss, 0) << " |\n";
    }
    // The anchor at 720p: OpenGL's time per model, and the CPU's against it.
    const auto at720 = [&](const char* model) -> const json& {
        return find_case(results, "builtin", std::string("1280x720 ") + model);
    };
    if (at720("phong").contains("opengl_ms")) {
        md << "| 1280x720 OpenGL";
        for (const char* model : kModels) md << " | " << app::fixed(at720(model)["opengl_ms"]);
        md << " | |\n| 1280x720 CPU / OpenGL";
        for (const char* model : kModels)
            md << " | "
               << app::fixed(at720(model)["median_ms"].get<double>() /
                                 at720(model)["opengl_ms"].get<double>(),
                             2);
        md << " | |\n";
    }
    md << "\n## Meshes\n\n| case | triangles | median | min | max | vertex | setup | raster | peak "
          "RSS MB | OpenGL | CPU / OpenGL |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const json& r : results) {
        if (r["group"] != "sphere") continue;
        const json& st = r["stages_median_ms"];
        md << "| " << r["name"].get<std::string>() << " | " << r["triangles"].get<std::size_t>()
           << " | " << app::fixed(r["median_ms"]) << " | " << app::fixed(r["min_ms"]) << " | "
           << app::fixed(r["max_ms"]) << " | " << app::fixed(st["vertex"]) << " | "
           << app::fixed(st["setup"]) << " | " << app::fixed(st["raster"]) << " | "
           << app::fixed(r["peak_rss_mb"], 0) << gl_cells(r) << " |\n";
    }
    md << "\n## Cost against triangle count (sphere, 1280x720, Phong)\n\n"
          "| triangles | median ms | ms per million triangles | vertex | setup | raster | peak RSS "
          "MB | OpenGL | CPU / OpenGL |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    for (const json& r : results) {
        if (r["group"] != "triangles") continue;
        const double tris = double(r["triangles"].get<std::size_t>());
        const json& st = r["stages_median_ms"];
        md << "| " << r["triangles"].get<std::size_t>() << " | " << app::fixed(r["median_ms"])
           << " | " << app::fixed(r["median_ms"].get<double>() / (tris / 1e6)) << " | "
           << app::fixed(st["vertex"]) << " | " << app::fixed(st["setup"]) << " | "
           << app::fixed(st["raster"]) << " | " << app::fixed(r["peak_rss_mb"], 0) << gl_cells(r)
           << " |\n";
    }
    md << "\n## Cost against pixel count (built-in scene, Phong)\n\n"
          "| size | pixels | pixels shaded | median ms | ns per pixel |\n|---|---|---|---|---|\n";
    for (const json& r : results) {
        if (r["group"] != "pixels") continue;
        const double pixels = double(r["size"][0].get<int>()) * r["size"][1].get<int>();
        md << "| " << r["name"].get<std::string>() << " | " << std::size_t(pixels) << " | "
           << r["pixels_shaded"].get<std::size_t>() << " | " << app::fixed(r["median_ms"]) << " | "
           << app::fixed(r["median_ms"].get<double>() * 1e6 / pixels) << " |\n";
    }
}

// Which OpenGL the anchor beside the cases ran on, or why there is none.
void write_gl_anchor(std::ostream& md, const json& results, const std::string& noGl) {
    md << "OpenGL anchor (bench --gl, the same scene and size, each frame read back): ";
    std::string name;
    for (const json& r : results)
        if (r.contains("opengl")) name = r["opengl"];
    if (name.empty())
        md << "not measured: " << (noGl.empty() ? std::string("no case ran") : noGl) << ".\n\n";
    else
        md << name << (noGl.empty() ? "" : "; stopped early: " + noGl) << ".\n\n";
}

struct Target {
    std::string what;
    double measured;
    double limit;
    bool atLeast;  // measured must be >= limit (else <=)
    std::string unit;
};

// The targets' cases (three runs each) as a table, and the targets they are measured against.
std::vector<Target> measure_targets(std::ostream& md, const json& results) {
    const auto find = [&](const std::string& group, const std::string& name) -> const json& {
        return find_case(results, group, name);
    };
    // The median of a target case's three runs, and the runs as "a / b / c".
    const auto of_runs = [&](const std::string& group, const std::string& name) {
        std::vector<double> v;
        std::string runs;
        for (int round = 1; round <= 3; ++round) {
            v.push_back(find(group, name + " #" + std::to_string(round))["median_ms"]);
            runs += (round > 1 ? " / " : "") + app::fixed(v.back());
        }
        std::sort(v.begin(), v.end());
        return std::make_pair(v[1], runs);
    };
    const auto [empty, emptyRuns] = of_runs("empty", "1280x720, 1 thread");
    // The empty frame against its own process's memset, median of the three runs.
    std::vector<double> emptyRatios;
    for (int round = 1; round <= 3; ++round) {
        const json& r = find("empty", "1280x720, 1 thread #" + std::to_string(round));
        emptyRatios.push_back(r["median_ms"].get<double>() / r["memset_ms"]["image"].get<double>());
    }
    std::sort(emptyRatios.begin(), emptyRatios.end());
    // The median over the rounds of the 1-thread run's time over the 2-thread run's, and the
    // ratios as "a / b / c".
    const auto speed_up = [&](const std::string& group, const std::string& one,
                              const std::string& two) {
        std::vector<double> v;
        std::string runs;
        for (int round = 1; round <= 3; ++round) {
            const std::string n = " #" + std::to_string(round);
            v.push_back(find(group, one + n)["median_ms"].get<double>() /
                        find(group, two + n)["median_ms"].get<double>());
            runs += (round > 1 ? " / " : "") + app::fixed(v.back()) + "x";
        }
        std::sort(v.begin(), v.end());
        return std::make_pair(v[1], runs);
    };
    const auto [one, oneRuns] = of_runs("threads", "1");
    const auto [two, twoRuns] = of_runs("threads", "2");
    const auto [sphere, sphereRuns] = of_runs("target sphere", "100k sphere");
    const auto [millionOne, millionOneRuns] = of_runs("target 1M", "1 thread");
    const auto [million, millionRuns] = of_runs("target 1M", "2 threads");
    const auto [builtinUp, builtinUpRuns] = speed_up("threads", "1", "2");
    const auto [millionUp, millionUpRuns] = speed_up("target 1M", "1 thread", "2 threads");
    double millionRss = 0.0;  // the most of the three 2-thread runs
    for (int round = 1; round <= 3; ++round)
        millionRss = std::max(
            millionRss,
            find("target 1M", "2 threads #" + std::to_string(round))["peak_rss_mb"].get<double>());
    md << "\n## Targets' cases, three runs each (start, middle and end of the suite)\n\n"
          "| case | median of the runs | runs |\n|---|---|---|\n"
       << "| empty 1280x720, 1 thread | " << app::fixed(empty, 3) << " ms | " << emptyRuns << " |\n"
       << "| built-in 1280x720 Phong, 1 thread | " << app::fixed(one) << " ms | " << oneRuns
       << " |\n"
       << "| built-in 1280x720 Phong, 2 threads | " << app::fixed(two) << " ms | " << twoRuns
       << " |\n"
       << "| built-in, 2 threads vs 1 (each run's pair) | " << app::fixed(builtinUp) << "x | "
       << builtinUpRuns << " |\n"
       << "| 100k sphere 1280x720 Phong | " << app::fixed(sphere) << " ms | " << sphereRuns
       << " |\n"
       << "| 1M sphere 1920x1080 Phong, 1 thread | " << app::fixed(millionOne) << " ms | "
       << millionOneRuns << " |\n"
       << "| 1M sphere 1920x1080 Phong, 2 threads | " << app::fixed(million) << " ms | "
       << millionRuns << " |\n"
       << "| 1M sphere, 2 threads vs 1 (each run's pair) | " << app::fixed(millionUp) << "x | "
       << millionUpRuns << " |\n";
    // The sphere's limit is the vendor's: the target was set where each host stood against
    // llvmpipe (Intel's host has much less memory bandwidth).
    const bool intel = results.front()["vendor"] == "GenuineIntel";
    return {
        {"empty 1280x720 frame, 1 thread, against the memset of its image", emptyRatios[1], 3.0,
         false, "x"},
        {"built-in 1280x720 Phong, 2 threads", two, 4.0, false, "ms"},
        {std::string("100k sphere 1280x720 Phong, 2 threads (") + (intel ? "Intel" : "other") +
             " host)",
         sphere, intel ? 6.0 : 4.5, false, "ms"},
        {"1M triangles 1920x1080, 2 threads", million, 40.0, false, "ms"},
        {"1M triangles peak RSS", millionRss, 400.0, false, "MB"},
        {"1M triangles, 2 threads vs 1 speed-up", millionUp, 1.8, true, "x"},
        {"built-in, 2 threads vs 1 speed-up", builtinUp, 1.8, true, "x"},
    };
}

// The targets table; returns the targets as JSON.
json write_targets(std::ostream& md, const std::vector<Target>& targets) {
    md << "\n## Targets\n\n| target | limit | measured | met |\n|---|---|---|---|\n";
    json targetJson = json::array();
    for (const Target& t : targets) {
        const bool met = t.atLeast ? t.measured >= t.limit : t.measured <= t.limit;
        md << "| " << t.what << " | " << (t.atLeast ? ">= " : "<= ") << app::fixed(t.limit, 1)
           << " " << t.unit << " | " << app::fixed(t.measured) << " " << t.unit << " | "
           << (met ? "yes" : "**no**") << " |\n";
        targetJson.push_back({{"target", t.what},
                              {"limit", t.limit},
                              {"measured", t.measured},
                              {"unit", t.unit},
                              {"met", met}});
    }

    return targetJson;
}

}  // namespace

int app::run_bench_suite(const std::string& self, const BenchSuiteCommand& c) {
    std::filesystem::create_directories(c.outDir);
    json results = json::array();
    for (const Case& benchCase : suite_cases())
        results.push_back(run_case(self, benchCase, c.quick));
    // The OpenGL anchor, after the CPU cases (llvmpipe's threads would share the cores with
    // them), when a display is there.
    std::string noGl = "no display (DISPLAY is not set)";
    const char* display = std::getenv("DISPLAY");
    if (display && *display) {
        noGl.clear();
        for (json& r : results)
            if (anchored(r) && !run_gl_case(self, r, c.quick, noGl)) break;
    }

    std::ostringstream md;
    write_header(md, results, c.quick);
    write_gl_anchor(md, results, noGl);
    write_tables(md, results);
    const json targets = write_targets(md, measure_targets(md, results));

    const std::string mdPath = c.outDir + "/report.md", jsonPath = c.outDir + "/report.json";
    const json& first = results.front();
    stone::write_file(mdPath, md.str());
    stone::write_file(jsonPath, json{{"cpu", first["cpu"]},
                                     {"vendor", first["vendor"]},
                                     {"compiler", first["compiler"]},
                                     {"cases", results},
                                     {"targets", targets}}
                                        .dump(2) +
                                    "\n");
    std::fputs(md.str().c_str(), stdout);
    std::printf("\nwrote %s and %s\n", mdPath.c_str(), jsonPath.c_str());
    return 0;
}
