// Bad input is refused naming what is wrong: grids of different cell size or dims, pose
// arguments and pose files that do not parse.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "evg/core/error.hpp"
#include "evg/register/pose_text.hpp"
#include "evg/register/register.hpp"
#include "evg/test/temp_dir.hpp"

namespace {

using evg::InputError;
using evg::Pose;
using evg::Vec3;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(RegisterBadInput, GridsOfDifferentCellSizeAreRefusedNamingBoth) {
  evg::GridSpec a;
  a.dims = {16, 16, 8};
  a.cell_size = 0.04;
  evg::GridSpec b = a;
  b.cell_size = 0.05;
  const evg::DenseGrid<float> ga(a, 1.0f), gb(b, 1.0f);
  const std::string m = message_of([&] {
    (void)evg::mapper::register_grids(ga, gb, Pose::Identity(), {}, "stop3.evg", "working.evg");
  });
  EXPECT_NE(m.find("stop3.evg"), std::string::npos) << m;
  EXPECT_NE(m.find("working.evg"), std::string::npos) << m;
  EXPECT_NE(m.find("0.04"), std::string::npos) << m;
  EXPECT_NE(m.find("0.05"), std::string::npos) << m;
}

TEST(RegisterBadInput, GridsOfDifferentDimsAreRefused) {
  evg::GridSpec a;
  a.dims = {16, 16, 8};
  a.cell_size = 0.04;
  evg::GridSpec b = a;
  b.dims = {16, 16, 9};
  const evg::DenseGrid<float> ga(a, 1.0f), gb(b, 1.0f);
  const std::string m = message_of(
      [&] { (void)evg::mapper::register_grids(ga, gb, Pose::Identity(), {}, "p.evg", "w.evg"); });
  EXPECT_NE(m.find("16x16x9"), std::string::npos) << m;
}

TEST(RegisterBadInput, AnEmptyPartialMapIsRefused) {
  evg::GridSpec a;
  a.dims = {16, 16, 8};
  a.cell_size = 0.04;
  const evg::DenseGrid<float> empty(a, -2.0f), full(a, 1.0f);
  EXPECT_THROW((void)evg::mapper::register_grids(empty, full, Pose::Identity(), {}), InputError);
}

TEST(PoseArgument, SixNumbersAreMetresAndDegrees) {
  const Pose T = evg::mapper::parse_pose_argument("0.1,-0.2,0.3,0,0,90", "--init");
  EXPECT_LT((T.translation() - Vec3(0.1, -0.2, 0.3)).norm(), 1e-12);
  EXPECT_LT((T.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  const Vec3 rpy = evg::mapper::roll_pitch_yaw(evg::rotation_from_ypr(0.3, -0.2, 0.1));
  EXPECT_LT((rpy - Vec3(0.1, -0.2, 0.3)).norm(), 1e-12);
}

TEST(PoseArgument, ABadValueIsRefusedNamingTheKey) {
  for (const char* bad : {"0.1,0.2,0.3", "1,2,3,4,5,x", "1,2,3,4,5,6,", "1,2,3,4,5,nan"}) {
    const std::string m =
        message_of([&] { (void)evg::mapper::parse_pose_argument(bad, "--init"); });
    EXPECT_NE(m.find("--init"), std::string::npos) << bad << ": " << m;
  }
}

TEST(PoseFile, AFileThatDoesNotParseIsRefusedNamingFileAndLine) {
  const evg::test::TempDir tmp;
  const std::string path = tmp.file("init.txt");
  std::ofstream(path) << "# x y z qw qx qy qz\n0.1 0.2 0.3 1 0 0\n";  // six numbers
  std::string m = message_of([&] { (void)evg::mapper::parse_pose_argument(path, "--init"); });
  EXPECT_NE(m.find(path + ":2"), std::string::npos) << m;
  EXPECT_NE(m.find("--init"), std::string::npos) << m;

  std::ofstream(path) << "0.1 0.2 zero 1 0 0 0\n";
  m = message_of([&] { (void)evg::mapper::parse_pose_argument(path, "--init"); });
  EXPECT_NE(m.find("'zero'"), std::string::npos) << m;

  std::ofstream(path) << "0 0 0 2 0 0 0\n";
  m = message_of([&] { (void)evg::mapper::parse_pose_argument(path, "--init"); });
  EXPECT_NE(m.find("norm"), std::string::npos) << m;

  m = message_of([&] { (void)evg::mapper::parse_pose_argument(tmp.file("absent.txt"), "--init"); });
  EXPECT_NE(m.find("absent.txt"), std::string::npos) << m;
}

TEST(PoseFile, AGoodFileGivesItsPose) {
  const evg::test::TempDir tmp;
  const std::string path = tmp.file("init.txt");
  const double h = std::sqrt(0.5);
  std::ofstream(path) << "1 2 3 " << h << " 0 0 " << h << "  # a quarter turn about z\n";
  const Pose T = evg::mapper::parse_pose_argument(path, "--init");
  EXPECT_LT((T.translation() - Vec3(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((T.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-9);
}

}  // namespace
