// The one argument parser of stonelab and stonelab-cli: CLI11, with the value rules both share
// (strict numbers, WxH, X,Y,Z) and their exit codes. A malformed value is a CLI::ParseError whose
// message names the option, what it expects and what was given.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <glm/vec3.hpp>
#include <string>

namespace app {

// 0 success (and --help, --version), 1 a failure while running, 2 a usage error.
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// A float that is the whole text and finite (CLI11's own conversion takes "nan" and "inf").
inline float parse_number(const std::string& flag, const std::string& text) {
    float v = 0.0f;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v))
        throw CLI::ValidationError(flag, "expects a finite number (got '" + text + "')");
    return v;
}

// A finite number from lo to hi.
inline float parse_number(const std::string& flag, const std::string& text, float lo, float hi) {
    const float v = parse_number(flag, text);
    if (!(v >= lo && v <= hi)) {
        char range[64];
        std::snprintf(range, sizeof range, "from %g to %g", double(lo), double(hi));
        throw CLI::ValidationError(
            flag, std::string("expects a number ") + range + " (got '" + text + "')");
    }
    return v;
}

inline int parse_int(const std::string& flag, const std::string& text, int lo, int hi) {
    int v = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end || v < lo || v > hi)
        throw CLI::ValidationError(flag, "expects an integer from " + std::to_string(lo) + " to " +
                                             std::to_string(hi) + " (got '" + text + "')");
    return v;
}

// --flag N: an integer from lo to hi.
inline CLI::Option* add_int(CLI::App& app, const std::string& flag, int& value, int lo, int hi,
                            const std::string& help) {
    return app
        .add_option_function<std::string>(
            flag,
            [&value, flag, lo, hi](const std::string& s) { value = parse_int(flag, s, lo, hi); },
            help)
        ->type_name("N");
}

// --flag X: a finite number from lo to hi.
inline CLI::Option* add_number(CLI::App& app, const std::string& flag, float& value, float lo,
                               float hi, const std::string& help) {
    return app
        .add_option_function<std::string>(
            flag,
            [&value, flag, lo, hi](const std::string& s) { value = parse_number(flag, s, lo, hi); },
            help)
        ->type_name("X");
}

// "WxH", each side from 1 to maxSide.
inline void parse_size(const std::string& flag, const std::string& text, int& width, int& height,
                       int maxSide) {
    const std::size_t x = text.find('x');
    if (x == std::string::npos)
        throw CLI::ValidationError(flag, "expects WxH (got '" + text + "')");
    width = parse_int(flag, text.substr(0, x), 1, maxSide);
    height = parse_int(flag, text.substr(x + 1), 1, maxSide);
}

// --flag WxH, each side from 1 to maxSide.
inline CLI::Option* add_size(CLI::App& app, const std::string& flag, int& width, int& height,
                             int maxSide, const std::string& help) {
    return app
        .add_option_function<std::string>(
            flag,
            [&width, &height, flag, maxSide](const std::string& s) {
                parse_size(flag, s, width, height, maxSide);
            },
            help)
        ->type_name("WxH");
}

// "X,Y,Z" of finite numbers.
inline glm::vec3 parse_vec3(const std::string& flag, const std::string& text) {
    glm::vec3 v(0.0f);
    std::size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = text.find(',', start);
        if ((i < 2) != (comma != std::string::npos))
            throw CLI::ValidationError(flag, "expects X,Y,Z (got '" + text + "')");
        v[i] = parse_number(flag, text.substr(start, comma == std::string::npos ? std::string::npos
                                                                                : comma - start));
        start = comma + 1;
    }
    return v;
}

// Parses argv into `app`: --help and --version print and give 0; no arguments print the help on
// stderr, and a usage error one "error: ..." line naming the command's --help, and give
// kExitUsage. Returns -1 when the command is to run.
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
    const bool takesCommands = !app.get_subcommands({}).empty();
    if (argc < 2 && takesCommands) {
        std::fputs(app.help().c_str(), stderr);
        return kExitUsage;
    }
    try {
        app.parse(argc, argv);
        return -1;
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::string command = app.get_name();
        for (const CLI::App* sub : app.get_subcommands()) command += " " + sub->get_name();
        if (takesCommands && app.get_subcommands().empty() && argv[1][0] != '-')
            std::fprintf(stderr, "error: unknown command '%s' (see %s --help)\n", argv[1],
                         command.c_str());
        else
            std::fprintf(stderr, "error: %s (see %s --help)\n", e.what(), command.c_str());
        return kExitUsage;
    }
}

// An App whose options keep the last of repeated values (a later --size wins), as both binaries'
// options always have.
inline void take_last_values(CLI::App& app) {
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

}  // namespace app
