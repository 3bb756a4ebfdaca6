// json_number.hpp — a double as the project's JSON reports write it: 9 significant
// digits (%.9g, round-trips a float and is stable across runs), null when not finite
// (JSON has no NaN or infinity).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace cov {

inline std::string json_number(double v) {
    if (!std::isfinite(v))
        return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

} // namespace cov
