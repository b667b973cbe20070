// evgrid calibrate, and --calibration on the commands that read images, from the outside: a
// quick data set is self-calibrated, the refined rig travels into the ranges file and the map,
// and a calibration that does not fit the data set is refused, naming the file. The colour
// gammas it fits from the plain images match the simulator's (truth: each camera's gamma over
// the reference camera's), and the commands that read images use them unless told not to.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "evg/io/calibration_io.hpp"
#include "evg/io/dataset.hpp"
#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"
#include "quick_hallway_cli.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;

using evg::test::evgrid;

class CalibrateCli : public evg::test::QuickHallwayCli {};

TEST_F(CalibrateCli, RefinesTheRigAndStereoAndMapUseIt) {
  const std::string cal = tmp_->file("calibration.json");
  // No limit on the correction: the check alone decides (the quick run's fit moves cam2 by 5.7
  // px, within the default 8 px).
  CliRun r = evgrid("calibrate " + dataset() + " --out " + cal + " --tolerance 0", *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("reprojection RMS"), std::string::npos) << r.output;
  const evg::io::CalibrationFile c = evg::io::read_calibration(cal);
  ASSERT_GE(c.rms_per_round_px.size(), 2u);
  EXPECT_LT(c.rms_per_round_px.back(), 0.6 * c.rms_per_round_px.front());
  const evg::io::Dataset reported = evg::io::read_dataset(dataset());
  EXPECT_NE(c.rig.cameras[1].model.k1, reported.rig.cameras[1].model.k1);
  // The guard kept the fit and says so, in the log and in the file; the quick run has 8 views,
  // all used by the fit, so the check ran on the fit's own.
  EXPECT_EQ(c.rig_choice.kept, "fitted") << c.rig_choice.reason;
  EXPECT_NE(r.output.find("kept the fitted rig"), std::string::npos) << r.output;
  EXPECT_NE(c.rig_choice.reason.find("the fit's own views"), std::string::npos)
      << c.rig_choice.reason;
  ASSERT_EQ(c.rig_choice.correction_px.size(), 3u);
  EXPECT_EQ(c.rig_choice.tolerance_px, 0.0);
  // The quick hallway's gammas differ from 1 by up to 0.25 per camera; the fit comes within
  // 0.01 of their ratio to cam0's.
  ASSERT_FALSE(c.colour.empty());
  EXPECT_EQ(c.colour.reference_camera, 0);
  const evg::io::DatasetTruth truth = evg::io::read_truth(dataset());
  for (int cam = 1; cam < 3; ++cam)
    for (int ch = 0; ch < 3; ++ch) {
      const double expected = truth.cameras[cam].gamma[ch] / truth.cameras[0].gamma[ch];
      EXPECT_NEAR(c.colour.gamma[cam][ch], expected, 0.01) << "cam" << cam << " channel " << ch;
      EXPECT_GT(c.colour.samples[cam][ch], 500);
    }

  const std::string map = tmp_->file("map.evg");
  r = evgrid("map " + dataset() + " --calibration " + cal + " --out " + map, *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(map));
  r = evgrid(
      "stereo " + dataset() + " --views 0 --calibration " + cal + " --out " + tmp_->file("r.evr"),
      *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  // The same view without the colour correction sees other pixels, so ranges other features.
  r = evgrid("stereo " + dataset() + " --views 0 --calibration " + cal +
                 " --no-colour-correction --out " + tmp_->file("raw.evr"),
             *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream a(tmp_->file("r.evr"), std::ios::binary),
      b(tmp_->file("raw.evr"), std::ios::binary);
  const std::string corrected((std::istreambuf_iterator<char>(a)),
                              std::istreambuf_iterator<char>());
  const std::string as_is((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_NE(corrected, as_is);
}

TEST_F(CalibrateCli, NoColourWritesACalibrationWithoutGammas) {
  const std::string cal = tmp_->file("no-colour.json");
  const CliRun r =
      evgrid("calibrate " + dataset() + " --out " + cal + " --no-colour --rounds 1", *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(evg::io::read_calibration(cal).colour.empty());
}

TEST_F(CalibrateCli, AFitBeyondTheToleranceLeavesTheReportedRig) {
  const std::string cal = tmp_->file("refused.json");
  const CliRun r = evgrid("calibrate " + dataset() + " --out " + cal +
                              " --no-colour --rounds 1 --tolerance 0.01 --check-views 2",
                          *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("kept the reported rig"), std::string::npos) << r.output;
  const evg::io::CalibrationFile c = evg::io::read_calibration(cal);
  EXPECT_EQ(c.rig_choice.kept, "reported");
  EXPECT_NE(c.rig_choice.reason.find("tolerance of 0.01 px"), std::string::npos)
      << c.rig_choice.reason;
  EXPECT_DOUBLE_EQ(c.rig_choice.tolerance_px, 0.01);
  const evg::io::Dataset reported = evg::io::read_dataset(dataset());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.rig.cameras[i].model.k1, reported.rig.cameras[i].model.k1);
    EXPECT_GT(c.rig_choice.correction_px[i], 0.01);
  }
}

TEST_F(CalibrateCli, AFitMadeBeforeIsCheckedAsTheFitWouldBe) {
  const std::string fit = tmp_->file("fit-once.json"), again = tmp_->file("checked.json");
  const std::string common = " --no-colour --rounds 1 --tolerance 0";
  CliRun r = evgrid("calibrate " + dataset() + " --out " + fit + common, *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  r = evgrid("calibrate " + dataset() + " --out " + again + common + " --fitted " + fit, *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("self-calibration round"), std::string::npos) << r.output;  // no fit
  const evg::io::CalibrationFile a = evg::io::read_calibration(fit),
                                 b = evg::io::read_calibration(again);
  EXPECT_EQ(b.rig_choice.kept, a.rig_choice.kept);
  EXPECT_EQ(b.rig_choice.reason, a.rig_choice.reason);
  ASSERT_EQ(b.rig_choice.correction_px.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)  // the rig went through the file's decimal text
    EXPECT_NEAR(b.rig_choice.correction_px[i], a.rig_choice.correction_px[i], 1e-9);
  EXPECT_NEAR(b.rig.cameras[2].model.k1, a.rig.cameras[2].model.k1, 1e-15);
  // --fitted is for checking: not with --no-check, and never the output.
  r = evgrid("calibrate " + dataset() + " --out " + again + " --fitted " + fit + " --no-check",
             *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  r = evgrid("calibrate " + dataset() + " --out " + fit + " --fitted " + fit, *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
}

TEST_F(CalibrateCli, AMismatchedCalibrationIsRefusedNamingTheFile) {
  const std::string cal = tmp_->file("two_cameras.json");
  evg::io::CalibrationFile c;
  c.rig = evg::io::read_dataset(dataset()).rig;
  c.rig.cameras.pop_back();
  evg::io::write_calibration(cal, c);
  const std::string map = tmp_->file("refused.evg");
  const CliRun r = evgrid("map " + dataset() + " --calibration " + cal + " --out " + map, *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("two_cameras.json"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(map));
}

}  // namespace
