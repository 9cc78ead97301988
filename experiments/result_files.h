// Writing result files atomically (temp file + rename, so an interrupted
// run never leaves a half-written file that looks whole). JSON files:
// json_files.h.
#pragma once

#include <string>
#include <string_view>

namespace coverwalk {

// Writes `content` to `path + ".tmp.<pid>"` and renames it over `path`.
// Throws InputError naming the file when it cannot be written (the
// temporary file is removed).
void WriteFileAtomically(const std::string& path, std::string_view content);

// The whole file; InputError "<path>: cannot open the file (it is missing
// or not readable)" or "<path>: cannot read the file".
std::string ReadFileToString(const std::string& path);

// Creates `dir` (and its parents) if missing; InputError naming it when it
// cannot be created or is not a directory.
void EnsureDirectory(const std::string& dir);

}  // namespace coverwalk
