// A number as densa's CSV files write it: `digits` significant digits, and NaN (an undefined
// value, docs/model.md "Undefined values") as "NaN", which pandas, numpy and R read as missing.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace densa::io {

inline std::string csv_number(double v, int digits) {
  return std::isnan(v) ? std::string("NaN") : fmt::format("{:.{}g}", v, digits);
}

}  // namespace densa::io
