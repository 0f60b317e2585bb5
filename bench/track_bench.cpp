// track_bench: make-face's tracking on a rendered video against its true points (docs/make-face.md,
// Tracking). Reads a Y4M file frame by frame (its luma plane is the tracker's gray frame), tracks
// the face's CM points from frame 0 forwards, and prints the error against `render --points`'s
// file per point class (median, 90th percentile, worst), the worst per point, how often points
// were re-estimated or refined, and the time per frame.
//
//   talkface render "TEXT" --out x.y4m --points truth.tsv --size 912x512 --speech flite
//       --voice rms --wpm 140 --coarticulation off --motion 0  (one line)
//   track_bench x.y4m truth.tsv [--face DIR] [--no-refine] [--no-lip-shape] [--window N]
//       [--lip-window N] [--outline-inset PX] [--levels N] [--fb PX] [--refine-shift PX]
//       [--refine-fb PX] [--anchor GREY] [--dump FILE.tsv]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "face/face_loader.hpp"
#include "track/point_tracker.hpp"

namespace {

using namespace talkface;
using platform::track::GrayFrame;

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "track_bench: %s\n", why.c_str());
  std::exit(2);
}

/// Streams a 4:2:0 Y4M file's luma planes, one frame at a time (a minute at 912x512 is 1.2 GB:
/// read_y4m would hold it all).
class LumaReader {
 public:
  explicit LumaReader(const std::string& path) : in_(path, std::ios::binary) {
    if (!in_) die(path + ": cannot open");
    std::string header;
    std::getline(in_, header);
    std::istringstream fields(header);
    std::string f;
    fields >> f;
    if (f != "YUV4MPEG2") die(path + ": not a Y4M file");
    while (fields >> f) {
      if (f[0] == 'W') width_ = std::atoi(f.c_str() + 1);
      if (f[0] == 'H') height_ = std::atoi(f.c_str() + 1);
    }
    if (width_ <= 0 || height_ <= 0) die(path + ": no frame size in the header");
  }
  bool next(GrayFrame& g) {
    std::string tag;
    if (!std::getline(in_, tag)) return false;
    if (tag.rfind("FRAME", 0) != 0) die("frame tag expected, read '" + tag + "'");
    g.width = width_;
    g.height = height_;
    g.pixels.resize(std::size_t(width_) * std::size_t(height_));
    in_.read(reinterpret_cast<char*>(g.pixels.data()), std::streamsize(g.pixels.size()));
    const std::size_t chroma = 2 * std::size_t((width_ + 1) / 2) * std::size_t((height_ + 1) / 2);
    in_.ignore(std::streamsize(chroma));
    return bool(in_);
  }

 private:
  std::ifstream in_;
  int width_ = 0, height_ = 0;
};

/// render --points's file: frame, time_s, then x and y of the 17 points.
std::vector<core::FeaturePoints> read_truth(const std::string& path) {
  std::ifstream in(path);
  if (!in) die(path + ": cannot open");
  std::string line;
  std::getline(in, line);
  std::vector<core::FeaturePoints> rows;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    double frame = 0, time = 0;
    f >> frame >> time;
    core::FeaturePoints p{};
    for (core::Vec2& v : p) f >> v.x >> v.y;
    if (!f) die(path + ": short line " + std::to_string(rows.size() + 2));
    rows.push_back(p);
  }
  return rows;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3)
    die("usage: track_bench VIDEO.y4m TRUTH.tsv [--face DIR] [--no-refine] [--window N] ...");
  std::string face_dir = platform::face::default_face_dir();
  platform::track::TrackOptions options;
  std::string dump_path;  // --dump FILE.tsv: the tracked points of every frame, as truth's columns
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) die(a + " needs a value");
      return argv[++i];
    };
    if (a == "--face")
      face_dir = value();
    else if (a == "--dump")
      dump_path = value();
    else if (a == "--no-refine")
      options.refine_to_labelled = false;
    else if (a == "--window")
      options.window = std::atoi(value().c_str());
    else if (a == "--lip-window")
      options.lip_window = std::atoi(value().c_str());
    else if (a == "--outline-inset")
      options.outline_inset_px = std::atof(value().c_str());
    else if (a == "--no-lip-shape")
      options.lip_shape = false;
    else if (a == "--levels")
      options.levels = std::atoi(value().c_str());
    else if (a == "--fb")
      options.max_fb_error_px = std::atof(value().c_str());
    else if (a == "--refine-shift")
      options.max_refine_shift_px = std::atof(value().c_str());
    else if (a == "--anchor")
      options.max_anchor_difference = std::atof(value().c_str());
    else if (a == "--refine-fb")
      options.max_refine_fb_error_px = std::atof(value().c_str());
    else if (a == "--side-search")
      options.side_search_px = std::atof(value().c_str());
    else
      die("unknown option " + a);
  }
  platform::face::FaceLoadOptions load;
  load.check_fold_overs = false;
  auto face = platform::face::load_face(face_dir, load);
  if (!face.ok()) die(face.error().message);
  const int cm = face.value().find_key("CM");
  if (cm < 0) die(face_dir + ": no CM key");
  const core::FeaturePoints labels = face.value().keys[std::size_t(cm)].points;
  const std::vector<core::FeaturePoints> truth = read_truth(argv[2]);

  LumaReader video(argv[1]);
  GrayFrame frame;
  if (!video.next(frame)) die(std::string(argv[1]) + ": no frames");
  platform::track::PointTracker tracker(frame, labels, options);

  constexpr int kClasses = 3;
  const char* class_names[kClasses] = {"lips", "boundary", "nose"};
  auto class_of = [](std::size_t i) { return i < 8 ? 0 : i < 16 ? 1 : 2; };
  std::array<std::vector<double>, kClasses> errors, key_errors;
  // A frame that shows one key alone (a viseme's target, with no head motion) has exactly that
  // key's points: those are the frames make-face picks.
  auto shows_one_key = [&](const core::FeaturePoints& t) -> const char* {
    for (const core::FaceKey& key : face.value().keys) {
      double d = 0;
      for (std::size_t i = 0; i < t.size(); ++i)
        d = std::max(d, double(std::hypot(key.points[i].x - t[i].x, key.points[i].y - t[i].y)));
      if (d < 0.01) return key.name.c_str();
    }
    return nullptr;
  };
  std::FILE* dump = dump_path.empty() ? nullptr : std::fopen(dump_path.c_str(), "w");
  if (!dump_path.empty() && !dump) die(dump_path + ": cannot write");
  std::size_t key_frames = 0;
  std::array<double, core::kFeaturePointCount> worst{};
  std::array<int, core::kFeaturePointCount> reestimated{}, refined{};
  double frame0 = 0;
  for (std::size_t i = 0; i < labels.size(); ++i)
    frame0 = std::max(frame0,
                      double(std::hypot(labels[i].x - truth[0][i].x, labels[i].y - truth[0][i].y)));
  std::size_t frames = 1;
  double seconds = 0, worst_last_tenth = 0;
  while (video.next(frame)) {
    if (frames >= truth.size()) die("the video has more frames than the points file");
    const auto t0 = std::chrono::steady_clock::now();
    auto step = tracker.step(frame);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!step.ok()) die(step.error().message);
    const char* key_name = shows_one_key(truth[frames]);
    const bool key_frame = key_name != nullptr;
    if (dump) {
      std::fprintf(dump, "%zu\t%s\t%u\t%u", frames, key_frame ? key_name : "-",
                   step.value().reestimated, step.value().refined);
      for (const core::Vec2& p : step.value().points)
        std::fprintf(dump, "\t%.3f\t%.3f", double(p.x), double(p.y));
      std::fprintf(dump, "\n");
    }
    key_frames += key_frame;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const core::Vec2 p = step.value().points[i], t = truth[frames][i];
      const double e = std::hypot(double(p.x - t.x), double(p.y - t.y));
      errors[std::size_t(class_of(i))].push_back(e);
      if (key_frame) key_errors[std::size_t(class_of(i))].push_back(e);
      worst[i] = std::max(worst[i], e);
      if (frames * 10 >= truth.size() * 9) worst_last_tenth = std::max(worst_last_tenth, e);
      reestimated[i] += (step.value().reestimated >> i) & 1u;
      refined[i] += (step.value().refined >> i) & 1u;
    }
    ++frames;
  }
  if (dump) std::fclose(dump);
  std::printf("%zu frames; CM labels vs frame 0's true points: worst %.3f px\n", frames, frame0);
  std::printf(
      "tracking: %.2f ms a frame (window %d, lips %d, outline inset %.1f px, levels %d, fb %.2f "
      "px, refine %s, lip shape %s)\n",
      1000 * seconds / double(frames - 1), options.window, options.lip_window,
      options.outline_inset_px, options.levels, options.max_fb_error_px,
      options.refine_to_labelled ? "on" : "off", options.lip_shape ? "on" : "off");
  std::printf("%-9s %8s %8s %8s  (px)\n", "class", "median", "p90", "worst");
  std::vector<double> all;
  for (int c = 0; c < kClasses; ++c) {
    const auto& e = errors[std::size_t(c)];
    all.insert(all.end(), e.begin(), e.end());
    std::printf("%-9s %8.3f %8.3f %8.3f\n", class_names[c], quantile(e, 0.5), quantile(e, 0.9),
                quantile(e, 1.0));
  }
  std::printf("%-9s %8.3f %8.3f %8.3f\n", "all", quantile(all, 0.5), quantile(all, 0.9),
              quantile(all, 1.0));
  std::printf("the %zu frames that show one key alone:\n", key_frames);
  for (int c = 0; c < kClasses; ++c) {
    const auto& e = key_errors[std::size_t(c)];
    std::printf("%-9s %8.3f %8.3f %8.3f\n", class_names[c], quantile(e, 0.5), quantile(e, 0.9),
                quantile(e, 1.0));
  }
  std::printf("worst in the last tenth of the frames: %.3f px\n", worst_last_tenth);
  std::printf("%-18s %8s %12s %9s\n", "point", "worst", "reestimated", "refined");
  for (std::size_t i = 0; i < labels.size(); ++i)
    std::printf("%-18s %8.3f %12d %9d\n",
                std::string(core::feature_point_label(core::FeaturePoint(i))).c_str(), worst[i],
                reestimated[i], refined[i]);
  return 0;
}
