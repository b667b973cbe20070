#pragma once
// A one-view data set whose truth is known by construction: a wall kTinyDepth away (z-depth)
// in every camera, carpet on the left half of the image, walls on the right, and one pixel
// (5, 5) that saw nothing. Shared by the range and likelihood scoring tests.
#include <filesystem>
#include <string>

#include "evg/core/rig.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/image_io.hpp"

namespace evg::metrics {

inline constexpr double kTinyDepth = 2.0;  ///< [m]

// Writes the data set into `dir` and returns its rig (64 x 48, equilateral, b = 0.12 m).
inline Rig write_tiny_truth_dataset(const std::string& dir) {
  EquilateralRigParams rp;
  rp.width = 64;
  rp.height = 48;
  io::Dataset ds;
  ds.name = "tiny";
  ds.rig = make_equilateral_rig(rp);
  io::ViewRecord v;
  v.id = "v000";
  for (int c = 0; c < 3; ++c) v.textured.push_back("t" + std::to_string(c) + ".png");
  ds.views.push_back(v);
  std::filesystem::create_directories(dir + "/truth");
  io::write_dataset(dir, ds);
  io::DatasetTruth truth;
  truth.rig = ds.rig;
  truth.cameras.resize(3);
  truth.material_names = {"carpet", "walls"};
  io::TruthView tv;
  tv.id = "v000";
  for (int c = 0; c < 3; ++c) {
    ImageF depth(64, 48, 1, float(kTinyDepth));
    ImageU8 material(64, 48, 1, 0);
    for (int y = 0; y < 48; ++y)
      for (int x = 32; x < 64; ++x) material.at(x, y) = 1;
    depth.at(5, 5) = 0.0f;  // a pixel that saw nothing
    tv.depth.push_back("truth/d" + std::to_string(c) + ".exr");
    tv.material.push_back("truth/m" + std::to_string(c) + ".png");
    io::write_exr(dir + "/" + tv.depth.back(), depth);
    io::write_png(dir + "/" + tv.material.back(), material);
  }
  truth.views.push_back(tv);
  io::write_truth(dir, truth);
  return ds.rig;
}

}  // namespace evg::metrics
