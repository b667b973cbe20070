#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/evidence/sensor_model.hpp"
#include "evg/test/fuzz_regressions.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::mapper {
namespace {

TEST(SensorModelJson, DefaultsValidate) { EXPECT_NO_THROW(SensorModel().validate()); }

TEST(SensorModelJson, EveryParameterRoundTripsThroughAFile) {
  test::TempDir tmp;
  SensorModel m;
  int n = 0;
  for (const auto& p : sensor_parameters())
    m.*p.member = p.lower + (p.upper - p.lower) * (0.1 + 0.01 * n++);
  m.min_range_m = 0.2;
  m.max_range_m = 9.0;
  m.histogram_bins = 23;
  save_sensor_model(tmp.file("m.json"), m);
  const SensorModel back = load_sensor_model(tmp.file("m.json"));
  for (const auto& p : sensor_parameters()) EXPECT_DOUBLE_EQ(back.*p.member, m.*p.member) << p.name;
  EXPECT_EQ(back.histogram_bins, 23);
}

TEST(SensorModelJson, AStreamReadsAsTheFileAndErrorsNameTheGivenName) {
  // load_sensor_model_from is what load_sensor_model calls and what the model fuzzer drives.
  test::TempDir tmp;
  SensorModel m;
  m.histogram_bins = 17;
  m.max_range_m = 8.5;
  save_sensor_model(tmp.file("m.json"), m);
  std::istringstream in(test::read_file(tmp.file("m.json")));
  const SensorModel back = load_sensor_model_from(in, "memory.json");
  EXPECT_EQ(back.histogram_bins, 17);
  EXPECT_DOUBLE_EQ(back.max_range_m, 8.5);
  std::istringstream bad(R"({"format": "evgrid-sensor-model", "version": 1, "bogus": 2})");
  try {
    (void)load_sensor_model_from(bad, "memory.json");
    ADD_FAILURE() << "an unknown key was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "memory.json");
    EXPECT_EQ(e.key(), "bogus");
  }
}

TEST(SensorModelJson, MissingKeysKeepDefaults) {
  const SensorModel m = sensor_model_from_json(
      R"({"format": "evgrid-sensor-model", "version": 1, "noise_sigma_grey": 0.7})");
  EXPECT_DOUBLE_EQ(m.noise_sigma_grey, 0.7);
  EXPECT_DOUBLE_EQ(m.occupied_weight, SensorModel().occupied_weight);
}

TEST(SensorModelJson, UnknownKeyNamesFileLineAndKey) {
  const std::string text =
      "{\n  \"format\": \"evgrid-sensor-model\",\n  \"version\": 1,\n  \"noise_sigma\": 0.5\n}\n";
  try {
    (void)sensor_model_from_json(text, "model.json");
    FAIL() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "model.json");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key(), "noise_sigma");
  }
}

TEST(SensorModelJson, OutOfRangeValueIsRejectedByKey) {
  try {
    (void)sensor_model_from_json(
        R"({"format": "evgrid-sensor-model", "version": 1, "noise_sigma_grey": -1})", "m.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "noise_sigma_grey");
  }
  EXPECT_THROW((void)sensor_model_from_json(R"({"format": "evgrid-sensor-model", "version": 1,
      "min_range_m": 3, "max_range_m": 2})"),
               InputError);
}

TEST(SensorModelJson, WrongFormatVersionOrSyntaxIsAnError) {
  EXPECT_THROW((void)sensor_model_from_json(R"({"format": "other", "version": 1})"), InputError);
  EXPECT_THROW((void)sensor_model_from_json(R"({"format": "evgrid-sensor-model", "version": 9})"),
               InputError);
  EXPECT_THROW((void)sensor_model_from_json("{not json"), InputError);
  EXPECT_THROW((void)sensor_model_from_json(
                   R"({"format": "evgrid-sensor-model", "version": 1, "histogram_bins": 2.5})"),
               InputError);
}

// Found while fuzzing (docs/reliability.md): a format that is no string threw nlohmann's type
// error (exit 70), a version of 1e300 was converted to int (undefined behaviour), and
// 2^32 + 10 histogram bins passed as 10.
TEST(SensorModelJson, MistypedFormatVersionAndBinsAreInputErrorsNamingTheKey) {
  const auto key_of = [](const std::string& text) {
    try {
      (void)sensor_model_from_json(text, "m.json");
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(key_of(R"({"format": 5, "version": 1})"), "format");
  EXPECT_EQ(key_of(R"({"format": "evgrid-sensor-model", "version": 1e300})"), "version");
  EXPECT_EQ(key_of(R"({"format": "evgrid-sensor-model", "version": "1"})"), "version");
  EXPECT_EQ(
      key_of(R"({"format": "evgrid-sensor-model", "version": 1, "histogram_bins": 4294967306})"),
      "histogram_bins");
}

TEST(SensorModelJson, FuzzFoundModelsAreRefusedNamingTheFile) {
  const auto files = test::fuzz_regressions("model");
  ASSERT_FALSE(files.empty());
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    test::expect_refused_naming_it(file, load_sensor_model);
  }
}

TEST(SensorModelJson, MissingFileIsAnIoError) {
  EXPECT_THROW((void)load_sensor_model("/nonexistent/model.json"), IoError);
}

}  // namespace
}  // namespace evg::mapper
