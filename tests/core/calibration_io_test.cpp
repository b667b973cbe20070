// The calibration file: round trip, replacing a data set's rig, and bad files rejected with
// the file and key named.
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
