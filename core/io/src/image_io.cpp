#include "evg/io/image_io.hpp"

#include <OpenImageIO/imageio.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/read_limits.hpp"
#include "png_writer.hpp"

namespace evg::io {
namespace {

/// The header's size against the stated limits and this machine's memory, and (when given)
/// against the size the calibration expects.
void check_spec(const std::string& path, const OIIO::ImageSpec& spec, std::size_t bytes_each,
                const std::string& view_id, const std::string& camera, int width, int height) {
  if (spec.width < 1 || spec.height < 1 || spec.width > kMaxImageSide ||
      spec.height > kMaxImageSide || spec.nchannels < 1 || spec.nchannels > 4)
    throw IoError(path, "image of " + std::to_string(spec.width) + "x" +
                            std::to_string(spec.height) + " pixels and " +
                            std::to_string(spec.nchannels) + " channels is out of bounds (1.." +
                            std::to_string(kMaxImageSide) + " a side, 1..4 channels)");
  if (width > 0 && (spec.width != width || spec.height != height))
    throw InputError(path, 0, "view " + view_id + " camera " + camera,
                     "image is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                         " but the calibration says " + std::to_string(width) + "x" +
                         std::to_string(height));
  check_fits_in_memory(path, "pixels",
                       std::uint64_t(spec.width) * std::uint64_t(spec.height) *
                           std::uint64_t(spec.nchannels) * bytes_each);
}

template <class T>
Image<T> read_any(const std::string& path, OIIO::TypeDesc type, const std::string& view_id = "",
                  const std::string& camera = "", int width = 0, int height = 0) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw IoError(path, "cannot open image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  check_spec(path, spec, sizeof(T), view_id, camera, width, height);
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
    spec.attribute("DateTime", "");  // else OpenEXR files get a timestamp: same image, same bytes
    if (!out->open(tmp, spec) || !out->write_image(type, img.data.data()) || !out->close())
      throw IoError(path, "cannot write image: " + out->geterror());
  });
}

template <class T>
void write_png_any(const std::string& path, const Image<T>& image, PngContent content) {
  if (image.empty()) throw IoError(path, "refusing to write an empty image");
  write_atomically(path, [&](const std::string& tmp) {
    png_detail::write_png_file(tmp, path, image.data.data(), image.width, image.height,
                               image.channels, int(8 * sizeof(T)), content);
  });
}

}  // namespace

ImageU8 read_image_u8(const std::string& path) {
  return read_any<std::uint8_t>(path, OIIO::TypeDesc::UINT8);
}
ImageU16 read_image_u16(const std::string& path) {
  return read_any<std::uint16_t>(path, OIIO::TypeDesc::UINT16);
}
ImageF read_image_f32(const std::string& path) {
  return read_any<float>(path, OIIO::TypeDesc::FLOAT);
}

ImageU8 read_camera_image(const std::string& path, const std::string& view_id,
                          const std::string& camera, int width, int height) {
  return read_any<std::uint8_t>(path, OIIO::TypeDesc::UINT8, view_id, camera, width, height);
}

void write_png(const std::string& path, const ImageU8& image, PngContent content) {
  write_png_any(path, image, content);
}

void write_png16(const std::string& path, const ImageU16& image, PngContent content) {
  write_png_any(path, image, content);
}

void write_exr(const std::string& path, const ImageF& image) {
  // zlib level 1 rather than OpenEXR's default: half the time, files 2-8% larger.
  write_any(path, image, OIIO::TypeDesc::FLOAT, "zip:1");
}

void write_gif(const std::string& path, const std::vector<ImageU8>& frames,
               double frames_per_second) {
  if (frames.empty()) throw IoError(path, "refusing to write a GIF without frames");
  if (!(frames_per_second > 0)) throw IoError(path, "frames per second must be positive");
  for (const ImageU8& f : frames)
    if (f.width != frames[0].width || f.height != frames[0].height || f.channels != 3)
      throw IoError(path, "GIF frames must all be 3-channel images of one size");
  write_atomically(path, [&](const std::string& tmp) {
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out || !out->supports("multiimage")) throw IoError(path, "no animated GIF writer");
    OIIO::ImageSpec spec(frames[0].width, frames[0].height, 3, OIIO::TypeDesc::UINT8);
    const int fps[2] = {int(std::lround(frames_per_second * 100)), 100};  // a rational
    spec.attribute("FramesPerSecond", OIIO::TypeRational, fps);
    spec.attribute("gif:LoopCount", 0);  // forever
    const std::vector<OIIO::ImageSpec> specs(frames.size(), spec);
    if (!out->open(tmp, int(specs.size()), specs.data()))
      throw IoError(path, "cannot open GIF: " + out->geterror());
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if ((i > 0 && !out->open(tmp, spec, OIIO::ImageOutput::AppendSubimage)) ||
          !out->write_image(OIIO::TypeDesc::UINT8, frames[i].data.data()))
        throw IoError(path, "cannot write GIF frame " + std::to_string(i) + ": " + out->geterror());
    }
    if (!out->close()) throw IoError(path, "cannot close GIF: " + out->geterror());
  });
}

}  // namespace evg::io
