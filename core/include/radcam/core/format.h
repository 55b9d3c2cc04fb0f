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

// A number with a fixed count of decimals, for tables and reports ("2.35").
inline std::string FormatFixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

// Text as one /bin/sh word: single-quoted, an embedded ' written as '\''.
inline std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// FNV-1a: a stable 64-bit hash of a text (ids, job fingerprints), the same on every platform.
inline std::uint64_t HashText(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace radcam
