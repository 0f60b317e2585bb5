#include "talkface/core/warp/cpu_renderer.hpp"

#include <gtest/gtest.h>

#include <string>

#include "warp_fixture.hpp"

namespace talkface::core {
namespace {

struct EndCase {
  std::uint16_t a, b, c;
  int expect_key;
};

// c = 0 is key A and c = 1 is key B, bit for bit (PSNR reported as 999 for equal images).
TEST(CpuRendererTest, EndsOfEveryTransitionAreTheKeys) {
  const FaceModel& face = test::basic_face();
  const DisplacementBank& bank = test::basic_bank();
  FrameSampler sampler(bank);
  FrameGeometry g(bank.node_count());
  FrameDescription d;
  CpuRenderer renderer(512, 512);
  ImageRgba8 out(512, 512);
  for (const auto& [a, b] : test::ordered_pairs())
    for (const EndCase& c : {EndCase{0, 0, 0, 0}, EndCase{0, 0, 32768, 1}}) {
      ASSERT_TRUE(sampler.sample({std::uint16_t(a), std::uint16_t(b), c.c}, d, g));
      ASSERT_TRUE(renderer.render(face, test::basic_mesh(), bank.rest(), d, g, out));
      const int key = c.expect_key == 0 ? a : b;
      EXPECT_GE(psnr(out, face.keys[std::size_t(key)].image), 50.0) << a << "->" << b << " c=" << c.c;
      EXPECT_EQ(out.pixels, face.keys[std::size_t(key)].image.pixels);
    }
}

// Mid-way frames cover every pixel (alpha stays 255: no crack lets the black buffer through)
// and differ from both keys; written out for a look.
TEST(CpuRendererTest, MidFramesAreWholeAndInBetween) {
  const FaceModel& face = test::basic_face();
  const DisplacementBank& bank = test::basic_bank();
  FrameSampler sampler(bank);
  FrameGeometry g(bank.node_count());
  FrameDescription d;
  CpuRenderer renderer(512, 512);
  ImageRgba8 out(512, 512);
  for (const auto& [a, b] : test::ordered_pairs()) {
    ASSERT_TRUE(sampler.sample({std::uint16_t(a), std::uint16_t(b), 16384}, d, g));
    ASSERT_TRUE(renderer.render(face, test::basic_mesh(), bank.rest(), d, g, out));
    int holes = 0;
    for (std::size_t i = 3; i < out.pixels.size(); i += 4) holes += out.pixels[i] != 255;
    EXPECT_EQ(holes, 0);
    EXPECT_LT(psnr(out, face.keys[std::size_t(a)].image), 45.0);
    EXPECT_LT(psnr(out, face.keys[std::size_t(b)].image), 45.0);
    if (a == 0 && b == 1) {
      // For looking at; into the test temp folder, never the working tree.
      const std::string dir = ::testing::TempDir();
      test::write_ppm((dir + "cpu_renderer_CM_AA_mid.ppm").c_str(), out);
      test::write_ppm((dir + "cpu_renderer_CM.ppm").c_str(), face.keys[0].image);
      test::write_ppm((dir + "cpu_renderer_AA.ppm").c_str(), face.keys[1].image);
    }
  }
}

TEST(CpuRendererTest, RefusesMismatchedSizes) {
  const DisplacementBank& bank = test::basic_bank();
  FrameSampler sampler(bank);
  FrameGeometry g(bank.node_count());
  FrameDescription d;
  ASSERT_TRUE(sampler.sample({0, 1, 100}, d, g));
  CpuRenderer renderer(256, 256);
  ImageRgba8 out(256, 256);
  EXPECT_FALSE(renderer.render(test::basic_face(), test::basic_mesh(), bank.rest(), d, g, out));
}

}  // namespace
}  // namespace talkface::core
