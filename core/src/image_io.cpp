#include "evg/io/image_io.hpp"

#include <OpenImageIO/imageio.h>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"

namespace evg::io {
namespace {

template <class T>
Image<T> read_any(const std::string& path, OIIO::TypeDesc type) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw IoError(path, "cannot open image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image<T> img(spec.width, spec.height, spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, type, img.data.data()))
    throw IoError(path, "cannot read image: " + in->geterror());
  in->close();
  return img;
}

template <class T>
void write_any(const std::string& path, const Image<T>& img, OIIO::TypeDesc type,
               const char* compression) {
  if (img.empty()) throw IoError(path, "refusing to write an empty image");
  write_atomically(path, [&](const std::string& tmp) {
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out) throw IoError(path, "no image writer for this extension: " + OIIO::geterror());
    OIIO::ImageSpec spec(img.width, img.height, img.channels, type);
    if (compression) spec.attribute("compression", compression);
    if (!out->open(tmp, spec) || !out->write_image(type, img.data.data()) || !out->close())
      throw IoError(path, "cannot write image: " + out->geterror());
  });
}

}  // namespace

ImageU8 read_image_u8(const std::string& path) { return read_any<std::uint8_t>(path, OIIO::TypeDesc::UINT8); }
ImageF read_image_f32(const std::string& path) { return read_any<float>(path, OIIO::TypeDesc::FLOAT); }

void write_png(const std::string& path, const ImageU8& image) {
  write_any(path, image, OIIO::TypeDesc::UINT8, nullptr);
}

void write_exr(const std::string& path, const ImageF& image) {
  write_any(path, image, OIIO::TypeDesc::FLOAT, "zip");
}

}  // namespace evg::io
