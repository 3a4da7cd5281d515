// Shared helpers of the passage CLI tests: the coarse passage of steady.toml (4 span x 8 chord blade, 3 elements on
// each side, 384 fluid hexahedra), running `tamale` with its output captured, reading CSV files by column name.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace tamale::test {

inline const std::string kSteadyCase = std::string(TAMALE_SOURCE_DIR) + "/cases/transonic-rotor/steady.toml";
inline const std::string kCoarsePassage =
    " --set mesh.span_elements=4 --set mesh.chord_elements=8 --set fluid.mesh.upstream_elements=3"
    " --set fluid.mesh.downstream_elements=3 --set fluid.mesh.suction_elements=3 --set fluid.mesh.pressure_elements=3";

/// A fresh directory under the temporary folder, unique to this process and name.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("tamale_passage_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `tamale ARGS` (one thread, quiet), its stdout and stderr into `log`; returns the exit code.
inline int run_tamale(const std::string& args, const std::filesystem::path& log, std::string* output = nullptr) {
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale " + args + " -q --threads 1 > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  if (output) *output = read_text(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The data rows of a CSV (comment lines '#' skipped), cells as text, and its header.
struct CsvText {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    throw std::runtime_error("no column " + name);
  }
};

inline CsvText read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  CsvText csv;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (csv.header.empty())
      csv.header = cells;
    else
      csv.rows.push_back(cells);
  }
  return csv;
}

}  // namespace tamale::test
