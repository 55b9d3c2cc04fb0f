#pragma once

#include <cstdio>
#include <string>

namespace radcam::detail {

// A number as it should appear in an error message: enough digits to find it in the file.
inline std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

}  // namespace radcam::detail
