#include "face/image_io.hpp"

#include "io/file_io.hpp"
#include "video/png_writer.hpp"

#include <png.h>
// jpeglib.h needs FILE and size_t declared before it.
#include <jpeglib.h>
#include <cstdio>

#include <algorithm>
#include <csetjmp>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace talkface::platform::face {
namespace {

using core::Error;
using core::ImageRgba8;
using core::Result;

bool is_png(std::span<const std::uint8_t> b) {
  static constexpr std::uint8_t kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return b.size() >= 8 && std::memcmp(b.data(), kSig, 8) == 0;
}
bool is_jpeg(std::span<const std::uint8_t> b) {
  return b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff;
}

Result<ImageRgba8> decode_png(std::span<const std::uint8_t> bytes, const std::string& name) {
  // The simplified libpng API does its own setjmp/longjmp inside libpng and reports failure
  // through its return value, so no C++ frame is ever jumped over.
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()))
    return Error{name + ": corrupt PNG: " + img.message};
  if (img.width == 0 || img.height == 0 || img.width > kMaxImageSide ||
      img.height > kMaxImageSide) {
    png_image_free(&img);
    return Error{name + ": PNG size " + std::to_string(img.width) + "x" +
                 std::to_string(img.height) + " out of range"};
  }
  img.format = PNG_FORMAT_RGBA;
  ImageRgba8 out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.pixels.data(), 0, nullptr)) {
    std::string msg = img.message;
    png_image_free(&img);
    return Error{name + ": truncated or corrupt PNG: " + msg};
  }
  // Warnings (for example a known-bad sRGB profile, common in camera files) are accepted;
  // truncation and corrupt critical data are errors and fail finish_read above.
  png_image_free(&img);
  return out;
}

/// libjpeg reports errors through a callback that must not return: longjmp back to the
/// decoder's setjmp. Warnings (premature end of data, corrupt entropy data) are fatal too.
struct JpegErrorMgr {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void jpeg_error_exit(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<JpegErrorMgr*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

void jpeg_emit_message(j_common_ptr cinfo, int level) {
  if (level < 0) jpeg_error_exit(cinfo);  // warnings mean damaged data
}

/// Decodes into `out`, which the caller owns; no C++ object lives between setjmp and the
/// libjpeg frames that may longjmp. Returns false with `msg` filled on failure.
bool decode_jpeg_into(const std::uint8_t* data, unsigned long size, ImageRgba8* out, char* msg) {
  jpeg_decompress_struct cinfo;
  JpegErrorMgr err;
  cinfo.err = jpeg_std_error(&err.base);
  err.base.error_exit = jpeg_error_exit;
  err.base.emit_message = jpeg_emit_message;
  err.message[0] = 0;
  if (setjmp(err.jump)) {
    std::strncpy(msg, err.message, JMSG_LENGTH_MAX);
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, data, size);
  jpeg_read_header(&cinfo, TRUE);
  cinfo.out_color_space = JCS_RGB;
  if (cinfo.image_width == 0 || cinfo.image_height == 0 ||
      cinfo.image_width > unsigned(kMaxImageSide) || cinfo.image_height > unsigned(kMaxImageSide)) {
    std::snprintf(msg, JMSG_LENGTH_MAX, "JPEG size %ux%u out of range", cinfo.image_width,
                  cinfo.image_height);
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  jpeg_start_decompress(&cinfo);
  const int w = static_cast<int>(cinfo.output_width);
  const int h = static_cast<int>(cinfo.output_height);
  *out = ImageRgba8(w, h);
  // Each RGB row is decoded into the front of its own RGBA row and widened in place from the
  // right, so that no buffer with a destructor lives between here and a possible longjmp.
  while (cinfo.output_scanline < cinfo.output_height) {
    const int y = static_cast<int>(cinfo.output_scanline);
    std::uint8_t* dst = out->at(0, y);
    JSAMPROW rows[1] = {dst};
    jpeg_read_scanlines(&cinfo, rows, 1);
    for (int x = w - 1; x >= 0; --x) {
      dst[4 * x + 3] = 255;
      dst[4 * x + 2] = dst[3 * x + 2];
      dst[4 * x + 1] = dst[3 * x + 1];
      dst[4 * x + 0] = dst[3 * x + 0];
    }
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return true;
}

Result<ImageRgba8> decode_jpeg(std::span<const std::uint8_t> bytes, const std::string& name) {
  ImageRgba8 out;
  char msg[JMSG_LENGTH_MAX] = {0};
  if (!decode_jpeg_into(bytes.data(), static_cast<unsigned long>(bytes.size()), &out, msg))
    return Error{name + ": truncated or corrupt JPEG: " + msg};
  return out;
}

}  // namespace

Result<ImageRgba8> decode_image(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.empty()) return Error{name + ": empty file"};
  if (is_png(bytes)) return decode_png(bytes, name);
  if (is_jpeg(bytes)) return decode_jpeg(bytes, name);
  return Error{name + ": not a PNG or JPEG image"};
}

Result<ImageRgba8> read_image(const std::string& path) {
  auto data = read_file(path);
  if (!data) return data.error();
  return decode_image(data.value(), path);
}

// One PNG writer for the project: video's (png_image API, frees its state on every path).
core::Status write_png(const std::string& path, const ImageRgba8& image) {
  return video::write_png(path, image);
}

namespace {

/// Encodes into a buffer that libjpeg allocates (freed by the caller with free()); false on a
/// libjpeg error. As with decoding, no C++ object lives across the setjmp.
bool encode_jpeg(const ImageRgba8* image, int quality, const std::vector<std::uint8_t>* rgb,
                 unsigned char** out, unsigned long* out_size, char* msg) {
  jpeg_compress_struct cinfo;
  JpegErrorMgr err;
  cinfo.err = jpeg_std_error(&err.base);
  err.base.error_exit = jpeg_error_exit;
  err.message[0] = 0;
  if (setjmp(err.jump)) {
    std::strncpy(msg, err.message, JMSG_LENGTH_MAX);
    jpeg_destroy_compress(&cinfo);
    return false;
  }
  jpeg_create_compress(&cinfo);
  jpeg_mem_dest(&cinfo, out, out_size);
  cinfo.image_width = static_cast<JDIMENSION>(image->width);
  cinfo.image_height = static_cast<JDIMENSION>(image->height);
  cinfo.input_components = 3;
  cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row[1] = {const_cast<JSAMPLE*>(rgb->data() + std::size_t(cinfo.next_scanline) *
                                                              std::size_t(image->width) * 3)};
    jpeg_write_scanlines(&cinfo, row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  return true;
}

}  // namespace

core::Status write_jpeg(const std::string& path, const ImageRgba8& image, int quality) {
  if (image.empty()) return Error{path + ": refusing to write an empty image"};
  std::vector<std::uint8_t> rgb(std::size_t(image.width) * std::size_t(image.height) * 3);
  for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i)
    for (int c = 0; c < 3; ++c) rgb[3 * i + std::size_t(c)] = image.pixels[4 * i + std::size_t(c)];
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  char msg[JMSG_LENGTH_MAX] = {0};
  const bool ok = encode_jpeg(&image, std::clamp(quality, 1, 100), &rgb, &buf, &size, msg);
  std::string bytes;
  if (ok) bytes.assign(reinterpret_cast<const char*>(buf), size);
  std::free(buf);
  if (!ok) return Error{path + ": cannot encode JPEG: " + msg};
  return write_file_atomic(path, bytes);
}

}  // namespace talkface::platform::face
