#include "solver/io/run_writer.hpp"

#include <fstream>

#include "solver/core/error.hpp"
#include "solver/io/atomic_file.hpp"

namespace tamale {

namespace fs = std::filesystem;

RunRecordFile::RunRecordFile(fs::path path) : path_(std::move(path)), out_(temp_path(path_)) {
  if (!out_) throw OutputError(temp_path(path_).string() + ": cannot open for writing");
}

void RunRecordFile::commit() {
  out_.close();
  if (!out_) throw OutputError(path_.string() + ": write failed (disk full?)");
  commit_file(path_);
}

void RunRecordFile::keep_as_failed() {
  if (out_.is_open()) out_.close();
  const fs::path tmp = temp_path(path_);
  if (!path_.empty() && fs::exists(tmp)) fs::rename(tmp, path_.parent_path() / (path_.stem().string() + ".failed.csv"));
}

void RunRecordFile::mark_rows() { mark_ = out_.tellp(); }

std::vector<char> RunRecordFile::rows_since_mark() {
  std::vector<char> rows;
  if (!out_.is_open() || mark_ < 0) return rows;
  out_.flush();
  const std::streamoff end = out_.tellp();
  const fs::path tmp = temp_path(path_);
  std::ifstream in(tmp, std::ios::binary);
  if (!out_ || end < mark_ || !in.seekg(mark_)) throw OutputError(tmp.string() + ": cannot read the record back");
  rows.resize(static_cast<std::size_t>(end - mark_));
  if (!in.read(rows.data(), static_cast<std::streamsize>(rows.size())))
    throw OutputError(tmp.string() + ": cannot read the record back");
  return rows;
}

void write_blade_history_metadata(std::ostream& out, const StudyConfig& study) {
  out << "# rpm: " << study.rotor.rpm << "\n# impulse_mode: " << to_string(study.impulse.mode)
      << "\n# impulse_force_n: " << study.impulse.force_n << "\n# impulse_torsion_force_n: "
      << study.impulse.torsion_force_n << "\n# hourglass: " << to_string(study.structure.hourglass)
      << "\n# hourglass_q: " << study.structure.hourglass_q << "\n# sample_interval_s: "
      << study.output.history_interval_s << "\n";
}

RunWriter::RunWriter(fs::path dir, nlohmann::json record, std::string pvd_name)
    : dir_(std::move(dir)), record_(std::move(record)), pvd_name_(std::move(pvd_name)) {
  fs::create_directories(dir_ / "fields");
}

std::ostream& RunWriter::open_history(const std::string& name) {
  history_ = RunRecordFile(dir_ / name);
  return history_.rows();
}

void RunWriter::write_mesh(const HexMesh& mesh, const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& z, const std::vector<int>& colors) const {
  write_vtu(dir_ / "mesh.vtu", mesh, x, y, z, {}, colors);
}

void RunWriter::write_fields(const std::string& name, double t, const HexMesh& mesh, const std::vector<double>& x,
                             const std::vector<double>& y, const std::vector<double>& z,
                             const std::vector<VtuField>& fields, const std::vector<int>& colors, bool indexed) {
  const std::string rel = field_file(name);
  if (indexed) dumps_.emplace_back(t, rel);
  write_vtu(dir_ / rel, mesh, x, y, z, fields, colors);
}

void RunWriter::write_field_index() const { write_pvd(dir_ / pvd_name_, dumps_); }

void RunWriter::fail(const std::string& message, RunOutcome outcome) {
  history_.keep_as_failed();
  outcome.status = "failed";
  outcome.error = message;
  write_run_record(dir_, record_, outcome);
  throw SimulationError(message);
}

}  // namespace tamale
