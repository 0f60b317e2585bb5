#pragma once
// A stand-in track for the kiosk's state tests: `d` seconds whose middle shows AA, at rest (CM)
// at its ends, so a test knows when an utterance ends without the speech pipeline.
#include <string_view>

#include "talkface/core/text/track.hpp"

namespace talkface::app::testing {

inline core::Track fake_track_of(double d) {
  core::TimedUtterance t;
  core::TimedSegment s;
  s.kind = core::TimedSegment::Kind::Phoneme;
  s.phoneme = core::Phoneme::AA;
  s.word = 0;
  s.start = 0.05;
  s.end = d - 0.05;
  t.segments.push_back(s);
  t.duration = d;
  return core::Track(t);
}

/// A stand-in speaker: every utterance lasts 0.1 s per character, so tests know when it ends.
inline core::Track fake_track(std::string_view text) {
  return fake_track_of(0.1 * double(text.size()));
}

}  // namespace talkface::app::testing
