#pragma once

// Whole-file reads and writes with errors that name the path: the one place radcam's rooms read
// a file into memory or replace one.

#include <cstddef>
#include <string>
#include <vector>

namespace radcam {

// The file's bytes. Throws radcam::Error "PATH: cannot open: REASON" (or "cannot read").
std::string ReadWholeFile(const std::string& path);

// The last max_chars characters of a file ("..." before them when cut), trailing blanks and
// newlines dropped: a log's end for an error message. "" when the file cannot be read.
std::string ReadFileTail(const std::string& path, std::size_t max_chars);

// Writes bytes to `path` through a temporary file in the same folder and a rename, so that a
// reader never sees a half-written file. Throws radcam::Error naming the path (disk full, ...).
void WriteFileAtomically(const std::string& path, const std::string& bytes);

// Letters, digits, '-', '_' and '.': a name that is safe as a file name and in a message.
bool IsPlainName(const std::string& name);

// The names (stems) of a folder's *.yaml files, sorted: what a room ships (scenarios, suites,
// plans). Empty when the folder cannot be read.
std::vector<std::string> YamlNamesIn(const std::string& folder);

// A file's path, or a shipped name's FOLDER/NAME.yaml. Throws radcam::Error "WHAT 'X' is neither
// a file nor a KIND WHAT (the names)" for anything else, e.g. ("suite", "built-in").
std::string FileOrShipped(const std::string& name_or_path, const std::string& folder,
                          const std::string& what, const std::string& kind);

}  // namespace radcam
