// Co-articulation measured on the default face's mesh: the lip nodes of the frames the
// dominance model produces (through FrameSampler, as render and run draw them) against the
// paper's pairwise blend, over a table of sentences read with the real lexicon.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "default_render_face.hpp"
#include "head_extremes.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/warp/cpu_renderer.hpp"
#include "talkface/core/warp/frame_sampler.hpp"
#include "talkface/core/warp/head_rig.hpp"

namespace talkface {
namespace {

using core::Coarticulation;
using FP = core::FeaturePoint;

// The default face and the lexicon, loaded once for the whole binary (default_render_face.hpp).
const platform::render::RenderFace& face() { return test::default_render_face(); }
const core::Lexicon& lexicon() { return test::build_lexicon(); }

core::Track track_of(const std::string& text) {
  const core::NormalizedText t = core::normalize_text(text);
  return core::Track(core::time_utterance(core::phonemize(t, lexicon(), nullptr), {}));
}

// The sentences of the tests: bilabials and labiodentals next to open vowels, to the rounded W,
// at the start and end of words and phrases, in clusters ("amp", "of Boston").
const char* const kSentences[] = {
    "Bob, pass me the bread and butter, please.",
    "My mom made a map of Boston.",
    "Five very fine violins.",
    "A big puppy bit the mop.",
    "Stew is brewing in the blue pot.",
    "The spoon moved slowly over the bowl.",
    "Please remember to bring your umbrella tomorrow.",
    "Maybe baby, maybe.",
    "Pop up, bump, amp.",
    "Hello, how are you today?",
    "We have a few very vivid photos of them.",
    "The happy family moved far away from the farm.",
};

/// The lip geometry of one frame: each lip node at the blend of its passes' positions, which
/// is where the picture shows it (docs/warp.md: the passes put a node in nearly one place).
struct Lips {
  float gap = 0;    ///< inner lip gap, lower_lip_top.y - upper_lip_bottom.y (px)
  float width = 0;  ///< mouth_right.x - mouth_left.x (px)
  std::array<float, 2 * core::kLipPointCount> nodes{};
};

class Frames {
 public:
  Frames() : sampler_(face().bank), geometry_(face().bank.node_count()) {}

  /// Samples the sampler's frame for `b`; false when it refuses it.
  bool sample(const core::VisemeBlend& b) {
    if (!sampler_.describe(test::blend_state(face().face, b), desc_)) return false;
    sampler_.positions(desc_, geometry_);
    return true;
  }

  Lips lips() const {
    Lips l;
    const auto& nodes = face().mesh.feature_nodes;
    for (int p = 0; p < desc_.pass_count; ++p) {
      const float w = float(desc_.passes[p].blend_q15) / float(core::kQ15One);
      for (int f = 0; f < core::kLipPointCount; ++f) {
        const std::size_t n = std::size_t(nodes[std::size_t(f)]);
        l.nodes[std::size_t(2 * f)] += w * float(geometry_.positions[p][2 * n]) / 16.f;
        l.nodes[std::size_t(2 * f + 1)] += w * float(geometry_.positions[p][2 * n + 1]) / 16.f;
      }
    }
    auto at = [&](FP f, int c) { return l.nodes[std::size_t(2 * int(f) + c)]; };
    l.gap = at(FP::LowerLipTop, 1) - at(FP::UpperLipBottom, 1);
    l.width = at(FP::MouthRight, 0) - at(FP::MouthLeft, 0);
    return l;
  }

  Lips lips_at(const core::Track& track, double t, Coarticulation mode) {
    EXPECT_TRUE(sample(track.sample(t, mode))) << t;
    return lips();
  }

  /// Triangles of the mesh that are inverted (area <= 0) in any pass of the last frame.
  int inverted() const {
    int n = 0;
    for (int p = 0; p < desc_.pass_count; ++p)
      for (const auto& t : face().mesh.triangles) n += area2(geometry_.positions[p], t) <= 0;
    return n;
  }

  /// The last frame under the head transform `t`, each pass's nodes moved by their head weights
  /// two ways: in float, as the vertex shader moves them (the geometry, which the pairs' check
  /// HeadRig.NothingFoldsAtTheExtremesInAnyTransition also uses), and as the CPU reference
  /// moves them (apply_head, rounded to 1/16 px).
  struct HeadCheck {
    int folded = 0;               ///< triangles with area <= 0 in the geometry, over the passes
    double worst_ratio = 1;       ///< smallest area there / the area at the pass key's rest
    double worst_px2 = 1e9;       ///< smallest signed area there, px^2
    int border_moved = 0;         ///< border nodes (locked) the head moved, over the passes
    int rounding_flips = 0;       ///< triangles upright in the geometry, not in the CPU's positions
    double largest_flip_px2 = 0;  ///< the largest |area| of those, px^2
    int coverage_defects = 0;     ///< pixel centres the CPU's moved passes cover other than once
  };
  HeadCheck under_head(const core::HeadTransform& t) {
    const auto& mesh = face().mesh;
    constexpr double kQ4Area = 2.0 * core::kQ4One * core::kQ4One;  // area2 units per px^2
    HeadCheck h;
    const std::size_t n_nodes = mesh.nodes.size();
    moved_.resize(2 * n_nodes);
    geometry_px_.resize(n_nodes);
    for (int p = 0; p < desc_.pass_count; ++p) {
      const auto& pos = geometry_.positions[p];
      core::apply_head(t, mesh.head_weights, pos, moved_);
      for (std::size_t n = 0; n < n_nodes; ++n)
        geometry_px_[n] = core::head_move(
            t, mesh.head_weights[n],
            {float(pos[2 * n]) / core::kQ4One, float(pos[2 * n + 1]) / core::kQ4One});
      const auto rest = face().bank.rest(desc_.passes[p].key);
      bool flipped = false;
      for (const auto& tri : mesh.triangles) {
        const core::Vec2 a = geometry_px_[tri[0]], b = geometry_px_[tri[1]],
                         c = geometry_px_[tri[2]];
        const double g = double(b.x - a.x) * double(c.y - a.y) -
                         double(b.y - a.y) * double(c.x - a.x);  // twice the area, px^2
        h.folded += g <= 0;
        h.worst_ratio = std::min(h.worst_ratio, g * kQ4Area / 2 / double(area2(rest, tri)));
        h.worst_px2 = std::min(h.worst_px2, g / 2);
        const std::int64_t r = area2(moved_, tri);
        if (g > 0 && r <= 0) {
          ++h.rounding_flips;
          h.largest_flip_px2 = std::max(h.largest_flip_px2, -double(r) / kQ4Area);
          flipped = true;
        }
      }
      for (std::size_t n = 0; n < n_nodes; ++n)
        h.border_moved += mesh.locks[n] != core::kLockNone &&
                          (moved_[2 * n] != pos[2 * n] || moved_[2 * n + 1] != pos[2 * n + 1] ||
                           geometry_px_[n].x * core::kQ4One != float(pos[2 * n]) ||
                           geometry_px_[n].y * core::kQ4One != float(pos[2 * n + 1]));
      if (flipped) {  // what a flip costs the picture: pixel centres covered twice or not at all
        const int w = face().face.width(), ht = face().face.height();
        coverage_.assign(std::size_t(w) * std::size_t(ht), 0);
        core::rasterize_coverage(mesh, moved_, w, ht, coverage_);
        h.coverage_defects += int(std::count_if(coverage_.begin(), coverage_.end(),
                                                [](std::uint8_t c) { return c != 1; }));
      }
    }
    return h;
  }

  const core::FrameDescription& description() const { return desc_; }

 private:
  // Twice the signed area of triangle t at Q12.4 positions pos (Q4^2 units; > 0 upright).
  static std::int64_t area2(std::span<const std::int16_t> pos,
                            const std::array<std::uint16_t, 3>& t) {
    auto x = [&](int i) { return std::int64_t(pos[std::size_t(2 * t[std::size_t(i)])]); };
    auto y = [&](int i) { return std::int64_t(pos[std::size_t(2 * t[std::size_t(i)] + 1)]); };
    return (x(1) - x(0)) * (y(2) - y(0)) - (y(1) - y(0)) * (x(2) - x(0));
  }

  core::FrameSampler sampler_;
  core::FrameGeometry geometry_;
  core::FrameDescription desc_;
  std::vector<std::int16_t> moved_;
  std::vector<core::Vec2> geometry_px_;
  std::vector<std::uint8_t> coverage_;
};

float key_gap(core::Viseme v) {
  const auto& p = face().face.keys[std::size_t(platform::render::key_of(face().face, v))].points;
  return p[std::size_t(FP::LowerLipTop)].y - p[std::size_t(FP::UpperLipBottom)].y;
}
float key_width(core::Viseme v) {
  const auto& p = face().face.keys[std::size_t(platform::render::key_of(face().face, v))].points;
  return p[std::size_t(FP::MouthRight)].x - p[std::size_t(FP::MouthLeft)].x;
}

// At the target of every P/B/M (and F/V) of every sentence the lips close to within 1 px of
// the key's own lip gap: the labials dominate their neighbours, open vowels included.
TEST(CoarticulationFaceTest, EveryLabialCloses) {
  Frames frames;
  int labials = 0;
  for (const char* s : kSentences) {
    const core::Track track = track_of(s);
    for (const core::TrackKey& k : track.keys()) {
      if (k.viseme != core::Viseme::P && k.viseme != core::Viseme::F) continue;
      ++labials;
      const Lips l = frames.lips_at(track, k.time, Coarticulation::On);
      EXPECT_LE(std::abs(l.gap - key_gap(k.viseme)), 1.0f)
          << s << ": " << core::viseme_name(k.viseme) << " at " << k.time << " s, gap " << l.gap
          << " px, key " << key_gap(k.viseme) << " px";
    }
  }
  EXPECT_GE(labials, 40);
}

// Lip rounding is anticipated across the consonants before a rounded vowel: at the consonant
// right before UW the mouth is narrower than at the same consonant before IY, by at least a
// third of the UW-IY width difference of the keys ("stew" is rounded at its t, "stee" is not).
TEST(CoarticulationFaceTest, RoundingIsAnticipated) {
  struct Pair {
    const char* rounded;
    const char* spread;
  };
  const Pair pairs[] = {{"stew", "steep"}, {"two", "tea"}, {"shoe", "she"},  {"who", "he"},
                        {"do", "dee"},     {"zoo", "zee"}, {"soon", "seen"}, {"snoop", "sneak"}};
  const float need = (key_width(core::Viseme::IY) - key_width(core::Viseme::UW)) / 3;
  Frames frames;
  auto width_before = [&](const char* word, core::Viseme vowel, Coarticulation mode) {
    const core::Track track = track_of(word);
    const auto& keys = track.keys();
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i].viseme == vowel) return frames.lips_at(track, keys[i - 1].time, mode).width;
    ADD_FAILURE() << word << " has no " << core::viseme_name(vowel);
    return 0.f;
  };
  for (const Pair& p : pairs) {
    const float r = width_before(p.rounded, core::Viseme::UW, Coarticulation::On);
    const float s = width_before(p.spread, core::Viseme::IY, Coarticulation::On);
    EXPECT_GE(s - r, need) << p.rounded << " " << r << " px, " << p.spread << " " << s << " px";
    // The pairwise blend shows the consonant's own key there: no anticipation at all.
    EXPECT_NEAR(width_before(p.rounded, core::Viseme::UW, Coarticulation::Off),
                width_before(p.spread, core::Viseme::IY, Coarticulation::Off), 1.0f)
        << p.rounded;
  }
}

/// RMS of the third difference of the lip nodes over frames at 60 fps (px per frame^3).
double rms_jerk(const core::Track& track, Coarticulation mode, Frames& frames) {
  const int n = int(std::ceil(track.duration() * 60));
  std::vector<Lips> l;
  for (int i = 0; i <= n; ++i) l.push_back(frames.lips_at(track, i / 60.0, mode));
  double sum = 0;
  int count = 0;
  for (std::size_t i = 3; i < l.size(); ++i)
    for (std::size_t j = 0; j < l[i].nodes.size(); ++j) {
      const double d =
          l[i].nodes[j] - 3.0 * l[i - 1].nodes[j] + 3.0 * l[i - 2].nodes[j] - l[i - 3].nodes[j];
      sum += d * d;
      ++count;
    }
  return std::sqrt(sum / std::max(count, 1));
}

// Smoother than the pairwise blend: the RMS jerk of the lip nodes over each sentence is lower.
TEST(CoarticulationFaceTest, LipsMoveMoreSmoothlyThanPairwise) {
  Frames frames;
  for (const char* s : kSentences) {
    const core::Track track = track_of(s);
    const double on = rms_jerk(track, Coarticulation::On, frames);
    const double off = rms_jerk(track, Coarticulation::Off, frames);
    EXPECT_LT(on, off) << s;
    std::printf("jerk %.3f vs pairwise %.3f (%.2f)  %s\n", on, off, on / off, s);
  }
}

// How much of its key a vowel shows at its own target (the undershoot docs/timing.md quotes):
// printed for the record; checked to stay the larger share of the picture on average.
TEST(CoarticulationFaceTest, VowelsShowAtTheirTargets) {
  double sum = 0, least = 1;
  int n = 0;
  for (const char* s : kSentences) {
    const core::Track track = track_of(s);
    for (const core::TrackCue& c : track.cues()) {
      if (!c.phoneme || !core::is_vowel(*c.phoneme)) continue;
      const double t = c.start + core::target_fraction(*c.phoneme) * (c.end - c.start);
      const core::VisemeBlend b = track.sample(t, Coarticulation::On);
      float w = 0;
      for (int i = 0; i < b.count; ++i) w += b.keys[i].viseme == c.viseme ? b.keys[i].weight : 0.f;
      sum += w;
      least = std::min(least, double(w));
      ++n;
    }
  }
  std::printf("vowels at their targets: mean weight %.2f, least %.2f, %d vowels\n", sum / n, least,
              n);
  EXPECT_GE(sum / n, 0.5);
}

// A vowel between two bilabials opens the mouth nearly as far as the same vowel between tongue
// consonants, the rounded ones included. Each pair has the same vowel in the same place (the word's
// first), its consonants of the same voicing, so Klatt's rules give it nearly the same duration.
// The opening is the lip gap at the vowel's target above the closed lips (P's key gap), as a share
// of the same in the neutral word. The bound: in speech the lips part for the vowel of "bob" about
// as far as for that of "dodd" (the vowel's opening is mostly the jaw's, and the lip closing
// overlaps it only at its edges: A. Löfqvist and V. L. Gracco, "Lip and jaw kinematics in bilabial
// stop consonant production", JSLHR 40, 1997), and Lindblom's undershoot lets a short vowel fall
// somewhat short. The issue's own smoothness check sets the other side: the more the vowel opens
// between two closures 150 ms apart, the faster the lips move, and over the dominance tables tried
// (docs/timing.md) the labial-heavy sentences' jerk reached the pairwise blend's once the least
// share passed about 0.7. So each word keeps at least 0.6 of its neutral twin's opening and the
// table 0.7 on average; the earlier table left them 0.39 to 0.57, 0.48 on average: the mouth half
// open on "mama".
TEST(CoarticulationFaceTest, VowelsBetweenLabialsOpen) {
  struct Pair {
    const char* labial;
    const char* neutral;
  };
  const Pair pairs[] = {{"bob", "dodd"},  {"pop", "tot"},   {"mom", "non"},  {"mama", "dada"},
                        {"papa", "tata"}, {"baby", "katy"}, {"pup", "tut"},  {"bam", "dad"},
                        {"map", "tat"},   {"mob", "nod"},   {"pap", "tack"}, {"boob", "dude"},
                        {"mope", "tote"}, {"poop", "toot"}};
  Frames frames;
  const float closed = key_gap(core::Viseme::P);
  // The opening at the target of the word's first vowel, with its viseme.
  auto opening = [&](const char* word, core::Viseme& vowel) {
    const core::Track track = track_of(word);
    for (const core::TrackCue& c : track.cues()) {
      if (!c.phoneme || !core::is_vowel(*c.phoneme)) continue;
      vowel = c.viseme;
      const double t = c.start + core::target_fraction(*c.phoneme) * (c.end - c.start);
      return frames.lips_at(track, t, Coarticulation::On).gap - closed;
    }
    ADD_FAILURE() << word << " has no vowel";
    return 0.f;
  };
  double sum = 0;
  for (const Pair& p : pairs) {
    core::Viseme vl{}, vn{};
    const float l = opening(p.labial, vl);
    const float n = opening(p.neutral, vn);
    ASSERT_EQ(vl, vn) << p.labial << " " << p.neutral;
    ASSERT_GT(n, 0.f) << p.neutral;
    const float share = l / n;
    sum += share;
    std::printf("%-5s %5.1f px, %-5s %5.1f px (%.2f), key %s %5.1f px\n", p.labial, l, p.neutral, n,
                share, std::string(core::viseme_name(vl)).c_str(), key_gap(vl) - closed);
    EXPECT_GE(share, 0.6f) << p.labial << " " << l << " px, " << p.neutral << " " << n << " px";
  }
  std::printf("mean share %.2f\n", sum / double(std::size(pairs)));
  EXPECT_GE(sum / double(std::size(pairs)), 0.7);
}

// The blends of up to 4 keys the model produces fold no triangle of the mesh, in any pass,
// at any frame (60 fps) of any sentence.
TEST(CoarticulationFaceTest, NoFoldOversInTheBlends) {
  Frames frames;
  int four_key_frames = 0;
  for (const char* s : kSentences) {
    const core::Track track = track_of(s);
    for (int i = 0; i <= int(std::ceil(track.duration() * 60)); ++i) {
      const core::VisemeBlend b = track.sample(i / 60.0, Coarticulation::On);
      ASSERT_TRUE(frames.sample(b)) << s << " frame " << i;
      four_key_frames += b.count == 4;
      EXPECT_EQ(frames.inverted(), 0) << s << " frame " << i;
    }
  }
  EXPECT_GT(four_key_frames, 0);  // the corpus does exercise 4-key blends
}

// The same blends of 3 and 4 keys under the head transform's extremes (head_extremes.hpp: roll
// +-2 deg, shift 1.5 % of the face height in 8 directions, scale +-1 %, every combination: 81
// transforms, the still one among them): in every pass of every such frame, the nodes moved
// by the head as the vertex shader moves them, no triangle inverts, and no border node moves.
// (The pairs are HeadRig.NothingFoldsAtTheExtremesInAnyTransition's, exact over c.) The
// smallest area ratio, a triangle's area in the pass over its area at the pass key's rest,
// says how near a fold comes. The CPU reference rounds the moved nodes to 1/16 px, which tips
// over some slivers of the closed mouth that the blend itself leaves at a fraction of a px^2:
// counted, held to under a px^2 each, and what they cost measured in pixel centres covered
// other than once (docs/motion.md). At 30 fps; TALKFACE_TEST_REDUCED (qemu): every 4th of them.
TEST(CoarticulationFaceTest, NoFoldOversInTheBlendsUnderTheHeadExtremes) {
  ASSERT_TRUE(face().mesh.has_head_rig());
  const std::vector<test::HeadExtreme> extremes = test::head_extremes(face().mesh);
  ASSERT_EQ(extremes.size(), 81u);
  const int step = std::getenv("TALKFACE_TEST_REDUCED") != nullptr ? 4 : 1;
  constexpr double kFps = 30;  // every other frame of the check above: 81 transforms each
  Frames frames;
  int frames_checked = 0, three = 0, four = 0, folded = 0, border_moved = 0, flips = 0,
      flipped_checks = 0, defects = 0;
  double worst = 1, worst_px2 = 1e9, worst_still = 1, largest_flip = 0;
  std::string worst_at;
  for (const char* s : kSentences) {
    const core::Track track = track_of(s);
    for (int i = 0; i <= int(std::ceil(track.duration() * kFps)); i += step) {
      ASSERT_TRUE(frames.sample(track.sample(i / kFps, Coarticulation::On))) << s << " " << i;
      const core::FrameDescription& d = frames.description();
      if (d.pass_count < 3) continue;
      ++frames_checked;
      (d.pass_count == 3 ? three : four) += 1;
      for (const test::HeadExtreme& e : extremes) {
        const Frames::HeadCheck h = frames.under_head(e.transform);
        EXPECT_EQ(h.folded, 0) << s << " frame " << i << " roll " << e.pose.roll << " shift ("
                               << e.pose.dx << ", " << e.pose.dy << ") scale " << e.pose.scale;
        folded += h.folded;
        border_moved += h.border_moved;
        flips += h.rounding_flips;
        flipped_checks += h.rounding_flips > 0;
        largest_flip = std::max(largest_flip, h.largest_flip_px2);
        defects += h.coverage_defects;
        if (e.pose.still()) worst_still = std::min(worst_still, h.worst_ratio);
        worst_px2 = std::min(worst_px2, h.worst_px2);
        if (h.worst_ratio < worst) {
          worst = h.worst_ratio;
          char at[200];
          std::snprintf(at, sizeof at,
                        "\"%s\" at %.3f s, roll %+.0f deg, shift (%+.1f, %+.1f) px, scale %+.0f %%",
                        s, i / kFps, double(e.pose.roll * 180 / float(M_PI)), double(e.pose.dx),
                        double(e.pose.dy), double(e.pose.scale * 100));
          worst_at = at;
        }
      }
    }
  }
  EXPECT_GT(three, 0);
  EXPECT_GT(four, 0);  // the corpus does exercise 4-key blends
  EXPECT_EQ(folded, 0);
  EXPECT_EQ(border_moved, 0);
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(largest_flip, 1.0) << "a rounding flip of the CPU reference larger than a sliver";
  std::printf(
      "[ figures  ] %d frames of 3-4 keys (%d of 3, %d of 4) x %zu head transforms: %d "
      "fold-overs, %d border nodes moved; smallest area ratio %.4f (still head %.4f) at %s; "
      "smallest area %.3f px^2\n"
      "[ figures  ] CPU reference (1/16 px): %d slivers tipped over by rounding in %d of %d "
      "frame x transform checks, each under %.2f px^2; %d pixel centres covered other than once\n",
      frames_checked, three, four, extremes.size(), folded, border_moved, worst, worst_still,
      worst_at.c_str(), worst_px2, flips, flipped_checks, frames_checked * int(extremes.size()),
      largest_flip, defects);
}

}  // namespace
}  // namespace talkface
