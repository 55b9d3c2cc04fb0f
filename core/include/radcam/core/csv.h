#pragma once

// Strict CSV for radcam's own tables (no quoting: numbers and plain names). Errors name the file,
// the line and the column.

#include <string>
#include <vector>

#include "radcam/core/file.h"  // WriteFileAtomically, which csv.h declared before

namespace radcam {

class CsvTable {
 public:
  // Reads a file with a header row. Throws radcam::Error when it cannot be read, has no header,
  // or a row has the wrong number of fields.
  static CsvTable Read(const std::string& path);
  static CsvTable Parse(const std::string& text, const std::string& name);

  const std::string& name() const { return name_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return rows_.size(); }
  // Index of a column, or -1.
  int Column(const std::string& column) const;
  // Throws unless every column is one of `known` and every one of `required` is present.
  void CheckColumns(const std::vector<std::string>& required,
                    const std::vector<std::string>& known) const;

  const std::string& Text(std::size_t row, int column) const;
  // A finite number; otherwise radcam::Error "FILE:LINE: column 'x_m': expected a finite number,
  // got 'nan'".
  double Number(std::size_t row, int column) const;
  long long Integer(std::size_t row, int column) const;
  int line(std::size_t row) const { return lines_[row]; }  // 1-based line in the file

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;
};

}  // namespace radcam
