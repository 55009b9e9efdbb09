// Command-line value parsing shared by stonelab and stonelab-cli: strict (the whole text must be
// the number) with a message that names the flag, the range and what was given.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

#include "stone/model/error.h"

namespace app {

inline int parse_int(const std::string& flag, const std::string& text, int lo, int hi) {
    int v = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end || v < lo || v > hi)
        throw stone::Error(flag + " expects an integer from " + std::to_string(lo) + " to " +
                           std::to_string(hi) + " (got '" + text + "')");
    return v;
}

inline float parse_number(const std::string& flag, const std::string& text) {
    float v = 0.0f;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v))
        throw stone::Error(flag + " expects a finite number (got '" + text + "')");
    return v;
}

// "WxH", each side from 1 to maxSide.
inline void parse_size(const std::string& flag, const std::string& text, int& w, int& h,
                       int maxSide = 16384) {
    const std::size_t x = text.find('x');
    if (x == std::string::npos) throw stone::Error(flag + " expects WxH (got '" + text + "')");
    w = parse_int(flag, text.substr(0, x), 1, maxSide);
    h = parse_int(flag, text.substr(x + 1), 1, maxSide);
}

}  // namespace app
