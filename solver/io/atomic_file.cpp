// Atomic file replacement.
#include "solver/io/atomic_file.hpp"

#include <system_error>

#include "solver/core/error.hpp"

namespace tamale {

void commit_file(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::rename(temp_path(p), p, ec);
  if (ec) throw SimulationError(p.string() + ": cannot rename the finished file into place: " + ec.message());
}

void write_text_file(const std::filesystem::path& p, const std::string& text) {
  {
    std::ofstream out(temp_path(p), std::ios::binary);
    if (!out) throw SimulationError(p.string() + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) throw SimulationError(p.string() + ": write failed");
  }
  commit_file(p);
}

}  // namespace tamale
