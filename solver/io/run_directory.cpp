// Run directory preparation and the "running" record.
#include "solver/io/run_directory.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <sstream>
#include <system_error>

#include "solver/core/error.hpp"
#include "solver/io/atomic_file.hpp"
#include "tamale_version.hpp"

namespace fs = std::filesystem;

namespace tamale {

const std::vector<std::string>& run_file_names() {
  // The in-flow study's held-blade phase and relaxation (steady.*, relax.*, relaxed.bin) too: a Sod run into the
  // directory of an in-flow run must not leave them beside its own files.
  static const std::vector<std::string> names = {
      "run.json",   "history.csv", "history.failed.csv", "mesh.vtu",         "fields.pvd",  "relax.csv",
      "line.csv",   "restart.bin", "surface_pressure.csv", "steady.csv",     "steady.failed.csv", "steady.pvd",
      "relax.failed.csv", "relaxed.bin"};
  return names;
}

namespace {

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return nullptr;
  std::ostringstream buf;
  buf << in.rdbuf();
  return nlohmann::json::parse(buf.str(), nullptr, false);  // discarded (is_discarded) on a syntax error
}

void remove_file(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
  if (ec) throw OutputError(p.string() + ": cannot remove the earlier run's file: " + ec.message());
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

bool is_tamale_run_directory(const fs::path& dir) {
  const nlohmann::json j = read_json(dir / "run.json");
  return j.is_object() && j.contains("version") && j["version"].is_string() && j.contains("status") &&
         j["status"].is_string();
}

void prepare_run_directory(const fs::path& dir) {
  if (dir.empty()) throw InputError("-o: the run directory is empty text (give a directory, e.g. -o out/run1)");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(dir.string() + ": the run directory exists and is not a directory");
  if (!fs::exists(st)) {
    fs::create_directories(dir, ec);
    if (ec) throw OutputError(dir.string() + ": cannot create the run directory: " + ec.message());
    return;
  }
  const bool empty = fs::is_empty(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot list the run directory: " + ec.message());
  if (empty) return;
  if (!is_tamale_run_directory(dir))
    throw InputError(dir.string() +
                     ": the directory is not empty and holds no earlier tamale run (no run.json); give a new or "
                     "empty directory");
  // An earlier run: its files go, so no file of it can be taken for part of the new run.
  for (const std::string& name : run_file_names()) {
    remove_file(dir / name);
    remove_file(temp_path(dir / name));
  }
  const fs::path fields = dir / "fields";
  if (fs::is_directory(fields, ec)) {
    std::vector<fs::path> old;
    for (const auto& entry : fs::directory_iterator(fields, ec)) {
      const std::string n = entry.path().filename().string();
      const auto ends = [&](const std::string& s) { return n.size() >= s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0; };
      if (entry.is_regular_file() && (ends(".vtu") || ends(".vtu.tmp"))) old.push_back(entry.path());
    }
    if (ec) throw OutputError(fields.string() + ": cannot list the earlier run's field dumps: " + ec.message());
    for (const fs::path& p : old) remove_file(p);
  }
}

void write_running_record(const fs::path& dir, const RunProvenance& p) {
  const nlohmann::json j = {{"version", kVersion},
                            {"status", "running"},
                            {"case_file", p.case_file},
                            {"case_sha256", p.case_sha256},
                            {"overrides", p.overrides},
                            {"pid", static_cast<long>(::getpid())},
                            {"started_utc", utc_now()}};
  write_text_file(dir / "run.json", j.dump(2) + "\n");
}

void mark_run_failed(const fs::path& dir, const std::string& error) noexcept {
  try {
    nlohmann::json j = read_json(dir / "run.json");
    if (!j.is_object() || !j.contains("status") || j["status"] != "running") return;
    j["status"] = "failed";
    j["error"] = error;
    write_text_file(dir / "run.json", j.dump(2) + "\n");
  } catch (...) {
  }
}

}  // namespace tamale
