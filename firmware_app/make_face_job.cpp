// talkface make-face: a face folder from one video of a speaker reading a known script
// (docs/make-face.md). Alignment (Flite's reading of the script against the recording's sound),
// tracking (the labelled frame's 17 points through every frame), key picking (the clearest
// instance of each viseme class, a blink), then the face written whole and checked.
#include "make_face_job.hpp"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>
#include <vector>

#include "commands.hpp"
#include "data_paths.hpp"
#include "decode/media_decoder.hpp"
#include "exit_codes.hpp"
#include "io/file_io.hpp"
#include "make_face_alignment.hpp"
#include "makeface/face_folder.hpp"
#include "makeface/key_image.hpp"
#include "makeface/label_points.hpp"
#include "talkface/core/text/key_picking.hpp"
#include "track/gray_spool.hpp"
#include "track/point_tracker.hpp"
#include "video/png_writer.hpp"

namespace talkface::app {
namespace {

namespace mf = platform::makeface;
namespace pt = platform::track;

// The keys' size: the default face's (docs/face-format.md), so a made face plays in the same
// place on the screen and costs the same to draw.
constexpr int kKeyWidth = 912, kKeyHeight = 512;
// And its grid: a 16:9 key takes 5x4 face cells (about the paper's cell on a square face) and
// the paper's 14x13 mouth grid; the paper's 3x4 over 912 px folds the default face's meshes.
core::GridSettings key_grid() {
  core::GridSettings g;
  g.face_cols = 5;
  g.face_rows = 4;
  g.mouth_cols = 14;
  g.mouth_rows = 13;
  return g;
}

struct Progress {
  bool tty = isatty(STDERR_FILENO) != 0;
  void step(const char* what) const { std::fprintf(stderr, "make-face: %s\n", what); }
  void line(const char* what, double done, double total) const {
    if (tty) std::fprintf(stderr, "\rmake-face: %s %5.1f of %.1f s", what, done, total);
  }
  void end() const {
    if (tty) std::fputc('\n', stderr);
  }
};

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "make-face: %s\n", message.c_str());
  return code;
}

// One frame's tracking result.
struct FrameTrack {
  double time = 0;
  core::FeaturePoints points{};
  std::uint32_t reestimated = 0;
  double eye_change = 0;
};

// The mean speed of the lips' followed points at frame i (central difference, px a frame).
// The points the lips' shape places move as the outer lips do, and would count them twice.
double lip_speed(const std::vector<FrameTrack>& f, std::size_t i) {
  const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < f.size() ? i + 1 : i;
  if (a == b) return 0;
  const std::uint32_t shaped = pt::shaped_points(pt::TrackOptions{});
  double sum = 0;
  int n = 0;
  for (int p = 0; p < core::kLipPointCount; ++p) {
    if ((shaped >> p) & 1u) continue;
    const auto& pa = f[a].points[std::size_t(p)];
    const auto& pb = f[b].points[std::size_t(p)];
    sum += std::hypot(double(pb.x - pa.x), double(pb.y - pa.y));
    ++n;
  }
  return sum / n / double(b - a);
}

}  // namespace

int run_make_face_still(const std::string& video, double time_s, const std::string& out) {
  auto frame = platform::decode::frame_at(video, time_s);
  if (!frame.ok()) return fail(kExitData, frame.error().message);
  if (auto st = platform::video::write_png(out, frame.value().image); !st)
    return fail(kExitOutput, st.error().message);
  std::printf("still: %s (%dx%d, the frame at %.3f s)\n", out.c_str(), frame.value().image.width,
              frame.value().image.height, frame.value().time_s);
  return kExitOk;
}

int run_make_face(const MakeFaceRequest& rq) {
  const Progress progress;
  if (auto st = mf::check_new_face_dir(rq.out); !st) return fail(kExitOutput, st.error().message);

  // The script: --text, --script, or the one talkface ships.
  std::string script;
  std::string script_name;
  if (rq.text) {
    script = *rq.text;
    script_name = "--text";
  } else {
    script_name = rq.script ? *rq.script : data_dir(rq.data_dir) + "/make-face-script.txt";
    auto t = platform::read_text_file(script_name);
    if (!t.ok()) return fail(kExitData, "the script: " + t.error().message);
    script = std::move(t.value());
  }

  progress.step("opening the video");
  auto opened = platform::decode::MediaDecoder::open(rq.video);
  if (!opened.ok()) return fail(kExitData, opened.error().message);
  platform::decode::MediaDecoder& video = *opened.value();
  const auto& info = video.info();
  auto labels = mf::read_label_points(rq.label, info.width, info.height);
  if (!labels.ok()) return fail(kExitData, labels.error().message);
  std::optional<mf::CropBox> crop;
  if (!rq.crop.empty()) {
    auto c = mf::parse_crop(rq.crop, info.width, info.height);
    if (!c.ok()) return fail(kExitUsage, c.error().message);
    crop = c.value();
  }
  if (rq.label_time < 0 || rq.label_time > info.duration_s)
    return fail(kExitUsage, "--label-time " + seconds_text(rq.label_time) +
                                " is outside the video (0 to " + seconds_text(info.duration_s) +
                                " s)");

  // The frames before the labelled one are kept on disk, in $TMPDIR or /tmp. The file is made
  // once, when the first is kept, or here when --label-time is past the start, so that a folder
  // that cannot hold them is said before the alignment's time is spent.
  std::optional<pt::GraySpool> before;
  const auto open_before = [&]() -> core::Status {
    if (before) return {};
    const char* tmp = std::getenv("TMPDIR");
    auto spool = pt::GraySpool::create(tmp && *tmp ? tmp : "/tmp");
    if (!spool.ok())
      return core::Error{"--label-time " + seconds_text(rq.label_time) +
                         ": the frames before it are kept on disk, in $TMPDIR or /tmp, and " +
                         spool.error().message};
    before.emplace(std::move(spool.value()));
    return {};
  };
  if (rq.label_time > 0)
    if (auto st = open_before(); !st.ok()) return fail(kExitOutput, st.error().message);

  // 1. Alignment: Flite's readings of the script matched to the recording's sound.
  progress.step("reading the sound and aligning the script");
  auto sound = video.read_audio(16000);
  if (!sound.ok()) return fail(kExitData, sound.error().message);
  auto aligned = align_script(script, script_name, rq.data_dir, sound.value(), rq.video);
  if (auto* f = std::get_if<AlignmentFailure>(&aligned))
    return f->message.empty() ? f->exit_code : fail(f->exit_code, f->message);
  const ScriptAlignment& alignment = std::get<ScriptAlignment>(aligned);
  const SpokenText* spoken = &alignment.reading;
  const double cost = alignment.cost;
  std::printf("alignment: %zu phones of the script over %.1f s of sound; mean cost",
              alignment.in_recording.segments.size(), sound.value().duration());
  for (std::size_t v = 0; v < alignment.voices.size(); ++v)
    std::printf(" %s %.3f", alignment.voices[v].c_str(), alignment.costs[v]);
  std::printf(" (%.2f of the recording backwards)\n", alignment.ratio);
  const auto instances =
      core::viseme_instances(alignment.in_recording, spoken->utterance, [](double t) { return t; });

  // 2. Tracking: forwards from the labelled frame; the frames before it are kept (grey, on
  //    disk: a minute of 1080p is 3.7 GB) and tracked backwards after.
  progress.step("tracking the points");
  std::vector<FrameTrack> frames;
  std::optional<pt::GrayFrame> labelled;
  std::optional<pt::PointTracker> forward;
  std::size_t label_index = 0;
  std::optional<pt::GrayFrame> pending;  // the frame read that may still be the labelled one
  double pending_time = 0;
  const auto start_tracking = [&](pt::GrayFrame g, double t) {
    label_index = frames.size();
    frames.push_back({t, labels.value(), 0, 0});
    labelled = std::move(g);
    forward.emplace(*labelled, labels.value());
  };
  for (;;) {
    auto next = video.next_frame();
    if (!next.ok()) return fail(kExitData, next.error().message);
    if (!next.value()) break;
    const double t = next.value()->time_s;
    pt::GrayFrame g = pt::to_gray(next.value()->image);
    progress.line("tracking:", t, info.duration_s);
    if (!labelled) {
      // The labelled frame is the last whose time is <= label_time.
      if (t <= rq.label_time + 1e-6 || !pending) {
        if (pending) {
          if (auto st = open_before(); !st.ok()) return fail(kExitOutput, st.error().message);
          if (auto kept = before->push(*pending); !kept.ok())
            return fail(kExitOutput, kept.error().message);
          frames.push_back({pending_time, {}, 0, 0});
        }
        pending = std::move(g);
        pending_time = t;
        continue;
      }
      start_tracking(std::move(*pending), pending_time);
      pending.reset();
    }
    auto s = forward->step(g);
    if (!s.ok())
      return fail(kExitData,
                  rq.video + ": frame at " + seconds_text(t) + " s: " + s.error().message);
    frames.push_back({t, s.value().points, s.value().reestimated,
                      mf::eye_change(g, s.value().points, *labelled, labels.value())});
  }
  if (!labelled && pending) start_tracking(std::move(*pending), pending_time);
  progress.end();
  if (!labelled) return fail(kExitData, rq.video + ": no frames");
  if (before && !before->empty()) {
    pt::PointTracker backward(*labelled, labels.value());
    pt::GrayFrame g;
    for (std::size_t k = before->size(); k-- > 0;) {
      if (auto read = before->read(k, g); !read.ok())
        return fail(kExitOutput, read.error().message);
      auto s = backward.step(g);
      if (!s.ok()) return fail(kExitData, s.error().message);
      frames[k].points = s.value().points;
      frames[k].reestimated = s.value().reestimated;
      frames[k].eye_change = mf::eye_change(g, s.value().points, *labelled, labels.value());
    }
    before.reset();
  }
  int reestimated_frames = 0, reestimated_points = 0;
  for (const FrameTrack& f : frames) {
    reestimated_frames += f.reestimated != 0;
    reestimated_points += std::popcount(f.reestimated);
  }
  std::printf(
      "tracking: %zu frames from the one at %.3f s; %d frames had points re-estimated "
      "from their neighbours (%d points)\n",
      frames.size(), frames[label_index].time, reestimated_frames, reestimated_points);

  // 3. Keys: a frame per class, and a blink.
  std::vector<double> times(frames.size()), speed(frames.size()), eyes(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    times[i] = frames[i].time;
    speed[i] = lip_speed(frames, i);
    eyes[i] = frames[i].eye_change;
  }
  auto picked = core::pick_keys(instances, times, speed);
  if (!picked.ok()) return fail(kExitData, script_name + ": " + picked.error().message);
  const auto blink = core::find_blink(eyes, times);

  // 4. The key images: a second pass over the video takes the picked frames.
  progress.step("writing the keys");
  const mf::CropBox box = crop ? *crop : [&] {
    std::vector<core::FeaturePoints> all;
    all.reserve(frames.size());
    for (const FrameTrack& f : frames) all.push_back(f.points);
    return mf::default_crop(all, info.width, info.height, double(kKeyWidth) / kKeyHeight);
  }();
  struct Wanted {
    std::string name;
    std::size_t frame;
  };
  std::vector<Wanted> wanted;
  for (const core::PickedKey& k : picked.value())
    wanted.push_back({std::string(core::viseme_name(k.viseme)), k.frame});
  if (blink) wanted.push_back({"blink", *blink});
  if (auto st = video.rewind(); !st) return fail(kExitData, st.error().message);
  std::vector<mf::KeyImage> images(wanted.size());
  std::optional<mf::KeyImage> label_key;
  for (std::size_t index = 0;; ++index) {
    auto next = video.next_frame();
    if (!next.ok()) return fail(kExitData, next.error().message);
    if (!next.value()) break;
    if (index >= frames.size()) break;
    const core::ImageRgba8& image = next.value()->image;
    if (index == label_index)
      label_key = mf::crop_key(image, frames[index].points, box, kKeyWidth, kKeyHeight);
    for (std::size_t w = 0; w < wanted.size(); ++w)
      if (wanted[w].frame == index)
        images[w] = mf::crop_key(image, frames[index].points, box, kKeyWidth, kKeyHeight);
  }
  for (std::size_t w = 0; w < wanted.size(); ++w)
    if (images[w].image.empty())
      return fail(kExitData, rq.video + ": the second reading gave fewer frames than the first");
  if (!label_key) return fail(kExitData, rq.video + ": the labelled frame was not read again");
  const double target_luma = mf::face_luma(label_key->image, label_key->points);

  mf::NewFace face;
  const std::string stem = [&] {
    std::string n = rq.out;
    while (n.size() > 1 && n.back() == '/') n.pop_back();
    const auto slash = n.find_last_of('/');
    return slash == std::string::npos ? n : n.substr(slash + 1);
  }();
  face.name = stem;
  face.grid = key_grid();
  face.description = "made by talkface make-face from " + rq.video;
  std::string report = "talkface make-face\nvideo: " + rq.video + " (" +
                       std::to_string(info.width) + "x" + std::to_string(info.height) + ", " +
                       seconds_text(info.duration_s) + " s)\nscript: " + script_name +
                       "\nalignment cost: " + seconds_text(cost) + " (" +
                       seconds_text(alignment.ratio) + " of the recording backwards)" +
                       "\ncrop: " + std::to_string(box.x) + "," + std::to_string(box.y) + "," +
                       std::to_string(box.width) + "," + std::to_string(box.height) +
                       "\n\nkey\ttime_s\tframe\tword\tstressed\tinstances\tgain\treestimated\n";
  std::printf("keys (%dx%d, crop %d,%d,%d,%d):\n", kKeyWidth, kKeyHeight, box.x, box.y, box.width,
              box.height);
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    mf::KeyImage& k = images[w];
    const double gain = mf::match_brightness(k.image, k.points, target_luma);
    const FrameTrack& f = frames[wanted[w].frame];
    std::string word = "-";
    bool stressed = false;
    int count = 1;
    if (w < picked.value().size()) {
      const core::PickedKey& p = picked.value()[w];
      if (p.instance.word >= 0 && std::size_t(p.instance.word) < spoken->utterance.words.size())
        word = spoken->utterance.words[std::size_t(p.instance.word)].text;
      else
        word = "(pause)";
      stressed = p.instance.stressed;
      count = p.instances;
    } else {
      word = "(blink)";
    }
    char line[256];
    std::snprintf(line, sizeof line, "%s\t%.3f\t%zu\t%s\t%s\t%d\t%.3f\t%d\n",
                  wanted[w].name.c_str(), f.time, wanted[w].frame, word.c_str(),
                  stressed ? "yes" : "no", count, gain, std::popcount(f.reestimated));
    report += line;
    std::printf("  %-6s %8.3f s  frame %5zu  %-12s%s\n", wanted[w].name.c_str(), f.time,
                wanted[w].frame, word.c_str(),
                std::popcount(f.reestimated) ? "  (points re-estimated)" : "");
    face.keys.push_back({wanted[w].name, std::move(k.image), k.points});
  }
  if (!blink) {
    report += "\nno blink found (the eye region never closed briefly): the face has no blink key\n";
    std::printf("blink: none found in the video; the face has no blink key\n");
  }
  face.report = std::move(report);
  if (auto st = mf::write_face_folder(rq.out, face); !st)
    return fail(kExitOutput, st.error().message);
  std::printf("face: %s (%zu keys, the report in make-face.txt)\n", rq.out.c_str(),
              face.keys.size());

  // 5. The checks of check-face, and its contact sheet: a face that fails them stays written.
  std::vector<std::string> args{"check-face", rq.out};
  if (!rq.contact_sheet.empty()) {
    args.push_back("--contact-sheet");
    args.push_back(rq.contact_sheet);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return cmd_check_face(int(argv.size()), argv.data());
}

}  // namespace talkface::app
