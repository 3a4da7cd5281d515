// Write-then-rename: an output file that exists is complete. Write to temp_path(p), then commit(p).
#pragma once
#include <filesystem>
#include <fstream>
#include <string>

namespace tamale {

inline std::filesystem::path temp_path(const std::filesystem::path& p) { return p.string() + ".tmp"; }

/// Renames temp_path(p) onto p (atomic on one file system); throws std::runtime_error naming the file on failure.
void commit_file(const std::filesystem::path& p);

/// Writes the whole text to p atomically.
void write_text_file(const std::filesystem::path& p, const std::string& text);

}  // namespace tamale
