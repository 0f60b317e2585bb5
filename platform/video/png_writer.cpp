/// \file png_writer.cpp
/// PNG through libpng's png_image API, which reports errors in a message buffer instead of the
/// longjmp of the classic API (which would skip C++ destructors).

#include "video/png_writer.hpp"

#include <png.h>

#include <cstring>

namespace talkface::platform::video {

core::Status write_png(const std::string& path, const core::ImageRgba8& image) {
  if (image.empty()) return core::Error{path + ": cannot write an empty image"};
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  const bool ok = png_image_write_to_file(&png, path.c_str(), 0, image.pixels.data(),
                                          4 * image.width, nullptr) != 0;
  const std::string message = png.message;
  png_image_free(&png);
  if (!ok) return core::Error{path + ": cannot write PNG: " + message};
  return {};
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
