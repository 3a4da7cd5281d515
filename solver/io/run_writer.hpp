// One run-directory writer for every study kind (docs/run-directory.md): the records a run keeps as it goes (history.csv
// and its `#` metadata, steady.csv, relax.csv), its field dumps and their .pvd index, mesh.vtu, run.json, and the
// failure record. The blade study (driver.cpp) and the flow and coupled studies (flow_driver.cpp) write through it, so
// a run directory looks the same whichever study made it: every file under its final name is whole (written to
// NAME.tmp and renamed), and a failed run leaves STEM.failed.csv, fields/last_good.vtu and run.json "failed".
#pragma once
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/io/config.hpp"
#include "solver/io/run_record.hpp"
#include "solver/io/vtu_io.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

/// A CSV record a run appends to as it goes (history.csv, steady.csv, relax.csv): the rows go to PATH.tmp; commit()
/// renames it onto PATH once the record is complete, keep_as_failed() onto STEM.failed.csv. A record that is neither
/// (an error elsewhere ended the run) stays PATH.tmp, which no reader takes for a finished record.
class RunRecordFile {
 public:
  RunRecordFile() = default;
  explicit RunRecordFile(std::filesystem::path path);
  bool is_open() const { return out_.is_open(); }
  const std::filesystem::path& path() const { return path_; }
  std::ostream& rows() { return out_; }
  /// Closes and checks the stream, then renames PATH.tmp onto PATH; throws OutputError on a failed write or rename.
  void commit();
  /// Closes the stream and renames PATH.tmp (if it exists) onto STEM.failed.csv: a failed record never looks whole.
  void keep_as_failed();
  /// Marks where the rows begin (after the metadata and the header line).
  void mark_rows();
  /// The rows written since mark_rows(), flushed and read back from PATH.tmp: what restart.bin carries so that a
  /// continued run's record is whole. Throws OutputError if they cannot be read back.
  std::vector<char> rows_since_mark();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  std::streamoff mark_ = -1;
};

/// The `#` metadata lines of a blade history that tamale-post reads (rpm, impulse, hourglass, sample interval), after
/// the study's `# medium:` (and `# phase:`) lines; a vacuum and an in-flow history carry the same keys.
void write_blade_history_metadata(std::ostream& out, const StudyConfig& study);

/// The files of one run directory: its run.json record, a history and the field dumps with their index.
class RunWriter {
 public:
  /// Creates DIR/fields. `record` is run.json's content so far (run_record_header plus the study's fields); the field
  /// dumps are indexed by DIR/PVD_NAME.
  RunWriter(std::filesystem::path dir, nlohmann::json record, std::string pvd_name = "fields.pvd");

  const std::filesystem::path& dir() const { return dir_; }
  nlohmann::json& record() { return record_; }

  /// Opens the run's history DIR/NAME (as a RunRecordFile); its rows go to history().
  std::ostream& open_history(const std::string& name);
  std::ostream& history() { return history_.rows(); }
  RunRecordFile& history_file() { return history_; }

  /// DIR/mesh.vtu: the mesh at the given coordinates with its element colours (empty: none written).
  void write_mesh(const HexMesh& mesh, const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& z, const std::vector<int>& colors = {}) const;
  /// DIR/fields/NAME.vtu at time t, listed in the index unless `indexed` is false.
  void write_fields(const std::string& name, double t, const HexMesh& mesh, const std::vector<double>& x,
                    const std::vector<double>& y, const std::vector<double>& z, const std::vector<VtuField>& fields,
                    const std::vector<int>& colors = {}, bool indexed = true);
  /// DIR/PVD_NAME listing every indexed dump so far.
  void write_field_index() const;
  /// The relative name of a dump (fields/NAME.vtu), as run.json and messages give it.
  static std::string field_file(const std::string& name) { return "fields/" + name + ".vtu"; }

  /// run.json with the outcome filled in (write_run_record).
  void write_record(const RunOutcome& outcome) { write_run_record(dir_, record_, outcome); }
  /// The failure record: the history kept as STEM.failed.csv, run.json "failed" with `message`; throws
  /// SimulationError(message). Write fields/last_good.vtu before calling it.
  [[noreturn]] void fail(const std::string& message, RunOutcome outcome);

 private:
  std::filesystem::path dir_;
  nlohmann::json record_;
  std::string pvd_name_;
  RunRecordFile history_;
  std::vector<std::pair<double, std::string>> dumps_;
};

}  // namespace tamale
