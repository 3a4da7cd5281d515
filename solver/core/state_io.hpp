// Named fields of a binary state stream (the payload of restart.bin, solver/io/restart.hpp): what a solver writes of
// its own state. Here, in core/, so that the numerics (lagrange/solver_state.cpp) save and load without the I/O layer.
#pragma once
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "solver/core/error.hpp"

namespace tamale {

/// Named fields in a state stream: a field is its name, its value count and the raw values (native byte order; the
/// header's byte-order mark refuses a file from a machine of the other order). Reading checks name and count, so a
/// state of another layout or mesh fails with a message naming the field.
namespace state_io {

void put_name(std::ostream& out, const std::string& name);
/// Reads a name and throws InputError unless it is `expected`.
void expect_name(std::istream& in, const std::string& expected);
/// The name of the next field, the stream left where it was ("" at the end of the stream or before garbage).
std::string peek_name(std::istream& in);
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
    // A damaged count must be an input error, not an allocation: the values must be in the stream.
    const std::streamoff here = in.tellg();
    in.seekg(0, std::ios::end);
    const std::streamoff end = in.tellg();
    in.seekg(here);
    if (n > (std::uint64_t{1} << 40) || here < 0 || end < here ||
        n * sizeof(T) > static_cast<std::uint64_t>(end - here))
      throw InputError("restart state: field '" + name + "' has an impossible size");
    values.resize(n);
  } else if (n != values.size()) {
    throw InputError("restart state: field '" + name + "' holds " + std::to_string(n) + " values, this model has " +
                     std::to_string(values.size()));
  }
  read_bytes(in, values.data(), n * sizeof(T), name);
}

}  // namespace state_io

}  // namespace tamale
