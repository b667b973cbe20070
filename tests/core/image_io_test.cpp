#include <gtest/gtest.h>

#include <filesystem>

#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {

TEST(ImageIo, PngRoundTripsExactly) {
  test::TempDir tmp;
  ImageU8 img(17, 9, 3);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = std::uint8_t(i * 37);
  write_png(tmp.file("a.png"), img);
  const ImageU8 back = read_image_u8(tmp.file("a.png"));
  EXPECT_EQ(back.width, 17);
  EXPECT_EQ(back.channels, 3);
  EXPECT_EQ(back.data, img.data);
  // No temporary file is left beside it.
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(tmp.path())) (void)e, ++files;
  EXPECT_EQ(files, 1);
}

// 16-bit (instance ids, depth in mm): every value, the high byte included, comes back.
TEST(ImageIo, Png16RoundTripsEveryValueExactly) {
  test::TempDir tmp;
  ImageU16 img(256, 4, 1);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = std::uint16_t(i * 257 + i / 256);
  img.data.back() = 65535;
  write_png16(tmp.file("a.png"), img);
  const ImageU16 back = read_image_u16(tmp.file("a.png"));
  EXPECT_EQ(back.width, 256);
  EXPECT_EQ(back.height, 4);
  EXPECT_EQ(back.channels, 1);
  EXPECT_EQ(back.data, img.data);
}

TEST(ImageIo, ExrKeepsFloatDepth) {
  test::TempDir tmp;
  ImageF d(8, 4, 1);
  for (std::size_t i = 0; i < d.data.size(); ++i) d.data[i] = 0.1f + 1.37f * float(i);
  write_exr(tmp.file("d.exr"), d);
  const ImageF back = read_image_f32(tmp.file("d.exr"));
  EXPECT_EQ(back.data, d.data);
}

TEST(ImageIo, MissingFileNamesThePath) {
  try {
    read_image_u8("/nonexistent/x.png");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), "/nonexistent/x.png");
  }
}

}  // namespace evg::io
