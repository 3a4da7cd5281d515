// Named fields of a binary state stream (state_io.hpp).
#include "solver/core/state_io.hpp"

namespace tamale {

namespace state_io {

void put_name(std::ostream& out, const std::string& name) {
  const std::uint32_t n = static_cast<std::uint32_t>(name.size());
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(name.data(), n);
}

void read_bytes(std::istream& in, void* data, std::size_t bytes, const std::string& what) {
  if (!in.read(static_cast<char*>(data), static_cast<std::streamsize>(bytes)))
    throw InputError("restart state: truncated in field '" + what + "'");
}

void expect_name(std::istream& in, const std::string& expected) {
  std::uint32_t n = 0;
  read_bytes(in, &n, sizeof n, expected);
  if (n > 256) throw InputError("restart state: expected field '" + expected + "', found garbage");
  std::string name(n, '\0');
  read_bytes(in, name.data(), n, expected);
  if (name != expected) throw InputError("restart state: expected field '" + expected + "', found '" + name + "'");
}

std::string peek_name(std::istream& in) {
  const std::streampos here = in.tellg();
  std::uint32_t n = 0;
  std::string name;
  if (in.read(reinterpret_cast<char*>(&n), sizeof n) && n <= 256) {
    name.assign(n, '\0');
    if (!in.read(name.data(), n)) name.clear();
  }
  in.clear();
  in.seekg(here);
  return name;
}

}  // namespace state_io

}  // namespace tamale
