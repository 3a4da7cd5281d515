// Robustness (issue 15): bad input is exit 2 with file and key, never a crash; a failed write is exit 1 naming the
// path and the cause and leaves no partial file under a final name; run directories never mix two runs.
// Each test reproduces one finding of the issue. The binaries are found next to this test (build/tests/../bin).
#include <gtest/gtest.h>

#include <cctype>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "solver/core/error.hpp"
#include "solver/io/case_file.hpp"
#include "solver/io/restart.hpp"
#include "solver/io/vtu_io.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "bin"; }
// Tests run in the source tree (tamale_add_test's WORKING_DIRECTORY).
const std::string kVacuum = fs::absolute("cases/transonic-rotor/vacuum.toml").string();
const std::string kSod = fs::absolute("cases/verification/sod/case.toml").string();

// Runs `prefix TOOL args` through the shell (sh); returns the exit code (128 + signal when killed, e.g. 139 for SIGSEGV).
int run_tool(const std::string& tool, const std::string& args, std::string* output = nullptr, const std::string& prefix = "") {
  static int calls = 0;
  const fs::path log = fs::temp_directory_path() /
                       ("tamale_robust_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".log");
  const std::string cmd = prefix + (bin_dir() / tool).string() + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  if (output) {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    *output = s.str();
  }
  fs::remove(log);
  if (!WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}
int cli(const std::string& args, std::string* out = nullptr, const std::string& prefix = "") {
  return run_tool("tamale", args, out, prefix);
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tamale_robust_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A valid case file (the reference blade) with `extra` appended.
fs::path case_with(const fs::path& dir, const std::string& extra, const std::string& name = "case.toml") {
  const fs::path p = dir / name;
  spit(p, slurp(kVacuum) + "\n" + extra + "\n");
  return p;
}

std::string repeat_join(const std::string& part, int n, const std::string& sep) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? sep : "") + part;
  return s;
}

}  // namespace

// --- 1. the two segmentation faults -------------------------------------------------------------------------------

TEST(Robustness, DeeplyDottedKeyIsAnInputErrorWithFileAndLine) {
  const fs::path dir = scratch("deep");
  const fs::path deep = dir / "deep.toml";
  spit(deep, repeat_join("a", 50000, ".") + " = 1\n");
  std::string out;
  EXPECT_EQ(cli("mesh " + deep.string() + " -o " + (dir / "m.vtu").string(), &out), 2) << out;
  EXPECT_TRUE(contains(out, deep.string() + ":1: a key, table header or nested value")) << out;
  EXPECT_FALSE(fs::exists(dir / "m.vtu"));
}

TEST(Robustness, DeepTableHeadersAndInlineTablesAreRefusedBeforeParsing) {
  const fs::path dir = scratch("deep_header");
  const std::string header = "[" + repeat_join("b", 20000, ".") + "]\nx = 1\n";
  const std::string quoted = "[" + repeat_join("\"q\"", 20000, ".") + "]\n";
  std::string inline_tables = "v = ";
  for (int i = 0; i < 300; ++i) inline_tables += "{a=";
  inline_tables += "1" + std::string(300, '}') + "\n";
  for (const std::string& text : {header, quoted, inline_tables}) {
    const fs::path p = case_with(dir, "title2 = 'x'\n" + text);
    try {
      tamale::CaseReader reader(p.string(), {});
      ADD_FAILURE() << "accepted " << text.substr(0, 40);
    } catch (const tamale::InputError& e) {
      EXPECT_TRUE(contains(e.what(), p.string() + ":")) << e.what();
    }
  }
  // The shipped cases and a value with dots in strings, comments and floats stay readable.
  const fs::path fine = case_with(dir, "# a.b.c.d.e.f.g.h\n[output2]\nx = \"" + repeat_join("s", 100, ".") + "\" # " +
                                           repeat_join("c", 100, ".") + "\ny = [" + repeat_join("1.5", 100, ", ") + "]\n");
  EXPECT_NO_THROW(tamale::CaseReader(fine.string(), {}));
}

TEST(Robustness, DamagedMeshFileNamesTheCaseFileAndKey) {
  const fs::path dir = scratch("badmesh");
  std::string out;
  ASSERT_EQ(cli("mesh " + kVacuum + " -o " + (dir / "good.vtu").string(), &out), 0) << out;
  const std::string good = slurp(dir / "good.vtu");
  const std::string nc = "NumberOfCells=\"532\"";
  ASSERT_TRUE(contains(good, nc)) << good.substr(0, 400);
  struct Damage {
    std::string from, to;
  };
  const Damage damages[] = {{nc, "NumberOfCells=\"-1\""},
                            {nc, "NumberOfCells=\"99999999999\""},
                            {"NumberOfPoints=\"", "NumberOfPoints=\"-"},
                            {"NumberOfComponents=\"3\"", "NumberOfComponents=\"-3\""},
                            {"offset=\"0\"", "offset=\"999999999\""},
                            {"UnstructuredGrid", "PolyData"},
                            // tamale_fuzz seeds 9 and 10: a FieldData array's tag cut short, a null dereference in VTK
                            {"<Array type=\"String\"", "<Ar"}};
  int k = 0;
  for (const Damage& d : damages) {
    std::string bad = good;
    const auto at = bad.find(d.from);
    ASSERT_NE(at, std::string::npos) << d.from;
    bad.replace(at, d.from.size(), d.to);
    const fs::path mesh = dir / ("bad" + std::to_string(k++) + ".vtu");
    spit(mesh, bad);
    const fs::path c = case_with(dir, "", "case" + std::to_string(k) + ".toml");
    const int code = cli("mesh " + c.string() + " -o " + (dir / "out.vtu").string() + " --set mesh.file=" + mesh.string(), &out);
    EXPECT_EQ(code, 2) << d.to << "\n" << out;
    EXPECT_TRUE(contains(out, "key 'mesh.file'")) << out;
    EXPECT_TRUE(contains(out, mesh.string())) << out;
  }
  // Two arrays of one name in <CellData> (found by tamale_fuzz: VTK indexes arrays by position and crashed).
  {
    std::string bad = good;
    const auto at = bad.find("<DataArray type=\"Int32\" Name=\"block\"");
    ASSERT_NE(at, std::string::npos);
    const std::string line = bad.substr(at, bad.find('\n', at) + 1 - at);
    bad.insert(at, line + "        ");
    spit(dir / "twice.vtu", bad);
    EXPECT_EQ(cli("mesh " + kVacuum + " -o " + (dir / "out.vtu").string() + " --set mesh.file=" + (dir / "twice.vtu").string(), &out), 2) << out;
    EXPECT_TRUE(contains(out, "two arrays named 'block' in <CellData>")) << out;
  }
  // Text between <AppendedData> and its '_' marker (tamale_fuzz seed 7: one blank turned into '<'): VTK then starts
  // the data elsewhere than the block-header checks read it, and on the fuzzer's compressed blade seed allocated
  // what a header read from the wrong place said (bad_alloc under the fuzzer's 3 GB limit). Refused before VTK reads.
  {
    std::string bad = good;
    const auto marker = bad.find('_', bad.find("<AppendedData"));
    ASSERT_NE(marker, std::string::npos);
    ASSERT_TRUE(std::isspace(static_cast<unsigned char>(bad[marker - 1])));
    bad[marker - 1] = '<';
    spit(dir / "marker.vtu", bad);
    EXPECT_EQ(cli("mesh " + kVacuum + " -o " + (dir / "out.vtu").string() + " --set mesh.file=" + (dir / "marker.vtu").string(),
                  &out),
              2)
        << out;
    EXPECT_TRUE(contains(out, "text between <AppendedData> and its '_' data marker")) << out;
  }
  // A truncated file (the appended data cut short) and a file of zeros.
  for (const std::string& bad : {good.substr(0, good.size() / 2), std::string(4000, '\0')}) {
    spit(dir / "cut.vtu", bad);
    std::string text = slurp(kVacuum);
    text.replace(text.find("[mesh]\n"), 7, "[mesh]\nfile = 'cut.vtu'\n");
    const fs::path c = dir / "cut.toml";
    spit(c, text);
    EXPECT_EQ(cli("mesh " + c.string() + " -o " + (dir / "out.vtu").string(), &out), 2) << out;
    EXPECT_TRUE(contains(out, c.string() + ":")) << out;
    EXPECT_TRUE(contains(out, "key 'mesh.file'")) << out;
  }
}

// --- 2. every write checked -----------------------------------------------------------------------------------------
// RLIMIT_FSIZE (bash `ulimit -f`, in KiB) makes a write past the limit fail with EFBIG, as a full disk does with
// ENOSPC, without mounting anything; SIGXFSZ is ignored so the write returns the error.
const std::string kSmallFiles = "trap '' XFSZ; ulimit -f 16; ";

TEST(Robustness, MeshWriteFailureIsExitOneNamingThePathAndLeavesNoFile) {
  const fs::path dir = scratch("fullmesh");
  const fs::path out_file = dir / "big.vtu";
  std::string out;
  EXPECT_EQ(cli("mesh " + kVacuum + " -o " + out_file.string() + " --set mesh.refine_span=4", &out, kSmallFiles), 1)
      << out;
  EXPECT_TRUE(contains(out, out_file.string() + ": write failed: File too large")) << out;
  EXPECT_FALSE(contains(out, "run failed")) << out;
  EXPECT_FALSE(contains(out, "wrote")) << out;
  EXPECT_FALSE(fs::exists(out_file));
  EXPECT_FALSE(fs::exists(out_file.string() + ".tmp"));
}

TEST(Robustness, MeshOutputPathErrorsAreClear) {
  const fs::path dir = scratch("meshpath");
  std::string out;
  EXPECT_EQ(cli("mesh " + kVacuum + " -o ''", &out), 2) << out;
  EXPECT_TRUE(contains(out, "-o: the output file is empty")) << out;
  EXPECT_EQ(cli("mesh " + kVacuum + " -o " + dir.string(), &out), 2) << out;
  EXPECT_TRUE(contains(out, "is a directory")) << out;
  spit(dir / "file", "x");
  EXPECT_EQ(cli("mesh " + kVacuum + " -o " + (dir / "file" / "m.vtu").string(), &out), 1) << out;
  EXPECT_TRUE(contains(out, (dir / "file").string() + ": cannot create the output folder")) << out;
  EXPECT_FALSE(contains(out, "run failed")) << out;
}

TEST(Robustness, RunWriteFailureLeavesOnlyWholeFilesAndATruthfulRunJson) {
  const fs::path dir = scratch("fullrun");
  const fs::path run_dir = dir / "run";
  std::string out;
  EXPECT_EQ(cli("run " + kVacuum + " -o " + run_dir.string() + " -q --set rotor.rpm=0 --set time.end_s=1e-4 "
                   "--set mesh.refine_span=4",
                   &out, kSmallFiles),
            1)
      << out;
  EXPECT_TRUE(contains(out, "mesh.vtu: write failed: File too large")) << out;
  const nlohmann::json j = nlohmann::json::parse(slurp(run_dir / "run.json"));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_TRUE(contains(j["error"].get<std::string>(), "mesh.vtu")) << j.dump();
  EXPECT_FALSE(fs::exists(run_dir / "mesh.vtu"));
  EXPECT_FALSE(fs::exists(run_dir / "mesh.vtu.tmp"));
  EXPECT_FALSE(fs::exists(run_dir / "history.csv"));
}

// --- 3. run directories ---------------------------------------------------------------------------------------------

TEST(Robustness, RunDirectoryRules) {
  const fs::path dir = scratch("rundir");
  std::string out;
  const std::string quick = " -q --set time.end_s=2e-5 --set output.history_interval_s=1e-5";
  // -o '' is an error, not the working directory.
  EXPECT_EQ(cli("run " + kSod + " -o ''" + quick, &out), 2) << out;
  EXPECT_TRUE(contains(out, "-o: the run directory is empty")) << out;
  // A non-empty directory of other files is refused and left alone.
  const fs::path foreign = dir / "foreign";
  fs::create_directories(foreign);
  spit(foreign / "notes.txt", "mine");
  EXPECT_EQ(cli("run " + kSod + " -o " + foreign.string() + quick, &out), 2) << out;
  EXPECT_TRUE(contains(out, "not empty and holds no earlier tamale run")) << out;
  EXPECT_EQ(slurp(foreign / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(foreign / "run.json"));
  // A file given as the directory.
  EXPECT_EQ(cli("run " + kSod + " -o " + (foreign / "notes.txt").string() + quick, &out), 2) << out;
  // An earlier run's directory is reused: its files are removed first, the user's own files stay.
  const fs::path run = dir / "run";
  ASSERT_EQ(cli("run " + kSod + " -o " + run.string() + quick, &out), 0) << out;
  EXPECT_EQ(nlohmann::json::parse(slurp(run / "run.json"))["status"], "ok");
  spit(run / "fields" / "step_999999.vtu", "stale");
  spit(run / "history.failed.csv", "stale");
  spit(run / "history.csv.tmp", "stale");
  // What an earlier in-flow run leaves besides (its held-blade phase, its relaxation, their failure records).
  const char* in_flow[] = {"steady.csv", "steady.pvd", "steady.failed.csv", "relax.failed.csv", "relaxed.bin"};
  for (const char* name : in_flow) spit(run / name, "stale");
  spit(run / "my_notes.md", "keep");
  ASSERT_EQ(cli("run " + kSod + " -o " + run.string() + quick, &out), 0) << out;
  EXPECT_FALSE(fs::exists(run / "fields" / "step_999999.vtu"));
  EXPECT_FALSE(fs::exists(run / "history.failed.csv"));
  EXPECT_FALSE(fs::exists(run / "history.csv.tmp"));
  for (const char* name : in_flow) EXPECT_FALSE(fs::exists(run / name)) << name;
  EXPECT_EQ(slurp(run / "my_notes.md"), "keep");
  EXPECT_TRUE(fs::exists(run / "history.csv"));
  // Bad input is refused before the directory is touched: the earlier run stays whole.
  EXPECT_EQ(cli("run " + kSod + " -o " + run.string() + quick + " --set fluid.mesh.nx=0", &out), 2) << out;
  EXPECT_EQ(nlohmann::json::parse(slurp(run / "run.json"))["status"], "ok");
  EXPECT_TRUE(fs::exists(run / "history.csv"));
}

// --- 4. tamale mesh on flow cases -----------------------------------------------------------------------------------

TEST(Robustness, MeshCommandWritesTheFlowMeshOfBoxAndAnnulusCases) {
  const fs::path dir = scratch("flowmesh");
  std::string out;
  ASSERT_EQ(cli("mesh " + kSod + " -o " + (dir / "sod.vtu").string(), &out), 0) << out;
  EXPECT_TRUE(contains(out, "400 hexahedra")) << out;  // fluid.mesh.nx = 400
  const tamale::HexMesh box = tamale::read_vtu(dir / "sod.vtu");
  EXPECT_EQ(box.num_elements(), 400);
  EXPECT_TRUE(box.face_sets.count("xmin"));
  const std::string annulus = fs::absolute("cases/verification/annulus/case.toml").string();
  ASSERT_EQ(cli("mesh " + annulus + " -o " + (dir / "annulus.vtu").string(), &out), 0) << out;
  EXPECT_TRUE(contains(out, std::to_string(4 * 4 * 20) + " hexahedra")) << out;  // radial x pitchwise x axial
  EXPECT_TRUE(tamale::read_vtu(dir / "annulus.vtu").face_sets.count("periodic_low"));
}

TEST(Robustness, HugeMeshIsAnInputErrorNotAnAllocation) {
  const fs::path dir = scratch("huge");
  std::string out;
  EXPECT_EQ(cli("mesh " + kSod + " -o " + (dir / "m.vtu").string() +
                   " --set fluid.mesh.nx=100000 --set fluid.mesh.ny=100000",
                   &out),
            2)
      << out;
  EXPECT_TRUE(contains(out, "fluid.mesh.nx x fluid.mesh.ny x fluid.mesh.nz")) << out;
  EXPECT_EQ(cli("mesh " + kVacuum + " -o " + (dir / "m.vtu").string() +
                   " --set mesh.span_elements=10000 --set mesh.chord_elements=10000",
                   &out),
            2)
      << out;
  EXPECT_TRUE(contains(out, "more than the 2e+07 this solver accepts")) << out;
}

// --- 6. --set and messages ------------------------------------------------------------------------------------------

TEST(Robustness, SetOverridesWithLineBreaksOrEmptyKeyPartsAreErrors) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"title=\"a\"\nrotor.rpm = 5", "line break"},
      {".rotor.rpm=5", "empty part in key"},
      {"rotor..rpm=5", "empty part in key"},
      {"rotor.rpm.=5", "empty part in key"},
      {repeat_join("a", 5000, ".") + "=1", "parts (at most"}};
  for (const auto& [o, why] : bad) {
    try {
      tamale::CaseReader reader(kVacuum, {o});
      ADD_FAILURE() << "accepted --set " << o.substr(0, 40);
    } catch (const tamale::InputError& e) {
      EXPECT_TRUE(contains(e.what(), "--set")) << e.what();
      EXPECT_TRUE(contains(e.what(), why)) << e.what();
    }
  }
}

TEST(Robustness, RangeErrorsShowTheValueToFullPrecision) {
  tamale::CaseReader reader(kVacuum, {"rotor.rpm=200000.0000001"});
  reader.number("rotor.rpm", std::nullopt, 0, 200000, "rev/min", "speed");
  try {
    reader.finish();
    ADD_FAILURE() << "accepted";
  } catch (const tamale::InputError& e) {
    // (finish also reports the case's other keys as unknown; only rotor.rpm was declared here)
    EXPECT_TRUE(contains(e.what(), "value 200000.0000001 is out of range [0, 200000]")) << e.what();
  }
}

// --- 5. tamale-post -------------------------------------------------------------------------------------------------

TEST(Robustness, PostFiguresOnBadMetadataIsExitTwoWithFileLineAndKey) {
  if (!fs::exists(bin_dir() / "tamale-post")) GTEST_SKIP() << "tamale-post not built";
  const fs::path dir = scratch("postmeta");
  for (const char* value_text : {"abc", "1e999"}) {
    const std::string value = value_text;
    const fs::path run = dir / ("run_" + value);
    fs::create_directories(run);
    fs::copy("tests/data/post/reference-run", run, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    std::string h = slurp(run / "history.csv");
    const auto at = h.find("# rpm: 20000");
    ASSERT_NE(at, std::string::npos);
    h.replace(at, 12, "# rpm: " + value);
    spit(run / "history.csv", h);
    std::string out;
    const int code = run_tool("tamale-post", "figures " + run.string() + " -o " + (dir / "fig").string(), &out);
    if (code == 0 && contains(out, "figures")) GTEST_SKIP() << "figures not built";
    EXPECT_EQ(code, 2) << out;
    EXPECT_TRUE(contains(out, (run / "history.csv").string() + ":3: metadata 'rpm': '" + value + "' is not a finite number"))
        << out;
  }
}

TEST(Robustness, PostCompareHistoryOnlyNeedsNoSpectrum) {
  if (!fs::exists(bin_dir() / "tamale-post")) GTEST_SKIP() << "tamale-post not built";
  const fs::path dir = scratch("postshort");
  std::istringstream full(slurp("tests/data/post/reference-flow/history.csv"));
  std::string line, text;
  for (int i = 0; i < 30 && std::getline(full, line); ++i) text += line + "\n";
  spit(dir / "short.csv", text);
  std::string out;
  EXPECT_EQ(run_tool("tamale-post", "compare " + (dir / "short.csv").string() + " " + (dir / "short.csv").string() +
                                        " --history-only",
                     &out),
            0)
      << out;
}

// --- 9. killed runs -------------------------------------------------------------------------------------------------

namespace {

// Every file under a final name in a run directory is whole: run.json parses, each .vtu reads as a mesh, restart.bin
// passes its checksum, each .csv has rows of its header's width ending in a newline, fields.pvd is closed.
void expect_whole_files(const fs::path& dir, const std::string& when, std::int64_t nodes, std::int64_t elements) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const fs::path p = e.path();
    const std::string ext = p.extension().string(), name = p.filename().string();
    if (ext == ".tmp") continue;
    const std::string text = slurp(p);
    if (name == "run.json") {
      EXPECT_NO_THROW((void)nlohmann::json::parse(text)) << when << ": " << p;
    } else if (ext == ".vtu") {
      EXPECT_NO_THROW(tamale::read_vtu(p)) << when << ": " << p;
    } else if (name == "restart.bin" || name == "relaxed.bin") {
      std::string payload;
      EXPECT_NO_THROW(tamale::read_restart_file(p, nodes, elements, payload)) << when << ": " << p;
    } else if (ext == ".csv") {
      ASSERT_FALSE(text.empty()) << when << ": " << p;
      EXPECT_EQ(text.back(), '\n') << when << ": " << p;
      std::istringstream in(text);
      std::string line;
      std::size_t width = 0;
      while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const std::size_t commas = std::count(line.begin(), line.end(), ',');
        if (width == 0) width = commas;
        EXPECT_EQ(commas, width) << when << ": " << p << ": " << line;
      }
    } else if (ext == ".pvd") {
      EXPECT_TRUE(contains(text, "</VTKFile>")) << when << ": " << p;
    }
  }
}

std::vector<std::string> rows_after(const fs::path& history, double t0) {
  return tamale::test::history_rows_after(slurp(history), t0);
}

// The last file fields.pvd lists (the run's final state).
std::string last_fields_file(const fs::path& run) {
  const std::string pvd = slurp(run / "fields.pvd");
  const std::size_t at = pvd.rfind("file=\"");
  if (at == std::string::npos) return "";
  const std::size_t from = at + 6;
  return pvd.substr(from, pvd.find('"', from) - from);
}

// Kills 20 runs of `case_file` at random points of their life (fixed seed), each into the same reused directory;
// checks that every file under a final name is whole and that run.json tells the truth, and continues up to three of
// them from their last checkpoint, bit-identically to the uninterrupted run (history rows after the checkpoint, the
// final restart.bin and the last field dump that fields.pvd lists).
void kill_and_continue(const std::string& name, const std::string& case_file, const std::string& sets, double t_end) {
  const fs::path dir = scratch(name);
  // The uninterrupted run.
  const fs::path ref = dir / "ref";
  const auto t0 = std::chrono::steady_clock::now();
  std::string out;
  ASSERT_EQ(cli("run " + case_file + " -o " + ref.string() + sets, &out), 0) << out;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const tamale::HexMesh mesh = tamale::read_vtu(ref / "mesh.vtu");
  const std::int64_t nodes = mesh.num_nodes(), elements = mesh.num_elements();
  expect_whole_files(ref, "finished run", nodes, elements);
  const std::string final_fields = last_fields_file(ref);
  ASSERT_TRUE(fs::exists(ref / final_fields)) << final_fields;
  const fs::path run = dir / "run";
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> when(0.02, 1.1 * wall);
  int killed = 0, continued = 0;
  std::string previous_record = nlohmann::json::parse(slurp(ref / "run.json")).dump();
  fs::copy(ref, run, fs::copy_options::recursive);  // the first kill finds a finished run there
  for (int k = 0; k < 20; ++k) {
    const std::string cmd = "exec " + (bin_dir() / "tamale").string() + " run " + case_file + " -o " + run.string() +
                            sets + " > /dev/null 2>&1";
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Every other kill waits for the run's first checkpoint (its own run.json, then restart.bin: the reused
    // directory's old files are gone by then), so that continuations are tried however slow a loaded machine makes
    // the runs against the uninterrupted one's wall time; the others fall anywhere in the run's life.
    double delay = when(rng);
    int status = 0;
    bool exited = false;
    if (k % 2 == 1) {
      const auto t_start = std::chrono::steady_clock::now();
      auto ours = [&] {
        std::ifstream in(run / "run.json");
        std::stringstream text;
        text << in.rdbuf();
        return contains(text.str(), "\"pid\": " + std::to_string(pid));
      };
      while (std::chrono::steady_clock::now() - t_start < std::chrono::seconds(120)) {
        if (::waitpid(pid, &status, WNOHANG) == pid) {
          exited = true;
          break;
        }
        if (ours() && fs::exists(run / "restart.bin")) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      delay = 0.2 * (delay - 0.02);  // then a little further into the run
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      delay += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    }
    if (!exited) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
    const std::string label = name + ": kill " + std::to_string(k) + " at " + std::to_string(delay) + " s";
    if (!fs::exists(run)) continue;  // killed before it made its directory
    expect_whole_files(run, label, nodes, elements);
    const bool was_killed = WIFSIGNALED(status);
    killed += was_killed;
    if (fs::exists(run / "run.json")) {
      const nlohmann::json j = nlohmann::json::parse(slurp(run / "run.json"));
      const std::string status_text = j["status"];
      if (j.value("pid", -1L) == static_cast<long>(pid) || !was_killed) {
        EXPECT_EQ(status_text, was_killed ? "running" : "ok") << label;  // a killed run never says ok
      } else if (status_text == "ok" && j.contains("t_end_s") && j["t_end_s"].get<double>() >= t_end * (1 - 1e-9)) {
        // killed after its final record was written (a busy machine makes this race likely): the run did finish,
        // and its record says so truthfully
      } else {  // killed before it cleared the directory: the earlier run's record is still there, untouched
        EXPECT_EQ(j.dump(), previous_record) << label;
      }
      previous_record = j.dump();
    }
    // Continue from the last checkpoint of a killed run: bit-identical to the uninterrupted run.
    if (was_killed && fs::exists(run / "restart.bin") && continued < 3) {
      std::string payload;
      const tamale::RestartHeader h = tamale::read_restart_file(run / "restart.bin", nodes, elements, payload);
      if (h.time >= t_end * (1 - 1e-9)) continue;  // killed after its final state: nothing left to continue
      const fs::path cont = dir / ("cont" + std::to_string(continued++));
      ASSERT_EQ(cli("run " + case_file + " -o " + cont.string() + sets + " --restart " + (run / "restart.bin").string(), &out), 0)
          << out;
      EXPECT_EQ(rows_after(cont / "history.csv", h.time), rows_after(ref / "history.csv", h.time)) << label;
      EXPECT_EQ(slurp(cont / "restart.bin"), slurp(ref / "restart.bin")) << label << ": final state differs";
      EXPECT_EQ(last_fields_file(cont), final_fields) << label;
      EXPECT_EQ(slurp(cont / final_fields), slurp(ref / final_fields)) << label;
    }
  }
  std::printf("%s: killed %d of 20 runs (the others finished first), continued %d from their last checkpoint\n",
              name.c_str(), killed, continued);
  EXPECT_GE(killed, 5);  // the kill times scale with the uninterrupted run's wall time, so most runs are killed
  EXPECT_GE(continued, 1);
}

}  // namespace

TEST(Robustness, KilledFlowRunsLeaveWholeFilesAndContinueBitIdentically) {
  kill_and_continue("kill", kSod,
                    " -q --threads 1 --set fluid.mesh.nx=200 --set time.end_s=0.1 --set output.history_interval_s=0.002 "
                    "--set output.restart_interval_s=0.01 --set output.fields_interval_s=0.02",
                    0.1);
}

// Blade runs (in vacuum) checkpoint the same way: restart.bin every output.restart_interval_s of the impulse phase.
// A coarse blade (4 x 8 x 2) at rest, 1 ms: about a second of wall time, 10 checkpoints.
TEST(Robustness, KilledBladeRunsLeaveWholeFilesAndContinueBitIdentically) {
  kill_and_continue("kill_blade", kVacuum,
                    " -q --threads 1 --set rotor.rpm=0 --set mesh.span_elements=4 --set mesh.chord_elements=8 "
                    "--set time.end_s=1e-3 --set output.history_interval_s=1e-5 --set output.restart_interval_s=1e-4 "
                    "--set output.fields_interval_s=1e-3",
                    1e-3);
}
