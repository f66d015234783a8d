#pragma once
// Atomic file replacement: write to a temporary file in the same directory, fsync it, rename
// it over the target, fsync the directory. After a crash at any moment the target holds either
// its previous complete content or the new complete content.
#include <functional>
#include <string>

namespace shearjam {

// Writes bytes atomically to path. Throws std::runtime_error on failure (target untouched).
void write_file_atomic(const std::string& path, const std::string& bytes);

// For writers that need a file name (e.g. HDF5): writer(tmp_path) creates the temporary file,
// which is then fsynced and renamed over path.
void replace_file_atomic(const std::string& path,
                         const std::function<void(const std::string& tmp_path)>& writer);

} // namespace shearjam
