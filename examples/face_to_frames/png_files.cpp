#include "png_files.hpp"

#include <png.h>

bool read_png(const std::string& path, talkface::core::ImageRgba8& out, std::string& error) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) {
    error = path + ": " + img.message;
    return false;
  }
  img.format = PNG_FORMAT_RGBA;
  out = talkface::core::ImageRgba8(int(img.width), int(img.height));
  if (!png_image_finish_read(&img, nullptr, out.pixels.data(), 0, nullptr)) {
    error = path + ": " + img.message;
    png_image_free(&img);
    return false;
  }
  return true;
}

bool write_png(const std::string& path, const talkface::core::ImageRgba8& image,
               std::string& error) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = png_uint_32(image.width);
  img.height = png_uint_32(image.height);
  img.format = PNG_FORMAT_RGBA;
  if (!png_image_write_to_file(&img, path.c_str(), 0, image.pixels.data(), 0, nullptr)) {
    error = path + ": " + img.message;
    return false;
  }
  return true;
}
