// make-face's picture side (platform/makeface): the crop, the key images and their points, the
// brightness match, the eye region's change that finds a blink (on the default face's own CM,
// AA and blink keys), and the face folder written whole.
#include "makeface/key_image.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "face/face_loader.hpp"
#include "makeface/face_folder.hpp"
#include "talkface/core/viseme.hpp"

namespace {

namespace fs = std::filesystem;
namespace core = talkface::core;
namespace mf = talkface::platform::makeface;
namespace pt = talkface::platform::track;

const core::FaceModel& default_face() {
  static const core::FaceModel face = [] {
    auto f = talkface::platform::face::load_face(std::string(TALKFACE_BUILD_ASSETS_DIR) +
                                                 "/faces/default");
    EXPECT_TRUE(f.ok());
    return std::move(f.value());
  }();
  return face;
}

const core::FaceKey& key(const std::string& name) {
  for (const auto& k : default_face().keys)
    if (k.name == name) return k;
  ADD_FAILURE() << "no key " << name;
  return default_face().keys.front();
}

TEST(EyeChange, SeesTheBlinkAndNotTheMouthOrTheHeadsShift) {
  const core::FaceKey& cm = key("CM");
  const pt::GrayFrame g = pt::to_gray(cm.image);
  EXPECT_EQ(mf::eye_change(g, cm.points, g, cm.points), 0.0);
  const double blink =
      mf::eye_change(pt::to_gray(key("blink").image), key("blink").points, g, cm.points);
  const double mouth = mf::eye_change(pt::to_gray(key("AA").image), key("AA").points, g, cm.points);
  // CM moved 3 px right and 2 px down, its points with it.
  pt::GrayFrame moved = g;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      moved.pixels[std::size_t(y * g.width + x)] = g.pixels[std::size_t(
          std::clamp(y - 2, 0, g.height - 1) * g.width + std::clamp(x - 3, 0, g.width - 1))];
  core::FeaturePoints moved_points = cm.points;
  for (auto& p : moved_points) p = {p.x + 3, p.y + 2};
  const double shifted = mf::eye_change(moved, moved_points, g, cm.points);
  std::printf("eye change: blink %.2f, AA %.2f, CM shifted %.2f grey levels\n", blink, mouth,
              shifted);
  EXPECT_GT(blink, 6.0) << "find_blink's min_rise";
  EXPECT_LT(mouth, 2.0);
  EXPECT_LT(shifted, 0.5);
}

TEST(CropKey, CopiesAFrameSizedBoxAndScalesPointsWithTheImage) {
  const core::FaceKey& aa = key("AA");
  const mf::KeyImage same = mf::crop_key(aa.image, aa.points, {0, 0, 912, 512}, 912, 512);
  EXPECT_EQ(same.image.pixels, aa.image.pixels);
  for (std::size_t i = 0; i < aa.points.size(); ++i) {
    EXPECT_FLOAT_EQ(same.points[i].x, aa.points[i].x);
    EXPECT_FLOAT_EQ(same.points[i].y, aa.points[i].y);
  }
  // The right half, at half size: x' = (x - 456) / 2.
  const mf::KeyImage half = mf::crop_key(aa.image, aa.points, {456, 0, 456, 512}, 228, 256);
  EXPECT_EQ(half.image.width, 228);
  EXPECT_NEAR(half.points[0].x, (aa.points[0].x - 456) / 2, 1e-4);
  EXPECT_NEAR(half.points[0].y, aa.points[0].y / 2, 1e-4);
  // A pixel of flat colour keeps it (the area average of equal pixels).
  EXPECT_EQ(half.image.at(200, 10)[0], aa.image.at(856, 20)[0]);
}

TEST(MatchBrightness, BringsADarkerKeyToTheLabelledFramesLevel) {
  const core::FaceKey& cm = key("CM");
  const double target = mf::face_luma(cm.image, cm.points);
  core::ImageRgba8 dark = cm.image;
  for (std::size_t i = 0; i < dark.pixels.size(); i += 4)
    for (std::size_t c = 0; c < 3; ++c) dark.pixels[i + c] = std::uint8_t(dark.pixels[i + c] * 0.8);
  const double gain = mf::match_brightness(dark, cm.points, target);
  EXPECT_NEAR(gain, 1.25, 0.01);
  EXPECT_NEAR(mf::face_luma(dark, cm.points), target, 0.6);
  core::ImageRgba8 same = cm.image;
  EXPECT_EQ(mf::match_brightness(same, cm.points, target), 1.0);
  EXPECT_EQ(same.pixels, cm.image.pixels);
}

TEST(Crop, ParsesAndPlacesTheBox) {
  auto c = mf::parse_crop("10,20,640,360", 1280, 720);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.value().x, 10);
  EXPECT_EQ(c.value().height, 360);
  for (const char* bad : {"", "1,2,3", "1,2,3,4,5", "a,b,c,d", "-1,0,100,100", "0,0,8,8",
                          "1200,0,100,100", "0,0,1280,721"})
    EXPECT_FALSE(mf::parse_crop(bad, 1280, 720).ok()) << bad;
  // The default: the points' box grown, at the keys' aspect, inside the frame.
  const core::FeaturePoints pts = key("CM").points;
  const std::vector<core::FeaturePoints> frames{pts};
  const mf::CropBox box = mf::default_crop(frames, 912, 512, 912.0 / 512.0);
  EXPECT_GE(box.x, 0);
  EXPECT_LE(box.x + box.width, 912);
  EXPECT_LE(box.y + box.height, 512);
  EXPECT_NEAR(double(box.width) / box.height, 912.0 / 512.0, 0.02);
  for (const auto& p : pts) {
    EXPECT_GT(p.x, box.x);
    EXPECT_LT(p.x, box.x + box.width);
    EXPECT_GT(p.y, box.y);
    EXPECT_LT(p.y, box.y + box.height);
  }
}

TEST(FaceFolder, IsWrittenWholeAndNeverOverAFace) {
  const fs::path dir =
      fs::temp_directory_path() / ("talkface_face_folder_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  mf::NewFace face;
  face.name = "made";
  face.grid = default_face().grid;
  for (const auto& k : default_face().keys) face.keys.push_back({k.name, k.image, k.points});
  face.report = "report\n";
  const fs::path out = dir / "made";
  ASSERT_TRUE(mf::write_face_folder(out.string(), face).ok());
  const auto back = talkface::platform::face::load_face_report(out.string());
  EXPECT_TRUE(back.face.has_value()) << (back.errors.empty() ? "" : back.errors[0].text());
  EXPECT_TRUE(fs::exists(out / "AE.json"));  // LabelMe beside the image
  EXPECT_TRUE(fs::exists(out / "make-face.txt"));
  // Again: refused, the face untouched; nothing left beside it.
  const auto again = mf::write_face_folder(out.string(), face);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("not empty"), std::string::npos);
  EXPECT_TRUE(talkface::platform::face::load_face_report(out.string()).face.has_value());
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path() != out;
  EXPECT_EQ(entries, 0);
  // No parent: refused before any work.
  EXPECT_FALSE(mf::check_new_face_dir((dir / "no" / "such").string()).ok());
  fs::remove_all(dir);
}

}  // namespace
