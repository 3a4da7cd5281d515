// Case files: overrides, and every kind of bad input reported with file, line and key before any work is done.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "solver/core/error.hpp"
#include "solver/io/case_file.hpp"
#include "solver/io/config.hpp"

using namespace tamale;

namespace {

std::string write_case(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("tamale_case_" + name + ".toml");
  std::ofstream(p) << text;
  return p.string();
}

const char* kGood = R"(title = "t"
[rotor]
rpm = 20000
[impulse]
mode = "bending"
[time]
end_s = 0.001
)";

std::string error_of(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    CaseReader r(path, sets);
    read_config(r);
    r.finish();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CaseFile, ReadsValuesDefaultsAndOverrides) {
  const std::string p = write_case("good", kGood);
  CaseReader r(p, {"rotor.rpm=10000", "impulse.mode=torsion", "structure.hourglass_q=0.05", "mesh.refine_span=2"});
  const StudyConfig c = read_config(r);
  r.finish();
  EXPECT_EQ(c.rotor.rpm, 10000);
  EXPECT_EQ(c.impulse.mode, ImpulseMode::Torsion);
  EXPECT_EQ(c.structure.hourglass_q, 0.05);
  EXPECT_EQ(c.mesh.refine_span, 2);
  EXPECT_EQ(c.structure.material.youngs_modulus, 206e9);  // default
  EXPECT_EQ(r.resolved()["rotor"]["rpm"], 10000.0);
  EXPECT_EQ(r.sha256().size(), 64u);
}

TEST(CaseFile, UnknownKeyNamesFileLineAndKey) {
  const std::string p = write_case("unknown", std::string(kGood) + "[blade]\nchrod_tip = 0.03\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find(p + ":9: key 'blade.chrod_tip': unknown key"), std::string::npos) << e;
}

TEST(CaseFile, WrongTypeAndOutOfRangeAndMissingAreAllReportedAtOnce) {
  const std::string p = write_case("bad", "[rotor]\nrpm = \"fast\"\nblades = 0\n[structure]\nhourglass_q = 7\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find(p + ":2: key 'rotor.rpm': expected a number"), std::string::npos) << e;
  EXPECT_NE(e.find(p + ":3: key 'rotor.blades': value 0 is out of range"), std::string::npos) << e;
  EXPECT_NE(e.find(p + ":5: key 'structure.hourglass_q': value 7 is out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'impulse.mode': is required"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'time.end_s': is required"), std::string::npos) << e;
}

TEST(CaseFile, BadChoiceAndBadOverrideNameTheCommandLine) {
  const std::string p = write_case("choice", kGood);
  const std::string e = error_of(p, {"impulse.mode=twist"});
  EXPECT_NE(e.find("command line (--set impulse.mode=twist): key 'impulse.mode': 'twist' is not one of"), std::string::npos) << e;
  EXPECT_THROW(CaseReader(p, {"no_equals_sign"}), InputError);
}

TEST(CaseFile, SyntaxErrorNamesTheLine) {
  const std::string p = write_case("syntax", "[rotor]\nrpm = = 3\n");
  try {
    CaseReader r(p, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":2:"), std::string::npos) << e.what();
  }
}

TEST(CaseFile, MissingFileIsAnInputError) { EXPECT_THROW(CaseReader("/nonexistent/case.toml", {}), InputError); }

// [[name]] tables are reached by index from the command line (output.line.0.count); a bad index names the array size.
TEST(CaseFile, OverridesReachArraysOfTablesByIndex) {
  const std::string p = write_case("lines", std::string(kGood) +
                                                "[[output.line]]\nstart = [0, 0, 0]\nend = [1, 0, 0]\ncount = 10\n"
                                                "[[output.line]]\nstart = [0, 0, 0]\nend = [0, 1, 0]\n");
  CaseReader r(p, {"output.line.1.count=25", "output.line.0.times=[0.5e-3]"});
  EXPECT_EQ(r.integer("output.line.0.count", 100, 1, 1000, ""), 10);
  EXPECT_EQ(r.integer("output.line.1.count", 100, 1, 1000, ""), 25);
  EXPECT_EQ(r.numbers("output.line.0.times", std::vector<double>{}, 0, "s", ""), std::vector<double>{0.5e-3});
  CaseReader zero(p, {"output.line.1.count=0"});  // out of range: the error names the override
  zero.integer("output.line.1.count", 100, 1, 1000, "");
  try {
    zero.finish();
    ADD_FAILURE() << "count 0 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("command line (--set output.line.1.count=0)"), std::string::npos) << e.what();
  }
  for (const char* bad : {"output.line.2.count=5", "output.line.count=5", "output.line.x.count=5"}) {
    try {
      CaseReader(p, {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is an array of 2 tables"), std::string::npos) << e.what();
    }
  }
}

// relax.method = "damped" is critical damping at a frequency the user must give (the blade's lowest): without it, an
// input error naming the key and where to get the number, not a silent default.
// relax.method = damped takes the blade's frequency from the key, or (0) from the modal analysis of a stiffness
// hourglass form; eq. (15) is a damper, so with the viscous form the key is required.
TEST(CaseFile, DampedRelaxationNeedsTheBladesFrequency) {
  const std::string p = write_case("damped", kGood);
  const std::string e = error_of(p, {"relax.method=damped", "structure.hourglass=viscous"});
  EXPECT_NE(e.find("key 'relax.damping_frequency_hz'"), std::string::npos) << e;
  EXPECT_NE(e.find("tamale modal"), std::string::npos) << e;
  EXPECT_EQ(error_of(p, {"relax.method=damped", "structure.hourglass=assumed_strain"}), "");
  CaseReader r(p, {"relax.method=damped", "relax.damping_frequency_hz=1388"});
  const StudyConfig c = read_config(r);
  r.finish();
  EXPECT_TRUE(c.relax.damped);
  EXPECT_EQ(c.relax.damping_frequency_hz, 1388.0);
  EXPECT_EQ(error_of(p), "");  // the default: the paper's stops, no frequency needed
}
