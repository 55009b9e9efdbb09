// Number formatting for reports (Markdown tables and plot labels).
#pragma once

#include <cstdio>
#include <string>

namespace app {

// `v` with exactly `decimals` digits after the point.
inline std::string fixed(double v, int decimals = 2) {
    char s[64];
    std::snprintf(s, sizeof s, "%.*f", decimals, v);
    return s;
}

}  // namespace app
