// The calibration file: round trip (with colour gammas), replacing a data set's rig, an older
// file without gammas, and bad files rejected with the file and key named.
#include "evg/io/calibration_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "evg/core/error.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {
namespace {

CalibrationFile sample() {
  CalibrationFile c;
  c.dataset = "hallway";
  c.method = "self-calibration";
  c.rig = make_equilateral_rig({});
  c.rig.cameras[2].model.k1 = 0.0123;
  c.rig.cameras[0].model.fx = 501.25;
  c.rms_per_round_px = {1.05, 0.32, 0.28};
  c.views = 16;
  c.observations = 11290;
  return c;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

CalibrationFile with_colour() {
  CalibrationFile c = sample();
  c.colour.reference_camera = 0;
  c.colour.views = 12;
  c.colour.gamma = {{1, 1, 1}, {0.8125, 1.25, 1.0625}, {1.4375, 0.875, 1.03125}};
  c.colour.samples = {{0, 0, 0}, {1500, 1490, 1480}, {1400, 1390, 1380}};
  c.colour.rms_grey = {{0, 0, 0}, {0.5, 0.25, 0.75}, {0.5, 0.5, 0.5}};
  return c;
}

/// The file's text with the first number after `"key"` (below `after`, if given) replaced.
std::string replace_number(std::string text, const std::string& key, const std::string& value,
                           const std::string& after = "") {
  const auto from = after.empty() ? 0 : text.find(after);
  const auto at = text.find("\"" + key + "\"", from);
  EXPECT_NE(at, std::string::npos) << key;
  const auto begin = text.find_first_of("-0123456789", at + key.size() + 2);
  const auto end = text.find_first_not_of("-0123456789.e+", begin);
  return text.replace(begin, end - begin, value);
}

TEST(CalibrationIo, RoundTripKeepsTheRigAndItsStatistics) {
  test::TempDir dir;
  const CalibrationFile in = sample();
  write_calibration(dir.file("c.json"), in);
  const CalibrationFile out = read_calibration(dir.file("c.json"));
  EXPECT_EQ(out.dataset, "hallway");
  EXPECT_EQ(out.method, "self-calibration");
  EXPECT_EQ(out.rms_per_round_px, in.rms_per_round_px);
  EXPECT_EQ(out.views, 16);
  EXPECT_EQ(out.observations, 11290);
  ASSERT_EQ(out.rig.size(), 3u);
  EXPECT_DOUBLE_EQ(out.rig.cameras[2].model.k1, 0.0123);
  EXPECT_DOUBLE_EQ(out.rig.cameras[0].model.fx, 501.25);
  EXPECT_TRUE(out.rig.cameras[1].T_rig_camera.isApprox(in.rig.cameras[1].T_rig_camera, 1e-12));
  EXPECT_EQ(rig_from_json_text(rig_to_json_text(in.rig), "x").cameras[2].model.k1, 0.0123);
}

TEST(CalibrationIo, RoundTripKeepsWhichRigWasKeptAndWhy) {
  test::TempDir dir;
  CalibrationFile in = sample();
  EXPECT_TRUE(
      read_calibration((write_calibration(dir.file("none.json"), in), dir.file("none.json")))
          .rig_choice.empty());  // files without the key read as "not recorded"
  in.rig_choice = {"reported", "beyond the tolerance", 4.0, {6.31, 8.09, 5.39}};
  write_calibration(dir.file("c.json"), in);
  const CalibrationFile out = read_calibration(dir.file("c.json"));
  EXPECT_EQ(out.rig_choice.kept, "reported");
  EXPECT_EQ(out.rig_choice.reason, "beyond the tolerance");
  EXPECT_EQ(out.rig_choice.tolerance_px, 4.0);
  EXPECT_EQ(out.rig_choice.correction_px, (std::vector<double>{6.31, 8.09, 5.39}));
  std::string text = read_text(dir.file("c.json"));
  text.replace(text.find("\"reported\""), 10, "\"maybe\"");
  write_text(dir.file("bad.json"), text);
  try {
    (void)read_calibration(dir.file("bad.json"));
    ADD_FAILURE() << "a kept rig other than fitted or reported was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rig_choice.kept"), std::string::npos) << e.what();
  }
}

TEST(CalibrationIo, RoundTripKeepsTheColourGammas) {
  test::TempDir dir;
  const CalibrationFile in = with_colour();
  write_calibration(dir.file("c.json"), in);
  EXPECT_NE(read_text(dir.file("c.json")).find("\"schema_version\": 2"), std::string::npos);
  const CalibrationFile out = read_calibration(dir.file("c.json"));
  EXPECT_EQ(out.colour.reference_camera, 0);
  EXPECT_EQ(out.colour.views, 12);
  EXPECT_EQ(out.colour.gamma, in.colour.gamma);
  EXPECT_EQ(out.colour.samples, in.colour.samples);
  EXPECT_EQ(out.colour.rms_grey, in.colour.rms_grey);
  // Applied, the gammas reach the data set's image readers; switched off, they do not.
  Dataset d;
  d.rig = make_equilateral_rig({});
  apply_calibration(d, out, "c.json");
  EXPECT_EQ(d.colour_gamma, in.colour.gamma);
  apply_calibration(d, out, "c.json", false);
  EXPECT_TRUE(d.colour_gamma.empty());
  // Written without gammas, the file says so (null) and reads as no correction.
  write_calibration(dir.file("none.json"), sample());
  EXPECT_NE(read_text(dir.file("none.json")).find("\"colour\": null"), std::string::npos);
  EXPECT_TRUE(read_calibration(dir.file("none.json")).colour.empty());
}

TEST(CalibrationIo, AnOlderFileWithoutColourReadsAsNoCorrection) {
  test::TempDir dir;
  // A schema 1 file as earlier builds wrote it: no "colour" key.
  write_calibration(dir.file("c.json"), sample());
  std::string text = read_text(dir.file("c.json"));
  text = replace_number(text, "schema_version", "1");
  const std::string null_colour = "\"colour\": null,\n ";
  const auto colour = text.find(null_colour);
  ASSERT_NE(colour, std::string::npos) << text.substr(0, 200);
  text.erase(colour, null_colour.size());
  ASSERT_EQ(text.find("colour"), std::string::npos);
  write_text(dir.file("v1.json"), text);
  const CalibrationFile c = read_calibration(dir.file("v1.json"));
  EXPECT_TRUE(c.colour.empty());
  EXPECT_DOUBLE_EQ(c.rig.cameras[2].model.k1, 0.0123);
  Dataset d;
  d.rig = make_equilateral_rig({});
  d.colour_gamma = {{2, 2, 2}, {2, 2, 2}, {2, 2, 2}};
  apply_calibration(d, c, "v1.json");
  EXPECT_TRUE(d.colour_gamma.empty());
  // Schema 2 must say whether it has colour; a version this build does not know is refused.
  write_text(dir.file("v2.json"), replace_number(text, "schema_version", "2"));
  try {
    (void)read_calibration(dir.file("v2.json"));
    ADD_FAILURE() << "a schema 2 file without its colour key was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "colour") << e.what();
  }
  write_text(dir.file("v3.json"), replace_number(text, "schema_version", "3"));
  EXPECT_THROW((void)read_calibration(dir.file("v3.json")), InputError);
}

TEST(CalibrationIo, BadColourValuesAreRefusedNamingTheKey) {
  test::TempDir dir;
  write_calibration(dir.file("c.json"), with_colour());
  const std::string text = read_text(dir.file("c.json"));
  auto key_of = [&](const std::string& edited) {
    write_text(dir.file("bad.json"), edited);
    try {
      (void)read_calibration(dir.file("bad.json"));
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
      return e.key();
    }
    return std::string("accepted");
  };
  const std::string gamma1 = "\"gamma\": [\n   [\n    1.0,\n    1.0,\n    1.0\n   ],\n   [\n    ";
  ASSERT_NE(text.find(gamma1), std::string::npos) << text.substr(text.find("\"colour\""), 300);
  auto with_gamma1 = [&](const std::string& value) {
    std::string t = text;
    const auto at = t.find(gamma1) + gamma1.size();
    return t.replace(at, t.find(',', at) - at, value);
  };
  EXPECT_EQ(key_of(with_gamma1("0.8125")), "accepted");
  for (const char* bad : {"0", "-1.5", "0.01", "25", "1e300"})
    EXPECT_EQ(key_of(with_gamma1(bad)), "colour.gamma[1]") << bad;
  EXPECT_EQ(key_of(with_gamma1("\"x\"")), "colour.gamma[1]");
  EXPECT_EQ(key_of(replace_number(text, "reference_camera", "3")), "colour.reference_camera");
  EXPECT_EQ(key_of(replace_number(text, "reference_camera", "1")), "colour.gamma[1]");
  EXPECT_EQ(key_of(replace_number(text, "samples", "-4", "\"colour\"")), "colour.samples");
  EXPECT_EQ(key_of(replace_number(text, "rms_grey", "-0.5", "\"colour\"")), "colour.rms_grey");
  std::string two = text;  // gammas for two cameras of three
  const auto at = two.find(gamma1);
  const auto second = two.find("],", at + 20);
  two.erase(at + 10, second + 2 - (at + 10));
  EXPECT_EQ(key_of(two), "colour.gamma");
}

TEST(CalibrationIo, ReplacesTheReportedRigOnlyWhenItFits) {
  Dataset d;
  d.rig = make_equilateral_rig({});
  const CalibrationFile c = sample();
  apply_calibration(d, c, "c.json");
  EXPECT_DOUBLE_EQ(d.rig.cameras[0].model.fx, 501.25);
  CalibrationFile two = c;
  two.rig.cameras.pop_back();
  try {
    apply_calibration(d, two, "two.json");
    FAIL() << "a two-camera calibration was applied to a three-camera data set";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two.json"), std::string::npos);
  }
  CalibrationFile small = c;
  small.rig.cameras[1].model.width = 320;
  EXPECT_THROW(apply_calibration(d, small, "small.json"), InputError);
}

TEST(CalibrationIo, BadFilesNameTheFileAndKey) {
  test::TempDir dir;
  EXPECT_THROW((void)read_calibration(dir.file("missing.json")), IoError);
  write_text(dir.file("junk.json"), "{ not json");
  EXPECT_THROW((void)read_calibration(dir.file("junk.json")), IoError);
  write_calibration(dir.file("c.json"), sample());
  std::ifstream in(dir.file("c.json"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("evgrid-calibration");
  write_text(dir.file("other.json"), text.substr(0, at) + "evgrid-other" + text.substr(at + 18));
  try {
    (void)read_calibration(dir.file("other.json"));
    FAIL() << "a file of another format was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("format"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("other.json"), std::string::npos);
  }
}

// Found while fuzzing (docs/reliability.md): a whole-number key holding 1e300 was converted to
// int by nlohmann (undefined behaviour); now every whole-number key is range-checked.
TEST(CalibrationIo, AWholeNumberKeyOutOfRangeOrFractionalIsRefusedNamingIt) {
  test::TempDir dir;
  write_calibration(dir.file("c.json"), sample());
  std::ifstream in(dir.file("c.json"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string value : {"1e300", "-1e300", "640.5", "4294967936", "\"640\""}) {
    std::string edited = text;
    const auto at = edited.find("\"width\"");
    ASSERT_NE(at, std::string::npos);
    const auto colon = edited.find(':', at);
    const auto end = edited.find_first_not_of(" 0123456789", colon + 1);
    edited.replace(colon + 1, end - colon - 1, " " + value);
    write_text(dir.file("bad.json"), edited);
    try {
      (void)read_calibration(dir.file("bad.json"));
      ADD_FAILURE() << "width " << value << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "rig.cameras[0].model.width") << value << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace evg::io
