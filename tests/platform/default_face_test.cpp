// The generated default face: the keys differ where their visemes say they should, measured
// on the pixels (not on the generator's own numbers), and the generator is deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "face/face_loader.hpp"
#include "face/image_io.hpp"
#include "face_test_util.hpp"
#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/warp_metrics.hpp"

namespace talkface {
namespace {

namespace pf = platform::face;
using FP = core::FeaturePoint;

const core::FaceModel& face() {
  static const core::FaceModel f = [] {
    pf::FaceLoadOptions o;
    o.check_fold_overs = false;
    auto r = pf::load_face(test::default_face_dir().string(), o);
    if (!r) ADD_FAILURE() << r.error().message;
    return r ? std::move(r).value() : core::FaceModel{};
  }();
  return f;
}

const core::FaceKey& key(const char* name) { return face().keys.at(std::size_t(face().find_key(name))); }
core::Vec2 pt(const core::FaceKey& k, FP p) { return k.points[std::size_t(p)]; }

struct Rgb {
  float r, g, b;
};

Rgb bilinear(const core::ImageRgba8& img, float x, float y) {
  x = std::clamp(x - 0.5f, 0.f, float(img.width - 2));
  y = std::clamp(y - 0.5f, 0.f, float(img.height - 2));
  const int x0 = int(x), y0 = int(y);
  const float fx = x - float(x0), fy = y - float(y0);
  Rgb out{0, 0, 0};
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const float w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
      const auto* p = img.at(x0 + dx, y0 + dy);
      out.r += w * p[0];
      out.g += w * p[1];
      out.b += w * p[2];
    }
  return out;
}

/// Mean absolute difference (0..255) of the mouth regions of two keys, each sampled in its own
/// head frame (origin at the nose tip, x along the temples), so that the head-pose differences
/// between keys do not count.
double mouth_difference(const core::FaceKey& a, const core::FaceKey& b) {
  auto frame = [](const core::FaceKey& k) {
    const auto l = pt(k, FP::TempleLeft), r = pt(k, FP::TempleRight);
    const float ang = std::atan2(r.y - l.y, r.x - l.x);
    return std::array<float, 4>{pt(k, FP::NoseTip).x, pt(k, FP::NoseTip).y, std::cos(ang), std::sin(ang)};
  };
  const auto fa = frame(a), fb = frame(b);
  double sum = 0;
  int n = 0;
  for (float v = 20; v < 110; v += 1)      // below the nose: lips, chin
    for (float u = -80; u < 80; u += 1) {  // across the mouth
      auto at = [&](const std::array<float, 4>& f, const core::FaceKey& k) {
        return bilinear(k.image, f[0] + u * f[2] - v * f[3], f[1] + u * f[3] + v * f[2]);
      };
      const Rgb pa = at(fa, a), pb = at(fb, b);
      sum += std::abs(pa.r - pb.r) + std::abs(pa.g - pb.g) + std::abs(pa.b - pb.b);
      n += 3;
    }
  return sum / n;
}

bool is_teeth(const std::uint8_t* p) {
  const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
  return lo > 165 && hi - lo < 50;
}
bool is_dark(const std::uint8_t* p) { return 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2] < 75; }

/// Pixels of the mouth opening (dark inside or teeth) inside the box of a key's lip points.
int opening_pixels(const core::FaceKey& k) {
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (int i = 0; i < core::kLipPointCount; ++i) {
    const auto p = k.points[std::size_t(i)];
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  int n = 0;
  for (int y = int(y0); y <= int(y1); ++y)
    for (int x = int(x0); x <= int(x1); ++x) {
      const auto* p = k.image.at(x, y);
      n += is_dark(p) || is_teeth(p);
    }
  return n;
}

/// Teeth pixels below the top of the lower lip, over the middle half of the mouth: the upper
/// teeth resting on the lower lip (F/V) put them there; no other mouth should.
int teeth_over_lower_lip(const core::FaceKey& k) {
  const auto top = pt(k, FP::LowerLipTop), bottom = pt(k, FP::LowerLipBottom);
  const float half = 0.25f * (pt(k, FP::MouthRight).x - pt(k, FP::MouthLeft).x);
  int n = 0;
  for (int y = int(top.y + 1.5f); y <= int(0.5f * (top.y + bottom.y)); ++y)
    for (int x = int(top.x - half); x <= int(top.x + half); ++x) n += is_teeth(k.image.at(x, y));
  return n;
}

TEST(DefaultFace, PBMIsCloseToTheClosedMouthAndOpenVisemesAreNot) {
  const double pbm = mouth_difference(key("P"), key("CM"));
  for (const char* open : {"AA", "AE", "EH", "IY", "OW", "F", "TH", "W"}) {
    const double d = mouth_difference(key(open), key("CM"));
    EXPECT_LT(pbm * 2.5, d) << open << ": P-CM " << pbm << ", " << open << "-CM " << d;
  }
  EXPECT_LT(pbm, 3.0);
}

TEST(DefaultFace, AAHasTheLargestMouthOpening) {
  const int aa = opening_pixels(key("AA"));
  for (const auto& k : face().keys) {
    if (k.name == "AA") continue;
    EXPECT_GT(aa, opening_pixels(k)) << k.name;
  }
  EXPECT_GT(aa, 20 * opening_pixels(key("CM")) + 500);
}

TEST(DefaultFace, FShowsUpperTeethOverTheLowerLip) {
  EXPECT_GT(teeth_over_lower_lip(key("F")), 40);
  for (const auto& k : face().keys)
    if (k.name != "F") {
      EXPECT_LT(teeth_over_lower_lip(k), 5) << k.name;
    }
}

struct MouthRelation {
  const char* a;
  const char* b;
  const char* what;
  double (*measure)(const core::FaceKey&);
};

double width(const core::FaceKey& k) { return pt(k, FP::MouthRight).x - pt(k, FP::MouthLeft).x; }
double gap(const core::FaceKey& k) { return pt(k, FP::LowerLipTop).y - pt(k, FP::UpperLipBottom).y; }
double chin_drop(const core::FaceKey& k) { return pt(k, FP::Chin).y - pt(k, FP::NoseTip).y; }

TEST(DefaultFace, ShapesOfTheVisemeClassesHoldInThePoints) {
  // a's measure is larger than b's.
  const MouthRelation table[] = {
      {"CM", "W", "rounded lips are narrower", width},   {"CM", "UW", "rounded lips are narrower", width},
      {"CM", "OW", "rounded lips are narrower", width},  {"IY", "CM", "spread lips are wider", width},
      {"AA", "EH", "AA opens wider than EH", gap},       {"AA", "CM", "the jaw drops for AA", chin_drop},
      {"AY", "IY", "the jaw drops for AY", chin_drop},   {"TH", "P", "TH parts the lips", gap},
  };
  for (const auto& r : table) EXPECT_GT(r.measure(key(r.a)), r.measure(key(r.b)) + 2.0) << r.what;
}

TEST(DefaultFace, KeysDifferInHeadPoseByAFewPixels) {
  // Nose tips spread by a few pixels, never far: photographs, not a rigid rig.
  const auto cm = pt(key("CM"), FP::NoseTip);
  double max_shift = 0;
  for (const auto& k : face().keys) {
    const auto p = pt(k, FP::NoseTip);
    max_shift = std::max(max_shift, double(std::hypot(p.x - cm.x, p.y - cm.y)));
  }
  EXPECT_GT(max_shift, 1.5);
  EXPECT_LT(max_shift, 12.0);
}

// Every one of the 17 feature points aligns through the mesh the viewer sees: at c = 0.5 of
// every transition, A's pass and B's pass put each point within 1.5 px of each other (the
// issue's bound; more shows as a double image), with no fold-over, on the default mesh.
TEST(DefaultFace, EveryFeaturePointAlignsThroughTheMeshInEveryTransition) {
  const core::FaceModel& f = face();
  ASSERT_FALSE(f.keys.empty());
  auto mesh = core::build_face_mesh(f);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  ASSERT_TRUE(mesh.value().feature_aware());
  core::WarpMetrics all;
  const int k = int(f.keys.size());
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      auto m = core::measure_transition(f, mesh.value(), a, b, core::WarpSettings{});
      ASSERT_TRUE(m.ok()) << m.error().message;
      EXPECT_LE(m.value().mesh_misalign_all, 1.5f)
          << f.keys[std::size_t(a)].name << "<->" << f.keys[std::size_t(b)].name << ": "
          << core::feature_point_label(FP(m.value().worst_point));
      EXPECT_EQ(m.value().folds, 0) << f.keys[std::size_t(a)].name << "<->" << f.keys[std::size_t(b)].name;
      all.merge(m.value());
    }
  std::printf("default face, %d transitions, mesh %d nodes %d triangles: folds %d, min area %.3f, "
              "misalign c=0.5 RBF %.2f, mesh lips %.2f, chin/jaw %.2f, all %.2f px (%s)\n",
              k * (k - 1) / 2, mesh.value().node_count(), mesh.value().triangle_count(), all.folds,
              double(all.min_area_ratio), double(all.rbf_misalign), double(all.mesh_misalign_lips),
              double(all.mesh_misalign_jaw), double(all.mesh_misalign_all),
              std::string(core::feature_point_label(FP(all.worst_point))).c_str());
}

// What the player draws is the quantised bank, not the float maps: no ordered pair of the
// default face folds there either (rounding to 1/16 px used to tip one mouth triangle of
// Y->blink over, docs/warp.md), and the repair that prevents it keeps the bank within a few
// steps of the float path.
TEST(DefaultFace, TheQuantisedBankFoldsInNoTransition) {
  const core::FaceModel& f = face();
  ASSERT_FALSE(f.keys.empty());
  auto mesh = core::build_face_mesh(f);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  const core::WarpSettings s;
  auto bank = core::DisplacementBank::build(f, mesh.value(), s);
  ASSERT_TRUE(bank.ok()) << bank.error().message;
  EXPECT_EQ(bank.value().folds(), 0);
  const int k = int(f.keys.size()), n = mesh.value().node_count();
  int pairs = 0;
  float worst = 0;
  std::vector<core::Vec2> d(static_cast<std::size_t>(n));
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      if (a == b) continue;
      const auto q = bank.value().pair(a, b);
      for (int i = 0; i < n; ++i)
        d[std::size_t(i)] = {core::from_q4(q[std::size_t(2 * i)]), core::from_q4(q[std::size_t(2 * i + 1)])};
      EXPECT_EQ(core::count_inverted_triangles(mesh.value(), mesh.value().rest(a), d), 0)
          << f.keys[std::size_t(a)].name << "->" << f.keys[std::size_t(b)].name;
      auto ref = core::pair_displacements(f, mesh.value(), a, b, s);
      ASSERT_TRUE(ref.ok()) << ref.error().message;
      for (int i = 0; i < n; ++i)
        worst = std::max({worst, std::abs(d[std::size_t(i)].x - ref.value()[std::size_t(i)].x),
                          std::abs(d[std::size_t(i)].y - ref.value()[std::size_t(i)].y)});
      ++pairs;
    }
  EXPECT_EQ(pairs, k * (k - 1));
  EXPECT_LE(worst, (0.5f + float(core::kGridRepairSteps)) / float(core::kQ4One));
  std::printf("default face bank: %d ordered pairs, %s, fixed vs float at most %.4f px\n", pairs,
              core::fold_over_count(bank.value().folds()).c_str(), double(worst));
}

}  // namespace
}  // namespace talkface
