// evgrid likelihood from the outside, on the quick hallway: the built-in model's match-curve
// probabilities are overconfident, the fit lowers the log loss and the calibration error, and
// the fitted model it saves is what the JSON reports and what `evgrid map --model` reads.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"
#include "quick_hallway_cli.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;
using evg::test::evgrid;
using evg::test::read_json;

class LikelihoodCli : public evg::test::QuickHallwayCli {};

TEST_F(LikelihoodCli, TheFitLowersTheLogLossAndSavesTheModelItReports) {
  const std::string ranges = tmp_->file("l.evr"), json = tmp_->file("l.json"),
                    model = tmp_->file("fitted.json");
  CliRun r = evgrid("stereo " + dataset() + " --views 0-3 --out " + ranges, *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  r = evgrid("likelihood --truth " + dataset() + " --ranges " + ranges +
                 " --fit noise_sigma_grey,gross_error_probability --json " + json +
                 " --save-model " + model,
             *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = read_json(json);
  EXPECT_EQ(j["format"], "evgrid-likelihood");
  EXPECT_EQ(j["views"], 4);
  const auto& given = j["given"];
  const auto& fitted = j["fitted"];
  EXPECT_GT(given["features"].get<int>(), 1000);
  EXPECT_EQ(given["noise_sigma_grey"], 0.5);
  // Sigma 0.5 makes nearly every curve a delta: far more confident than right.
  EXPECT_GT(given["mean_confidence"].get<double>(), given["top_accuracy"].get<double>() + 0.1);
  EXPECT_LT(fitted["mean_log_loss"].get<double>(), given["mean_log_loss"].get<double>() - 1.0);
  EXPECT_LT(fitted["top_calibration_error"].get<double>(),
            given["top_calibration_error"].get<double>());
  EXPECT_EQ(given["bins"].size(), 10u);
  const nlohmann::json saved = read_json(model);
  EXPECT_EQ(saved["noise_sigma_grey"], j["fit"]["values"]["noise_sigma_grey"]);
  EXPECT_EQ(saved["gross_error_probability"], j["fit"]["values"]["gross_error_probability"]);

  // The saved model, read back as a given model, judges the same features the same way.
  r = evgrid("likelihood --truth " + dataset() + " --ranges " + ranges + " --model " + model +
                 " --json " + tmp_->file("again.json"),
             *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(read_json(tmp_->file("again.json"))["given"]["mean_log_loss"].get<double>(),
              fitted["mean_log_loss"].get<double>(), 1e-9);
}

TEST_F(LikelihoodCli, ViewsOutsideTheRangesFileAreNamedAndNothingIsWritten) {
  const std::string ranges = tmp_->file("v.evr"), json = tmp_->file("v.json");
  ASSERT_EQ(evgrid("stereo " + dataset() + " --views 0 --out " + ranges, *tmp_).status, 0);
  const CliRun r = evgrid(
      "likelihood --truth " + dataset() + " --ranges " + ranges + " --views 1 --json " + json,
      *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("v001"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(json));
}

}  // namespace
