// Per-process scratch directories for the render tests: ctest runs tests side by side, so each process works in its
// own directory, removed when the process ends.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace tamale::test {

/// temp/<prefix><pid>: this process's scratch directory (not created here).
inline std::filesystem::path scratch_root(const std::string& prefix) {
  return std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
}

/// Registers (before the tests run) the removal of scratch_root(prefix) when the process ends.
inline const ::testing::Environment* remove_scratch_at_exit(const std::string& prefix) {
  struct Cleanup : ::testing::Environment {
    explicit Cleanup(std::string p) : prefix(std::move(p)) {}
    void TearDown() override {
      std::error_code ec;
      std::filesystem::remove_all(scratch_root(prefix), ec);
    }
    std::string prefix;
  };
  return ::testing::AddGlobalTestEnvironment(new Cleanup(prefix));
}

}  // namespace tamale::test
