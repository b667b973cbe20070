// The PNG writer's settings, read back from the file itself: the row filters, and whether
// the zlib stream uses LZ77 matches, for each kind of content.
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {
namespace {

std::uint32_t be32(const std::vector<unsigned char>& b, std::size_t at) {
  return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 |
         std::uint32_t(b[at + 2]) << 8 | b[at + 3];
}

/// The concatenated IDAT payload: the zlib stream of the filtered rows.
std::vector<unsigned char> zlib_stream(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), {});
  std::vector<unsigned char> z;
  for (std::size_t at = 8; at + 12 <= b.size();) {
    const std::uint32_t length = be32(b, at);
    if (std::string(b.begin() + long(at) + 4, b.begin() + long(at) + 8) == "IDAT")
      z.insert(z.end(), b.begin() + long(at) + 8, b.begin() + long(at + 8 + length));
    at += 12 + length;
  }
  return z;
}

std::vector<unsigned char> inflated(const std::vector<unsigned char>& z, std::size_t size) {
  std::vector<unsigned char> out(size);
  uLongf n = uLongf(size);
  EXPECT_EQ(uncompress(out.data(), &n, z.data(), uLong(z.size())), Z_OK);
  out.resize(n);
  return out;
}

/// The filter byte that opens each row.
std::vector<int> row_filters(const std::string& path, int w, int h, int c) {
  const std::size_t row = 1 + std::size_t(w) * std::size_t(c);
  const auto rows = inflated(zlib_stream(path), row * std::size_t(h));
  std::vector<int> filters;
  for (std::size_t at = 0; at < rows.size(); at += row) filters.push_back(rows[at]);
  return filters;
}

ImageU8 noisy(int w, int h, int c) {
  ImageU8 img(w, h, c);
  std::uint32_t s = 12345;
  for (auto& v : img.data) s = s * 1664525u + 1013904223u, v = std::uint8_t(100 + (s >> 28));
  return img;
}

TEST(PngWriter, CameraImagesUseTheAverageFilterOnEveryRow) {
  test::TempDir tmp;
  write_png(tmp.file("a.png"), noisy(40, 30, 3), PngContent::kCameraImage);
  EXPECT_EQ(row_filters(tmp.file("a.png"), 40, 30, 3), std::vector<int>(30, 3));
}

TEST(PngWriter, LabelsAreNotFiltered) {
  test::TempDir tmp;
  write_png(tmp.file("a.png"), noisy(40, 30, 1), PngContent::kLabels);
  EXPECT_EQ(row_filters(tmp.file("a.png"), 40, 30, 1), std::vector<int>(30, 0));
}

// A repeating image is what LZ77 compresses best. Huffman codes alone (camera images) cannot
// shrink it below a bit a sample; pictures and labels, which use LZ77, go far below that.
TEST(PngWriter, OnlyCameraImagesGoWithoutLz77) {
  test::TempDir tmp;
  ImageU8 img(256, 64, 3);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = std::uint8_t((i * 7) % 61);
  const std::size_t bit_a_sample = img.data.size() / 8;
  for (PngContent c : {PngContent::kCameraImage, PngContent::kPicture, PngContent::kLabels}) {
    write_png(tmp.file("a.png"), img, c);
    const std::size_t bytes = zlib_stream(tmp.file("a.png")).size();
    if (c == PngContent::kCameraImage)
      EXPECT_GT(bytes, bit_a_sample);
    else
      EXPECT_LT(bytes, bit_a_sample / 2) << int(c);
    EXPECT_EQ(read_image_u8(tmp.file("a.png")).data, img.data) << int(c);
  }
}

TEST(PngWriter, RoundTripsGreyAndColour) {
  test::TempDir tmp;
  for (int c : {1, 3})
    for (PngContent content :
         {PngContent::kCameraImage, PngContent::kPicture, PngContent::kLabels}) {
      const ImageU8 img = noisy(13, 7, c);
      write_png(tmp.file("a.png"), img, content);
      const ImageU8 back = read_image_u8(tmp.file("a.png"));
      EXPECT_EQ(back.channels, c);
      EXPECT_EQ(back.data, img.data) << c << " channels, content " << int(content);
    }
}

// Alpha is refused: OpenImageIO would read it back premultiplied.
TEST(PngWriter, RefusesAlphaAndOtherChannelCounts) {
  test::TempDir tmp;
  for (int c : {2, 4, 5}) {
    EXPECT_THROW(write_png(tmp.file("a.png"), ImageU8(4, 4, c)), IoError) << c;
    EXPECT_FALSE(std::filesystem::exists(tmp.file("a.png")));
  }
}

TEST(PngWriter, NamesTheFileItCannotWrite) {
  try {
    write_png("/nonexistent/folder/a.png", noisy(4, 4, 3));
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), "/nonexistent/folder/a.png");
  }
}

}  // namespace
}  // namespace evg::io
