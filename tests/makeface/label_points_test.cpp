// make-face's --label (makeface/label_points): the 17 points of one frame read with the checks a
// face folder's keys get (face/point_check), every problem in one error naming the file.
#include "makeface/label_points.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "face/labelme.hpp"

namespace {

namespace fs = std::filesystem;
namespace core = talkface::core;
namespace mf = talkface::platform::makeface;
using FP = core::FeaturePoint;

// An upright face in a 912x512 frame, every point in the order the checks want.
core::FeaturePoints upright() {
  core::FeaturePoints p{};
  auto set = [&](FP f, float x, float y) { p[std::size_t(f)] = {x, y}; };
  set(FP::MouthLeft, 420, 330);
  set(FP::MouthRight, 492, 330);
  set(FP::UpperLipTop, 456, 318);
  set(FP::UpperLipBottom, 456, 328);
  set(FP::LowerLipTop, 456, 330);
  set(FP::LowerLipBottom, 456, 344);
  set(FP::LowerLipLeft, 436, 340);
  set(FP::LowerLipRight, 476, 340);
  set(FP::Forehead, 456, 110);
  set(FP::TempleRight, 540, 170);
  set(FP::CheekRight, 540, 290);
  set(FP::JawRight, 520, 370);
  set(FP::Chin, 456, 410);
  set(FP::JawLeft, 392, 370);
  set(FP::CheekLeft, 372, 290);
  set(FP::TempleLeft, 372, 170);
  set(FP::NoseTip, 456, 270);
  return p;
}

class LabelPoints : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("label_points_test." + std::to_string(getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string labelme(const core::FeaturePoints& p, int w = 912, int h = 512) {
    return talkface::platform::face::write_labelme(p, "still.png", w, h);
  }
  // The error's message for `text`, or "" when it reads.
  std::string error_of(const std::string& name, const std::string& text) {
    const auto r = mf::read_label_points(write(name, text), 912, 512);
    return r.ok() ? "" : r.error().message;
  }
};

TEST_F(LabelPoints, ReadsAnUprightFace) {
  const auto r = mf::read_label_points(write("good.json", labelme(upright())), 912, 512);
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    EXPECT_EQ(r.value()[std::size_t(i)].x, upright()[std::size_t(i)].x) << i;
    EXPECT_EQ(r.value()[std::size_t(i)].y, upright()[std::size_t(i)].y) << i;
  }
}

TEST_F(LabelPoints, SwappedLabelsAreRefusedAsAFaceFolderRefusesThem) {
  core::FeaturePoints p = upright();
  std::swap(p[std::size_t(FP::MouthLeft)], p[std::size_t(FP::MouthRight)]);
  const std::string e = error_of("swapped.json", labelme(p));
  EXPECT_NE(e.find("swapped.json"), std::string::npos) << e;
  EXPECT_NE(e.find("mouth_left (492.0, 330.0) must be left of mouth_right (420.0, 330.0)"),
            std::string::npos)
      << e;
}

TEST_F(LabelPoints, EveryProblemIsNamedInOneError) {
  core::FeaturePoints p = upright();
  p[std::size_t(FP::NoseTip)] = {456, 600};  // below the frame
  std::string text = labelme(p);
  // Take the chin out: "chin" appears once, as its label.
  const auto at = text.find("\"chin\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 6, "\"ear\"");
  const std::string e = error_of("many.json", text);
  EXPECT_NE(e.find("unknown label \"ear\""), std::string::npos) << e;
  EXPECT_NE(e.find("feature point \"chin\" is missing"), std::string::npos) << e;
  EXPECT_NE(e.find("(456.0, 600.0) is outside the 912x512 image"), std::string::npos) << e;
  // Three problems, three lines, each naming the file.
  std::size_t lines = 0;
  for (std::size_t i = 0; (i = e.find("many.json", i)) != std::string::npos; ++i) ++lines;
  EXPECT_EQ(lines, 3u) << e;
}

TEST_F(LabelPoints, AStillOfAnotherSizeNotJsonAndNoFileAreErrors) {
  EXPECT_NE(error_of("small.json", labelme(upright(), 456, 256))
                .find("made for a 456x256 still, but the video's frames are 912x512"),
            std::string::npos);
  EXPECT_NE(error_of("junk.json", "not json at all").find("junk.json"), std::string::npos);
  const auto none = mf::read_label_points((dir / "absent.json").string(), 912, 512);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("absent.json"), std::string::npos) << none.error().message;
}

}  // namespace
