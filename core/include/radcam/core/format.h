#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace radcam {

// A number as it should appear in a message or a generated file: enough digits to find it in
// the file it came from.
inline std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

// FNV-1a: a stable 64-bit hash of a text (ids, job fingerprints), the same on every platform.
inline std::uint64_t HashText(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace radcam
