// Co-articulation measured on the default face's mesh: the lip nodes of the frames the
// dominance model produces (through FrameSampler, as render and run draw them) against the
// paper's pairwise blend, over a table of sentences read with the real lexicon.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "default_render_face.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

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
  Frames() : sampler_(face().bank), geometry_(face().bank.node_count()) {
    for (int v = 0; v < core::kVisemeCount; ++v)
      key_of_[std::size_t(v)] = platform::render::key_of(face().face, core::Viseme(v));
  }

  core::BlendState state(const core::VisemeBlend& b) const {
    core::BlendState s;
    s.count = b.count;
    for (int i = 0; i < b.count; ++i)
      s.keys[i] = {std::uint16_t(key_of_[std::size_t(b.keys[i].viseme)]),
                   std::uint16_t(std::lround(b.keys[i].weight * float(core::kQ15One)))};
    return s;
  }

  /// Samples the sampler's frame for `b`; false when it refuses it.
  bool sample(const core::VisemeBlend& b) {
    if (!sampler_.describe(state(b), desc_)) return false;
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
    const auto& mesh = face().mesh;
    int n = 0;
    for (int p = 0; p < desc_.pass_count; ++p) {
      const auto& pos = geometry_.positions[std::size_t(p)];
      for (const auto& t : mesh.triangles) {
        auto x = [&](int i) { return std::int64_t(pos[std::size_t(2 * t[std::size_t(i)])]); };
        auto y = [&](int i) { return std::int64_t(pos[std::size_t(2 * t[std::size_t(i)] + 1)]); };
        const std::int64_t a2 = (x(1) - x(0)) * (y(2) - y(0)) - (y(1) - y(0)) * (x(2) - x(0));
        n += a2 <= 0;
      }
    }
    return n;
  }

 private:
  core::FrameSampler sampler_;
  core::FrameGeometry geometry_;
  core::FrameDescription desc_;
  std::array<int, core::kVisemeCount> key_of_{};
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

}  // namespace
}  // namespace talkface
