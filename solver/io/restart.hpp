// The restart state file DIR/restart.bin (docs/run-directory.md): a versioned binary header (magic, format version,
// byte-order mark, mesh node and element counts, the writing run's case SHA-256, time and step), a payload of named,
// sized fields written by the flow driver and LagrangeSolver::save_state, and a checksum of the payload. Written
// atomically; every way a file can be wrong (missing, truncated, foreign, corrupt, another mesh) is an InputError
// naming the file.
#pragma once
#include <cstdint>
#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "solver/core/error.hpp"

namespace tamale {

inline constexpr std::uint32_t kRestartFormatVersion = 2;  // 2: flow.dt_first

struct RestartHeader {
  std::int64_t nodes = 0, elements = 0;  ///< mesh the state belongs to
  std::string case_sha256;               ///< SHA-256 of the case file of the run that wrote it (64 hex digits)
  double time = 0;                       ///< [s]
  std::int64_t step = 0;
};

/// Writes header + payload + checksum to `path` atomically (temp name, then rename).
void write_restart_file(const std::filesystem::path& path, const RestartHeader& header, const std::string& payload);

/// Reads and checks the file (magic, version, byte order, size, checksum) and that it belongs to a mesh of
/// `nodes` nodes and `elements` elements; returns the header and fills `payload`. Throws InputError naming the file.
RestartHeader read_restart_file(const std::filesystem::path& path, std::int64_t nodes, std::int64_t elements,
                                std::string& payload);

/// Named fields in a state stream: a field is its name, its value count and the raw values (native byte order; the
/// header's byte-order mark refuses a file from a machine of the other order). Reading checks name and count, so a
/// state of another layout or mesh fails with a message naming the field.
namespace state_io {

void put_name(std::ostream& out, const std::string& name);
/// Reads a name and throws InputError unless it is `expected`.
void expect_name(std::istream& in, const std::string& expected);
void read_bytes(std::istream& in, void* data, std::size_t bytes, const std::string& what);

template <class T>
void put(std::ostream& out, const std::string& name, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  put_name(out, name);
  const std::uint64_t n = 1;
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

template <class T>
void put(std::ostream& out, const std::string& name, const std::vector<T>& values) {
  static_assert(std::is_trivially_copyable_v<T>);
  put_name(out, name);
  const std::uint64_t n = values.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(n * sizeof(T)));
}

template <class T>
void get(std::istream& in, const std::string& name, T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  expect_name(in, name);
  std::uint64_t n = 0;
  read_bytes(in, &n, sizeof n, name);
  if (n != 1) throw InputError("restart state: field '" + name + "' holds " + std::to_string(n) + " values, expected 1");
  read_bytes(in, &value, sizeof value, name);
}

/// Reads into `values`, which must already have the size the state needs (resized only if `resize` is true).
template <class T>
void get(std::istream& in, const std::string& name, std::vector<T>& values, bool resize = false) {
  static_assert(std::is_trivially_copyable_v<T>);
  expect_name(in, name);
  std::uint64_t n = 0;
  read_bytes(in, &n, sizeof n, name);
  if (resize) {
    if (n > (std::uint64_t{1} << 40)) throw InputError("restart state: field '" + name + "' has an impossible size");
    values.resize(n);
  } else if (n != values.size()) {
    throw InputError("restart state: field '" + name + "' holds " + std::to_string(n) + " values, this model has " +
                     std::to_string(values.size()));
  }
  read_bytes(in, values.data(), n * sizeof(T), name);
}

}  // namespace state_io

}  // namespace tamale
