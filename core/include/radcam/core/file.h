#pragma once

// Whole-file reads and writes with errors that name the path: the one place radcam's rooms read
// a file into memory or replace one.

#include <cstddef>
#include <string>

namespace radcam {

// The file's bytes. Throws radcam::Error "PATH: cannot open: REASON" (or "cannot read").
std::string ReadWholeFile(const std::string& path);

// The last max_chars characters of a file ("..." before them when cut), trailing blanks and
// newlines dropped: a log's end for an error message. "" when the file cannot be read.
std::string ReadFileTail(const std::string& path, std::size_t max_chars);

// Writes bytes to `path` through a temporary file in the same folder and a rename, so that a
// reader never sees a half-written file. Throws radcam::Error naming the path (disk full, ...).
void WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace radcam
