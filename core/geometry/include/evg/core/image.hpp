#pragma once
// Interleaved images: row-major, channels interleaved, (0, 0) top left.
#include <array>
#include <cstdint>
#include <vector>

namespace evg {

/// One 8-bit RGB colour.
using Rgb8 = std::array<std::uint8_t, 3>;

template <class T>
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, int c, T fill = T{})
      : width(w), height(h), channels(c), data(std::size_t(w) * h * c, fill) {}

  bool empty() const { return data.empty(); }
  std::size_t index(int x, int y, int c = 0) const {
    return (std::size_t(y) * width + x) * channels + c;
  }
  T& at(int x, int y, int c = 0) { return data[index(x, y, c)]; }
  const T& at(int x, int y, int c = 0) const { return data[index(x, y, c)]; }
  T* row(int y) { return data.data() + std::size_t(y) * width * channels; }
  const T* row(int y) const { return data.data() + std::size_t(y) * width * channels; }
};

using ImageU8 = Image<std::uint8_t>;    ///< 8-bit, values 0..255
using ImageU16 = Image<std::uint16_t>;  ///< 16-bit (instance ids, depth in mm)
using ImageF = Image<float>;            ///< float; colour in [0, 1], depth in metres

}  // namespace evg
