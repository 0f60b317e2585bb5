// The face.json loader on any manifest text (load_face_report_from_text), over a folder that
// LLVMFuzzerInitialize fills with small real files: k.png (64x64 PNG), j.jpg (64x64 JPEG),
// s.png (32x32, for size mismatches), k.json (a LabelMe file for k.png), bad.png (corrupt).
// The fold-over check is off: it is the warp engine's, not the parser's, and would cost 702
// warps an input.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "face/face_loader.hpp"
#include "face/image_io.hpp"
#include "face/labelme.hpp"
#include "fuzz_support.hpp"

namespace {

std::string g_dir;

talkface::core::ImageRgba8 test_image(int side) {
  talkface::core::ImageRgba8 img(side, side);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      auto* p = img.at(x, y);
      p[0] = std::uint8_t(x * 4);
      p[1] = std::uint8_t(y * 4);
      p[2] = 128;
      p[3] = 255;
    }
  return img;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  using namespace talkface::platform::face;
  char tmpl[] = "/tmp/talkface-face-fuzz-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) std::abort();
  g_dir = tmpl;
  const fs::path d = g_dir;
  if (!write_png((d / "k.png").string(), test_image(64)) || !write_png((d / "s.png").string(), test_image(32)) ||
      !write_jpeg((d / "j.jpg").string(), test_image(64), 80))
    std::abort();
  // The CM key of the default face, scaled to 64x64 (mouth_left, mouth_right, ... nose_tip).
  static constexpr float kPoints[17][2] = {
      {25.75f, 44.5f}, {38.25f, 44.5f},  {32.0f, 43.47f}, {32.0f, 44.38f}, {32.0f, 44.56f}, {32.0f, 45.94f},
      {28.88f, 45.76f}, {35.12f, 45.76f}, {32.0f, 14.5f}, {43.45f, 25.62f}, {45.24f, 37.5f}, {42.49f, 47.75f},
      {32.0f, 53.5f},  {21.51f, 47.75f}, {18.76f, 37.5f}, {20.55f, 25.62f}, {32.0f, 38.0f}};
  talkface::core::FeaturePoints points{};
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = {kPoints[i][0], kPoints[i][1]};
  const std::string lm = write_labelme(points, "k.png", 64, 64);
  std::FILE* f = std::fopen((d / "k.json").c_str(), "wb");
  std::FILE* g = std::fopen((d / "bad.png").c_str(), "wb");
  if (f == nullptr || g == nullptr) std::abort();
  std::fwrite(lm.data(), 1, lm.size(), f);
  std::fwrite("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 1, 16, g);
  std::fclose(f);
  std::fclose(g);
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(g_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace talkface::platform::face;
  FaceLoadOptions options;
  options.check_fold_overs = false;
  const FaceLoadReport report = load_face_report_from_text(talkface::fuzz::as_text(data, size), g_dir, options);
  // Exactly one of: a face, or at least one error, each saying something.
  TALKFACE_FUZZ_CHECK(report.face.has_value() == report.errors.empty());
  for (const FaceError& e : report.errors) TALKFACE_FUZZ_CHECK(!e.reason.empty() && !e.text().empty());
  if (report.face) TALKFACE_FUZZ_CHECK(report.face->keys.size() >= 26);
  return 0;
}
