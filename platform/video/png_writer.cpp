/// \file png_writer.cpp
/// PNG through libpng's png_image API, which reports errors in a message buffer instead of the
/// longjmp of the classic API (which would skip C++ destructors).

#include "video/png_writer.hpp"

#include <png.h>

#include <cstring>
#include <string>

#include "io/output_file.hpp"

namespace talkface::platform::video {

core::Status write_png(const std::string& path, const core::ImageRgba8& image) {
  if (image.empty()) return core::Error{path + ": cannot write an empty image"};
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  // Encoded in memory (the first call sizes it), then written whole under a temporary name, so
  // a failed write never leaves half a PNG where a contact sheet or frame was.
  png_alloc_size_t size = 0;
  std::string bytes;
  bool ok = png_image_write_to_memory(&png, nullptr, &size, 0, image.pixels.data(), 4 * image.width,
                                      nullptr) != 0;
  if (ok) {
    bytes.resize(size);
    ok = png_image_write_to_memory(&png, bytes.data(), &size, 0, image.pixels.data(),
                                   4 * image.width, nullptr) != 0;
    bytes.resize(size);
  }
  const std::string message = png.message;
  png_image_free(&png);
  if (!ok) return core::Error{path + ": cannot encode PNG: " + message};
  return write_output_file(path, bytes);
}

core::Result<core::ImageRgba8> read_png_rgba(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0)
    return core::Error{path + ": cannot read PNG: " + std::string(png.message)};
  png.format = PNG_FORMAT_RGBA;
  core::ImageRgba8 image(static_cast<int>(png.width), static_cast<int>(png.height));
  const bool ok =
      png_image_finish_read(&png, nullptr, image.pixels.data(), 4 * image.width, nullptr) != 0;
  const std::string message = png.message;
  png_image_free(&png);
  if (!ok) return core::Error{path + ": cannot decode PNG: " + message};
  return image;
}

}  // namespace talkface::platform::video
