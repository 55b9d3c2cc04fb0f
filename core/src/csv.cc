#include "radcam/core/csv.h"

#include <cerrno>
#include <cmath>
#include <sstream>

#include "radcam/core/error.h"

namespace radcam {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string field =
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    // Surrounding spaces are tolerated; inner ones are part of the value.
    const std::size_t b = field.find_first_not_of(" \t");
    const std::size_t e = field.find_last_not_of(" \t");
    fields.push_back(b == std::string::npos ? "" : field.substr(b, e - b + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

CsvTable CsvTable::Read(const std::string& path) { return Parse(ReadWholeFile(path), path); }

CsvTable CsvTable::Parse(const std::string& text, const std::string& name) {
  CsvTable t;
  t.name_ = name;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string> fields = Split(line);
    if (t.header_.empty()) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].empty())
          throw Error(name + ":" + std::to_string(number) + ": column " + std::to_string(i + 1) +
                      " has no name");
        for (std::size_t k = 0; k < i; ++k) {
          if (fields[k] == fields[i])
            throw Error(name + ":" + std::to_string(number) + ": column '" + fields[i] +
                        "' appears twice");
        }
      }
      t.header_ = std::move(fields);
      continue;
    }
    if (fields.size() != t.header_.size()) {
      throw Error(name + ":" + std::to_string(number) + ": " + std::to_string(fields.size()) +
                  " fields, the header has " + std::to_string(t.header_.size()));
    }
    t.rows_.push_back(std::move(fields));
    t.lines_.push_back(number);
  }
  if (t.header_.empty()) throw Error(name + ": empty file, expected a header row");
  return t;
}

int CsvTable::Column(const std::string& column) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == column) return static_cast<int>(i);
  }
  return -1;
}

void CsvTable::CheckColumns(const std::vector<std::string>& required,
                            const std::vector<std::string>& known) const {
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  for (const auto& h : header_) {
    bool ok = false;
    for (const auto& k : known) ok = ok || k == h;
    if (!ok) throw Error(name_ + ":1: unknown column '" + h + "' (known: " + list + ")");
  }
  for (const auto& r : required) {
    if (Column(r) < 0) throw Error(name_ + ":1: missing column '" + r + "'");
  }
}

const std::string& CsvTable::Text(std::size_t row, int column) const { return rows_[row][column]; }

double CsvTable::Number(std::size_t row, int column) const {
  const std::string& s = rows_[row][column];
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
    throw Error(name_ + ":" + std::to_string(lines_[row]) + ": column '" + header_[column] +
                "': expected a finite number, got '" + s + "'");
  }
  return v;
}

long long CsvTable::Integer(std::size_t row, int column) const {
  const std::string& s = rows_[row][column];
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) {
    throw Error(name_ + ":" + std::to_string(lines_[row]) + ": column '" + header_[column] +
                "': expected an integer, got '" + s + "'");
  }
  return v;
}

}  // namespace radcam
