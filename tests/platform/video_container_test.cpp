// The output container chooser of `render --out` (video/video_container.hpp): by extension, the
// refusal of a build without the encoder (with its suggestion), and the even-size rule of H.264
// in 4:2:0. Pure, so it runs in every configuration, with or without the encoder.

#include "video/video_container.hpp"

#include <gtest/gtest.h>

namespace {

using talkface::platform::video::check_container_size;
using talkface::platform::video::choose_container;
using talkface::platform::video::container_for_path;
using talkface::platform::video::VideoContainer;

TEST(VideoContainer, ChosenByExtension) {
  EXPECT_EQ(container_for_path("out/demo.mp4"), VideoContainer::Mp4);
  EXPECT_EQ(container_for_path("DEMO.MP4"), VideoContainer::Mp4);
  EXPECT_EQ(container_for_path("a.b.mkv"), VideoContainer::Mkv);
  EXPECT_EQ(container_for_path("x.Mkv"), VideoContainer::Mkv);
  EXPECT_EQ(container_for_path("x.y4m"), VideoContainer::Y4m);
  EXPECT_EQ(container_for_path("/dev/null"), VideoContainer::Y4m);
  EXPECT_EQ(container_for_path("mp4"), VideoContainer::Y4m);
  EXPECT_EQ(container_for_path("x.mp4.y4m"), VideoContainer::Y4m);
}

TEST(VideoContainer, WithEncoderEveryContainerIsTaken) {
  for (const char* p : {"x.mp4", "x.mkv", "x.y4m", "/dev/null"}) {
    auto c = choose_container(p, /*encoder_built=*/true);
    ASSERT_TRUE(c.ok()) << p << ": " << c.error().message;
    EXPECT_EQ(c.value(), container_for_path(p));
  }
}

TEST(VideoContainer, WithoutEncoderMp4SaysSoAndSuggestsY4m) {
  auto mp4 = choose_container("out/demo.mp4", /*encoder_built=*/false);
  ASSERT_FALSE(mp4.ok());
  EXPECT_NE(mp4.error().message.find("out/demo.mp4: this talkface was built without the video "
                                     "encoder"),
            std::string::npos)
      << mp4.error().message;
  EXPECT_NE(mp4.error().message.find("cannot write MP4"), std::string::npos);
  EXPECT_NE(mp4.error().message.find("--out out/demo.y4m"), std::string::npos);
  auto mkv = choose_container("talk.MKV", false);
  ASSERT_FALSE(mkv.ok());
  EXPECT_NE(mkv.error().message.find("cannot write Matroska"), std::string::npos);
  EXPECT_NE(mkv.error().message.find("--out talk.y4m"), std::string::npos);
  // Y4M needs no encoder.
  auto y4m = choose_container("out/demo.y4m", false);
  ASSERT_TRUE(y4m.ok());
  EXPECT_EQ(y4m.value(), VideoContainer::Y4m);
}

TEST(VideoContainer, EncodedSizeMustBeEven) {
  EXPECT_TRUE(check_container_size(VideoContainer::Mp4, 1280, 720).ok());
  EXPECT_TRUE(check_container_size(VideoContainer::Y4m, 641, 479).ok());
  auto odd = check_container_size(VideoContainer::Mp4, 641, 480);
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().message.find("--size 641x480"), std::string::npos) << odd.error().message;
  EXPECT_NE(odd.error().message.find("even width and height (e.g. 642x480"), std::string::npos)
      << odd.error().message;
  EXPECT_FALSE(check_container_size(VideoContainer::Mkv, 640, 479).ok());
}

}  // namespace
