#include "make_face_alignment.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <variant>

#include "align/banded_dtw.hpp"
#include "align/mfcc.hpp"
#include "align/time_map.hpp"
#include "exit_codes.hpp"
#include "text_input.hpp"

namespace talkface::app {
namespace {

namespace al = platform::align;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool same_phones(const core::TimedUtterance& a, const core::TimedUtterance& b) {
  if (a.segments.size() != b.segments.size()) return false;
  for (std::size_t i = 0; i < a.segments.size(); ++i)
    if (a.segments[i].kind != b.segments[i].kind ||
        (a.segments[i].kind == core::TimedSegment::Kind::Phoneme &&
         a.segments[i].phoneme != b.segments[i].phoneme))
      return false;
  return true;
}

}  // namespace

std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", s);
  return b;
}

std::variant<ScriptAlignment, AlignmentFailure> align_script(const std::string& script,
                                                             const std::string& script_name,
                                                             const std::string& data_dir,
                                                             const platform::SpeechAudio& sound,
                                                             const std::string& video) {
  auto rec = al::compute_mfcc(sound.samples, sound.sample_rate, video);
  if (!rec.ok()) return AlignmentFailure{kExitData, rec.error().message};

  // The recording backwards: the same sounds, the same loudness and the same voice, in an order
  // no script is read in. A voice's cost against it is what aligning to a recording of other
  // words costs; a reading of the script costs clearly less (its ratio, below).
  al::MfccFeatures reversed = rec.value();
  {
    const std::size_t n = reversed.frames(), c = reversed.coefficients;
    for (std::size_t k = 0; k < n / 2; ++k)
      std::swap_ranges(reversed.values.begin() + std::ptrdiff_t(k * c),
                       reversed.values.begin() + std::ptrdiff_t((k + 1) * c),
                       reversed.values.begin() + std::ptrdiff_t((n - 1 - k) * c));
  }

  ScriptAlignment out;
  // Per segment, each voice's mapped start and end.
  std::vector<std::vector<double>> starts, ends;
  for (const char* voice : {"slt", "awb", "kal16"}) {
    TextInput reader;
    reader.text = script;
    reader.data_dir = data_dir;
    reader.max_chars = 100000;
    reader.speech.voice = voice;
    int code = kExitOk;
    std::optional<SpokenText> spoken = reader.speak("make-face", code);
    if (!spoken) return AlignmentFailure{code, {}};  // speak() has printed why
    const core::TimedUtterance& timed = spoken->timed;
    if (out.voices.empty()) {
      if (timed.segments.empty())
        return AlignmentFailure{kExitData, script_name + ": the script has no words to say"};
      const double speech_s = timed.segments.back().end - timed.segments.front().start;
      if (sound.duration() < 0.5 * speech_s)
        return AlignmentFailure{kExitData,
                                video + ": " + seconds_text(sound.duration()) +
                                    " s of sound is too short for the script (Flite reads it in " +
                                    seconds_text(speech_s) + " s)"};
      starts.assign(timed.segments.size(), {});
      ends.assign(timed.segments.size(), {});
    } else if (!same_phones(out.reading.timed, timed)) {
      continue;  // a voice that said other phones cannot vote on these
    }
    auto synth = al::compute_mfcc(spoken->audio.samples, spoken->audio.sample_rate,
                                  std::string("Flite's reading (") + voice + ")");
    if (!synth.ok()) return AlignmentFailure{kExitFailure, synth.error().message};
    auto path = al::banded_dtw(synth.value(), rec.value());
    if (!path.ok()) return AlignmentFailure{kExitData, video + ": " + path.error().message};
    auto map = al::TimeMap::from_path(path.value(), synth.value(), rec.value());
    if (!map.ok()) return AlignmentFailure{kExitFailure, map.error().message};
    for (std::size_t i = 0; i < timed.segments.size(); ++i) {
      starts[i].push_back(map.value()(timed.segments[i].start));
      ends[i].push_back(map.value()(timed.segments[i].end));
    }
    out.voices.push_back(voice);
    out.costs.push_back(path.value().mean_cost);
    auto null_path = al::banded_dtw(synth.value(), reversed);
    if (!null_path.ok())
      return AlignmentFailure{kExitData, video + ": " + null_path.error().message};
    out.ratios.push_back(path.value().mean_cost / std::max(1e-9, null_path.value().mean_cost));
    if (out.voices.size() == 1) out.reading = std::move(*spoken);
  }
  out.cost = median(out.costs);
  out.ratio = median(out.ratios);
  if (out.ratio > kMaxCostRatio) {
    char why[200];
    std::snprintf(why, sizeof why,
                  " (alignment cost %.3f, %.2f of what the recording played backwards costs; a "
                  "reading of the script costs under %.2f of it)",
                  out.cost, out.ratio, kMaxCostRatio);
    return AlignmentFailure{kExitData, video + ": the recording does not match " + script_name +
                                           why +
                                           ": check that the speaker read this script, whole "
                                           "and in order"};
  }

  // The medians, kept in order (each voice's map never decreases, and neither does a median
  // of non-decreasing sequences).
  out.in_recording = out.reading.timed;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    out.in_recording.segments[i].start = median(starts[i]);
    out.in_recording.segments[i].end =
        std::max(out.in_recording.segments[i].start, median(ends[i]));
  }
  out.in_recording.duration = sound.duration();
  return out;
}

}  // namespace talkface::app
