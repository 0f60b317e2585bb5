#include "track/point_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "talkface/core/warp/warp_settings.hpp"

namespace talkface::platform::track {
namespace {

constexpr std::size_t kPoints = core::kFeaturePointCount;
constexpr std::size_t kLipPoints = core::kLipPointCount;
using CvPoints = std::vector<cv::Point2f>;

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// OpenCV puts a pixel's centre at integer coordinates; face.json at +0.5.
CvPoints to_cv(const core::FeaturePoints& p) {
  CvPoints out(kPoints);
  for (std::size_t i = 0; i < kPoints; ++i) out[i] = {p[i].x - 0.5f, p[i].y - 0.5f};
  return out;
}
core::Vec2 from_cv(cv::Point2f p) { return {p.x + 0.5f, p.y + 0.5f}; }

double distance(cv::Point2f a, cv::Point2f b) {
  return std::hypot(double(a.x - b.x), double(a.y - b.y));
}

/// Checks the settings once, so that a bad one is the first step's error, not OpenCV's assert.
std::string check_options(const TrackOptions& o) {
  if (o.window < 3 || o.window % 2 == 0)
    return "track: window " + std::to_string(o.window) + " must be odd and at least 3";
  if (o.lip_window != 0 && (o.lip_window < 3 || o.lip_window % 2 == 0))
    return "track: lip_window " + std::to_string(o.lip_window) +
           " must be 0, or odd and at least 3";
  if (o.levels < 0 || o.levels > 8)
    return "track: levels " + std::to_string(o.levels) + " must be 0..8";
  if (!(o.max_fb_error_px > 0) || !(o.max_refine_fb_error_px > 0) || !(o.max_refine_shift_px > 0))
    return "track: the error bounds must be positive";
  if (!(o.max_fine_back_difference >= 0) || !(o.max_anchor_difference >= 0))
    return "track: max_fine_back_difference and max_anchor_difference must be 0 or more";
  if (o.max_iterations < 1 || !(o.epsilon > 0))
    return "track: max_iterations must be at least 1 and epsilon positive";
  if (!(o.outline_inset_px >= 0) || o.outline_inset_px > 200)
    return "track: outline_inset_px " + std::to_string(o.outline_inset_px) + " must be 0..200";
  if (o.neighbours < 1 || o.neighbours > int(kPoints) - 1)
    return "track: neighbours " + std::to_string(o.neighbours) + " must be 1..16";
  if (!(o.side_search_px >= 0) || o.side_search_px > 64)
    return "track: side_search_px " + std::to_string(o.side_search_px) + " must be 0..64";
  return {};
}

using FP = core::FeaturePoint;
constexpr std::size_t at(FP p) { return std::size_t(p); }

/// The points TrackOptions::lip_shape places, as TrackStep's bits.
constexpr std::uint32_t kShapedLips = 1u << at(FP::UpperLipBottom) | 1u << at(FP::LowerLipTop) |
                                      1u << at(FP::LowerLipLeft) | 1u << at(FP::LowerLipRight);

/// A point in the mouth's frame: along the line from the left corner to the right one, and
/// across it (down when the mouth is level), from the left corner, in pixels.
struct MouthFrame {
  cv::Point2f origin, along, across;
  explicit MouthFrame(const CvPoints& p) : origin(p[at(FP::MouthLeft)]) {
    const cv::Point2f d = p[at(FP::MouthRight)] - origin;
    along = d * (1 / std::max(1e-3f, std::hypot(d.x, d.y)));
    across = {-along.y, along.x};
  }
  cv::Point2f local(cv::Point2f q) const {
    return {(q - origin).dot(along), (q - origin).dot(across)};
  }
  cv::Point2f image(cv::Point2f l) const { return origin + along * l.x + across * l.y; }
};

/// The lips' inner edges and the lower lip's sides placed from the outer four as the labelled
/// mouth has them (TrackOptions::lip_shape); `scale` is the head's since the labelled frame.
void shape_lips(const CvPoints& labelled, double scale, CvPoints& p) {
  const MouthFrame was(labelled), now(p);
  const auto thickness = [&](FP inner, FP outer) {
    return (was.local(labelled[at(inner)]) - was.local(labelled[at(outer)])) * float(scale);
  };
  cv::Point2f upper = thickness(FP::UpperLipBottom, FP::UpperLipTop);
  cv::Point2f lower = thickness(FP::LowerLipTop, FP::LowerLipBottom);
  // The outer edges' mid-line points keep their labelled place along the corners' line, as
  // a fraction of the mouth's width: LK cannot see motion along a lip's edge (the aperture
  // problem), and at a low bit rate they slid along it by up to 10 px.
  const float width0 = was.local(labelled[at(FP::MouthRight)]).x;
  const float width = now.local(p[at(FP::MouthRight)]).x;
  const auto on_mid_line = [&](FP q) {
    cv::Point2f l = now.local(p[at(q)]);
    if (std::abs(width0) > 1e-3f) l.x = was.local(labelled[at(q)]).x / width0 * width;
    p[at(q)] = now.image(l);
    return l;
  };
  const cv::Point2f top = on_mid_line(FP::UpperLipTop);
  const cv::Point2f bottom = on_mid_line(FP::LowerLipBottom);
  // A closed mouth whose lips press together: the inner edges would cross. They keep the
  // labelled gap (at least the warp's least separation, with a margin), and both lips thin in
  // proportion, as pressed lips do.
  const float rest_gap = std::max(
      (was.local(labelled[at(FP::LowerLipTop)]) - was.local(labelled[at(FP::UpperLipBottom)])).y,
      1.5f * core::kMinPointSeparation);
  const float room = bottom.y - top.y - rest_gap;
  if (upper.y - lower.y > room && upper.y - lower.y > 0) {
    const float k = std::max(0.f, room) / (upper.y - lower.y);
    upper.y *= k;
    lower.y *= k;
  }
  p[at(FP::UpperLipBottom)] = now.image(top + upper);
  p[at(FP::LowerLipTop)] = now.image(bottom + lower);
  for (const auto& [side, corner] :
       {std::pair{FP::LowerLipLeft, FP::MouthLeft}, std::pair{FP::LowerLipRight, FP::MouthRight}}) {
    // Where the side lies between its corner and the bottom, in each of the two directions.
    const cv::Point2f c0 = was.local(labelled[at(corner)]);
    const cv::Point2f span0 = was.local(labelled[at(FP::LowerLipBottom)]) - c0;
    const cv::Point2f s0 = was.local(labelled[at(side)]) - c0;
    const cv::Point2f f{std::abs(span0.x) > 1e-3f ? s0.x / span0.x : 0.5f,
                        std::abs(span0.y) > 1e-3f ? s0.y / span0.y : 1.0f};
    const cv::Point2f c = now.local(p[at(corner)]);
    const cv::Point2f span = now.local(p[at(FP::LowerLipBottom)]) - c;
    p[at(side)] = now.image(c + cv::Point2f{f.x * span.x, f.y * span.y});
  }
}

/// `p` moved along `across` (a unit vector) to where the strip of `labelled` about `label`
/// matches `frame` best, within `range` pixels (find_lip_side).
cv::Point2f search_across(const cv::Mat& labelled, cv::Point2f label, const cv::Mat& frame,
                          cv::Point2f p, cv::Point2f across, double range) {
  if (!(range > 0)) return p;
  const cv::Size strip(7, 15);  // along the lip x across it: the edge, lip above, skin below
  cv::Mat want, have;
  cv::getRectSubPix(labelled, strip, label, want, CV_32F);
  constexpr double kStep = 0.5;
  const int n = int(std::floor(range / kStep));
  std::vector<double> sad(std::size_t(2 * n + 1));
  for (int k = -n; k <= n; ++k) {
    cv::getRectSubPix(frame, strip, p + across * float(k * kStep), have, CV_32F);
    sad[std::size_t(k + n)] = cv::norm(want, have, cv::NORM_L1);
  }
  const auto best = std::size_t(std::min_element(sad.begin(), sad.end()) - sad.begin());
  if (best == 0 || best + 1 == sad.size()) return p;  // nothing in range looks like the side
  // The parabola through the best and its two neighbours, for a place between the steps.
  const double a = sad[best - 1], b = sad[best], c = sad[best + 1], den = a - 2 * b + c;
  const double t = (double(best) - n + (den > 0 ? 0.5 * (a - c) / den : 0.0)) * kStep;
  return p + across * float(t);
}

cv::Mat view(const GrayFrame& f) {
  return cv::Mat(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.pixels.data()));
}

}  // namespace

core::Vec2 find_lip_side(const GrayFrame& labelled, core::Vec2 label, const GrayFrame& frame,
                         core::Vec2 start, core::Vec2 across, double range_px) {
  const bool sized = labelled.width > 0 && labelled.height > 0 &&
                     labelled.pixels.size() == std::size_t(labelled.width) * labelled.height &&
                     frame.width > 0 && frame.height > 0 &&
                     frame.pixels.size() == std::size_t(frame.width) * frame.height;
  const float length = std::hypot(across.x, across.y);
  if (!sized || !(length > 1e-6f)) return start;
  // Points to OpenCV's pixel centres (-0.5); the direction as it is.
  return from_cv(search_across(view(labelled), {label.x - 0.5f, label.y - 0.5f}, view(frame),
                               {start.x - 0.5f, start.y - 0.5f},
                               {across.x / length, across.y / length}, range_px));
}

std::uint32_t shaped_points(const TrackOptions& options) {
  return options.lip_shape ? kShapedLips : 0u;
}

core::FeaturePoints place_lips_by_shape(const core::FeaturePoints& labelled, double scale,
                                        core::FeaturePoints points) {
  CvPoints p = to_cv(points);
  shape_lips(to_cv(labelled), scale, p);
  for (std::size_t i = 0; i < kPoints; ++i) points[i] = from_cv(p[i]);
  return points;
}

GrayFrame to_gray(const core::ImageRgba8& image) {
  GrayFrame g;
  g.width = image.width;
  g.height = image.height;
  const std::size_t n =
      std::size_t(std::max(0, image.width)) * std::size_t(std::max(0, image.height));
  g.pixels.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = image.pixels.data() + 4 * i;
    // BT.601 weights in 16.16 fixed point (19595 + 38470 + 7471 = 65536), rounded.
    g.pixels[i] = std::uint8_t((19595u * p[0] + 38470u * p[1] + 7471u * p[2] + 32768u) >> 16);
  }
  return g;
}

struct PointTracker::State {
  TrackOptions options;
  std::string setup_error;
  int width = 0, height = 0;
  cv::Size window, lip_window;
  cv::TermCriteria criteria;
  std::vector<cv::Mat> labelled_pyramid, prev_pyramid;
  CvPoints labelled;  ///< the labels as given, OpenCV coordinates
  CvPoints labels;    ///< where the points are followed in the labelled frame, OpenCV coordinates
  CvPoints current;
  /// From where a point is followed to where it is reported (non-zero for the outline's
  /// stand-ins, TrackOptions::outline_inset_px).
  CvPoints inset;
  core::FeaturePoints points{};
  /// For each point, its nearest other points in the labelled frame, nearest first.
  std::array<std::array<std::uint8_t, kPoints - 1>, kPoints> nearest{};

  std::vector<cv::Mat> pyramid(const GrayFrame& f) const {
    // A copy: the caller's buffer may change after the step returns.
    const cv::Mat image =
        cv::Mat(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.pixels.data())).clone();
    std::vector<cv::Mat> out;
    // The border must hold the larger window.
    const int border = std::max(window.width, lip_window.width);
    cv::buildOpticalFlowPyramid(image, out, cv::Size(border, border), options.levels);
    return out;
  }

  /// LK from `from` to `to` of the points `start`, starting at `guess` (moved in place).
  void lk(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to, const CvPoints& start,
          CvPoints& guess, std::vector<std::uint8_t>& status) const {
    std::vector<float> err;
    lk(from, to, start, guess, status, err);
  }
  /// The same, with each point's mean absolute difference between the two windows (grey
  /// levels); `lip_levels` (>= 0) the pyramid levels for the lips instead of options.levels;
  /// `lips_only`: the other points are not followed (status 0, guess unchanged).
  void lk(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to, const CvPoints& start,
          CvPoints& guess, std::vector<std::uint8_t>& status, std::vector<float>& err,
          int lip_levels = -1, bool lips_only = false) const {
    if (lip_window == window && lip_levels < 0 && !lips_only) {
      cv::calcOpticalFlowPyrLK(from, to, start, guess, status, err, window, options.levels,
                               criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
      return;
    }
    // The lips with their own window, the rest with the face's.
    status.assign(kPoints, 0);
    err.assign(kPoints, 0.f);
    for (const bool lips : {true, false}) {
      if (!lips && lips_only) break;
      const std::size_t begin = lips ? 0 : kLipPoints, end = lips ? kLipPoints : kPoints;
      const auto first = std::ptrdiff_t(begin), last = std::ptrdiff_t(end);
      const CvPoints from_points(start.begin() + first, start.begin() + last);
      CvPoints to_points(guess.begin() + first, guess.begin() + last);
      std::vector<std::uint8_t> part_status;
      std::vector<float> part_err;
      cv::calcOpticalFlowPyrLK(from, to, from_points, to_points, part_status, part_err,
                               lips ? lip_window : window,
                               lips && lip_levels >= 0 ? lip_levels : options.levels, criteria,
                               cv::OPTFLOW_USE_INITIAL_FLOW);
      for (std::size_t i = begin; i < end; ++i) {
        guess[i] = to_points[i - begin];
        status[i] = part_status[i - begin];
        err[i] = part_err[i - begin];
      }
    }
  }

  /// The mean absolute difference, grey levels, between point i's window in the labelled frame
  /// and one at `p` in `frame`, at the full image: what LK's err measures.
  double window_difference(const std::vector<cv::Mat>& frame, cv::Point2f p, std::size_t i) const {
    const cv::Size w = i < kLipPoints ? lip_window : window;
    cv::Mat a, b;
    cv::getRectSubPix(labelled_pyramid[0], w, labels[i], a, CV_32F);
    cv::getRectSubPix(frame[0], w, p, b, CV_32F);
    return cv::norm(a, b, cv::NORM_L1) / double(w.area());
  }

  /// The least-squares similarity (rotation, scale, shift) that takes the points `use` from
  /// `before` to `after`: their centroids, and a, b of the linear part [a -b; b a] (1, 0, a
  /// shift, when they are one or all in one place).
  struct Similarity {
    cv::Point2d from{0, 0}, to{0, 0};
    double a = 1, b = 0;
    cv::Point2d linear(cv::Point2d p) const { return {a * p.x - b * p.y, b * p.x + a * p.y}; }
  };
  static Similarity fit(const CvPoints& before, const CvPoints& after,
                        const std::array<std::size_t, kPoints>& use, std::size_t n) {
    Similarity t;
    for (std::size_t k = 0; k < n; ++k) {
      t.from += cv::Point2d(before[use[k]]);
      t.to += cv::Point2d(after[use[k]]);
    }
    t.from *= 1.0 / double(n);
    t.to *= 1.0 / double(n);
    double spread = 0, dot = 0, cross = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const cv::Point2d p = cv::Point2d(before[use[k]]) - t.from;
      const cv::Point2d q = cv::Point2d(after[use[k]]) - t.to;
      spread += p.dot(p);
      dot += p.dot(q);
      cross += p.x * q.y - p.y * q.x;
    }
    if (spread >= 1e-6) {
      t.a = dot / spread;
      t.b = cross / spread;
    }
    return t;
  }

  /// Where `p` goes if it moves as the points `use` moved from `before` to `after` (their
  /// similarity, above); `p` itself when there are none.
  static cv::Point2f move_like(cv::Point2f p0, const CvPoints& before, const CvPoints& after,
                               const std::array<std::size_t, kPoints>& use, std::size_t n) {
    if (n == 0) return p0;
    const Similarity t = fit(before, after, use, n);
    return cv::Point2f(t.to + t.linear(cv::Point2d(p0) - t.from));
  }

  /// Point i moved as its nearest good neighbours (options.neighbours of them) moved. Two lip
  /// points go by the head instead, which does not drift as a chain of frame-to-frame estimates
  /// does: the top of the upper lip, where the labelled frame has it, moved as the head (the
  /// forehead, temples, cheeks and nose) moved since then; the lower lip's bottom the same,
  /// and as far again as the chin moved against the head, since the jaw carries it. At a low
  /// bit rate the lower lip's bottom is lost in a third of the frames.
  cv::Point2f from_neighbours(std::size_t i, const CvPoints& before, const CvPoints& after,
                              const std::array<bool, kPoints>& good) const {
    std::array<std::size_t, kPoints> use{};
    std::size_t n = 0;
    const bool upper = i == at(FP::UpperLipTop);
    const bool lower = i == at(FP::LowerLipBottom) && good[at(FP::Chin)];
    if (upper || lower) {
      for (const FP j : {FP::Forehead, FP::TempleRight, FP::TempleLeft, FP::CheekRight,
                         FP::CheekLeft, FP::NoseTip})
        if (good[at(j)]) use[n++] = at(j);
      if (n >= 2) {
        const Similarity head = fit(labels, after, use, n);
        const auto moved = [&](cv::Point2f p) {
          return cv::Point2f(head.to + head.linear(cv::Point2d(p) - head.from));
        };
        if (upper) return moved(labels[i]);
        return moved(labels[i]) + (after[at(FP::Chin)] - moved(labels[at(FP::Chin)]));
      }
      n = 0;
    }
    if (i == at(FP::LowerLipBottom)) {
      // The chin lost too: as the jaws (both good) moved since the labelled frame.
      for (const FP j : {FP::JawLeft, FP::JawRight})
        if (good[at(j)]) use[n++] = at(j);
      if (n == 2) return move_like(labels[i], labels, after, use, n);
      n = 0;
    }
    // Without the head (fewer than two of its points good): the upper lip rises as the jaw
    // drops, and the jaw's points would pull it down with them.
    for (std::uint8_t j : nearest[i]) {
      if (n == std::size_t(options.neighbours)) break;
      if (upper && (j == at(FP::LowerLipBottom) || j == at(FP::Chin))) continue;
      if (good[j]) use[n++] = j;
    }
    return move_like(before[i], before, after, use, n);
  }
};

PointTracker::PointTracker(const GrayFrame& labelled, const core::FeaturePoints& labels,
                           TrackOptions options)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.options = options;
  s.points = labels;
  s.labels = s.labelled = to_cv(labels);
  s.inset.assign(kPoints, cv::Point2f(0, 0));
  const cv::Point2f nose = s.labels[std::size_t(core::FeaturePoint::NoseTip)];
  for (std::size_t i = kLipPoints; i < std::size_t(core::FeaturePoint::NoseTip); ++i) {
    const cv::Point2f towards = nose - s.labels[i];
    const double length = std::hypot(double(towards.x), double(towards.y));
    if (length < 1e-6) continue;
    const double move = std::min(options.outline_inset_px, 0.5 * length);
    s.inset[i] = towards * float(move / length);
    s.labels[i] += s.inset[i];
  }
  s.current = s.labels;
  s.setup_error = check_options(options);
  if (s.setup_error.empty() && (labelled.width <= 0 || labelled.height <= 0))
    s.setup_error =
        "track: the labelled frame is empty (" + size_text(labelled.width, labelled.height) + ")";
  if (s.setup_error.empty() &&
      labelled.pixels.size() != std::size_t(labelled.width) * std::size_t(labelled.height))
    s.setup_error = "track: the labelled frame has " + std::to_string(labelled.pixels.size()) +
                    " bytes, not " + size_text(labelled.width, labelled.height);
  for (std::size_t i = 0; i < kPoints; ++i) {
    std::size_t k = 0;
    for (std::size_t j = 0; j < kPoints; ++j)
      if (j != i) s.nearest[i][k++] = std::uint8_t(j);
    std::stable_sort(s.nearest[i].begin(), s.nearest[i].end(), [&](std::uint8_t a, std::uint8_t b) {
      return distance(s.labels[a], s.labels[i]) < distance(s.labels[b], s.labels[i]);
    });
  }
  if (!s.setup_error.empty()) return;
  s.width = labelled.width;
  s.height = labelled.height;
  s.window = cv::Size(options.window, options.window);
  s.lip_window =
      options.lip_window == 0 ? s.window : cv::Size(options.lip_window, options.lip_window);
  s.criteria = cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                options.max_iterations, options.epsilon);
  s.labelled_pyramid = s.pyramid(labelled);
  s.prev_pyramid = s.labelled_pyramid;
}

PointTracker::~PointTracker() = default;
PointTracker::PointTracker(PointTracker&&) noexcept = default;
PointTracker& PointTracker::operator=(PointTracker&&) noexcept = default;

const core::FeaturePoints& PointTracker::points() const { return state_->points; }

core::Result<TrackStep> PointTracker::step(const GrayFrame& next) {
  State& s = *state_;
  if (!s.setup_error.empty()) return core::Error{s.setup_error};
  if (next.width != s.width || next.height != s.height)
    return core::Error{"track: the frame is " + size_text(next.width, next.height) +
                       ", the labelled frame " + size_text(s.width, s.height)};
  if (next.pixels.size() != std::size_t(next.width) * std::size_t(next.height))
    return core::Error{"track: the frame has " + std::to_string(next.pixels.size()) +
                       " bytes, not " + size_text(next.width, next.height)};
  const std::vector<cv::Mat> next_pyramid = s.pyramid(next);
  const TrackOptions& o = s.options;

  // Forwards from the last frame, then back: a point whose way back misses its start has
  // followed something that is not there in both frames (an occluder, a changing lip).
  CvPoints forward = s.current, back = s.current;
  std::vector<std::uint8_t> fwd_ok, back_ok;
  std::vector<float> fwd_difference;
  s.lk(s.prev_pyramid, next_pyramid, s.current, forward, fwd_ok, fwd_difference);
  s.lk(next_pyramid, s.prev_pyramid, forward, back, back_ok);
  std::array<bool, kPoints> good{};
  bool lip_lost = false;
  for (std::size_t i = 0; i < kPoints; ++i) {
    good[i] = fwd_ok[i] && back_ok[i] && distance(back[i], s.current[i]) <= o.max_fb_error_px;
    lip_lost |= i < kLipPoints && !good[i] && fwd_ok[i];
  }
  if (lip_lost && o.max_fine_back_difference > 0) {
    // A lip whose way back flew off where its coarse windows take in the whole mouth: the way
    // back again at the full image, from where it started, and the two windows alike.
    CvPoints fine_back = s.current;
    std::vector<std::uint8_t> fine_ok;
    std::vector<float> unused;
    s.lk(next_pyramid, s.prev_pyramid, forward, fine_back, fine_ok, unused, 0, true);
    for (std::size_t i = 0; i < kLipPoints; ++i)
      if (!good[i] && fwd_ok[i] && fine_ok[i] &&
          distance(fine_back[i], s.current[i]) <= o.max_fb_error_px &&
          double(fwd_difference[i]) <= o.max_fine_back_difference)
        good[i] = true;
  }
  // The points the lips' shape places are followed, but never trusted: they are nobody's
  // neighbour or anchor (each would carry the outer lips' own error back to them).
  const std::uint32_t shaped = shaped_points(o);
  std::array<bool, kPoints> trusted = good;
  for (std::size_t i = 0; i < kPoints; ++i)
    if ((shaped >> i) & 1u) trusted[i] = false;

  TrackStep out;
  CvPoints placed = forward;
  if (o.refine_to_labelled) {
    // From the labelled frame straight to this one, starting where the frame-to-frame track
    // put each point: no error is carried over from earlier frames where this holds.
    CvPoints refined = forward, refined_back = s.labels;
    std::vector<std::uint8_t> ref_ok, ref_back_ok;
    s.lk(s.labelled_pyramid, next_pyramid, s.labels, refined, ref_ok);
    s.lk(next_pyramid, s.labelled_pyramid, refined, refined_back, ref_back_ok);
    for (std::size_t i = 0; i < kPoints; ++i) {
      if (!trusted[i] || !ref_ok[i] || !ref_back_ok[i]) continue;
      if (distance(refined_back[i], s.labels[i]) > o.max_refine_fb_error_px) continue;
      if (distance(refined[i], forward[i]) > o.max_refine_shift_px) continue;
      placed[i] = refined[i];
      out.refined |= 1u << i;
    }
  }
  for (std::size_t i = 0; i < kPoints; ++i) {
    if (good[i]) continue;
    placed[i] = s.from_neighbours(i, s.current, placed, trusted);
    out.reestimated |= 1u << i;
  }
  if (o.refine_to_labelled && out.refined != 0 && o.max_anchor_difference > 0) {
    // The points not refined are looked for where the labelled frame has them, moved as the
    // refined points moved from there: a lip lost while the mouth was open is found again
    // when it closes, looking as it did when labelled.
    std::array<std::size_t, kPoints> anchors{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < kPoints; ++i)
      if ((out.refined >> i) & 1u) anchors[n++] = i;
    CvPoints found(kPoints), found_back = s.labels;
    for (std::size_t i = 0; i < kPoints; ++i)
      found[i] = State::move_like(s.labels[i], s.labels, placed, anchors, n);
    std::vector<std::uint8_t> found_ok, found_back_ok;
    std::vector<float> difference, back_difference;
    s.lk(s.labelled_pyramid, next_pyramid, s.labels, found, found_ok, difference);
    s.lk(next_pyramid, s.labelled_pyramid, found, found_back, found_back_ok, back_difference);
    for (std::size_t i = 0; i < kPoints; ++i) {
      if ((out.refined >> i) & 1u || !found_ok[i] || !found_back_ok[i]) continue;
      if (distance(found_back[i], s.labels[i]) > o.max_refine_fb_error_px) continue;
      if (double(difference[i]) > o.max_anchor_difference) continue;
      // Found where the labelled window matches no better than where the point was followed:
      // along the jaw's edge a match slides, and the followed point was right.
      if (double(difference[i]) >= s.window_difference(next_pyramid, placed[i], i)) continue;
      placed[i] = found[i];
      out.refined |= 1u << i;
      out.reestimated &= ~(1u << i);
    }
  }
  // The outline's stand-ins give their points back at the labelled offset, turned and scaled
  // as the head (the outline and the nose) turned and scaled since the labelled frame.
  std::array<std::size_t, kPoints> head{};
  std::size_t n_head = 0;
  for (std::size_t i = kLipPoints; i < kPoints; ++i)
    if (good[i]) head[n_head++] = i;
  const State::Similarity pose =
      n_head >= 2 ? State::fit(s.labels, placed, head, n_head) : State::Similarity{};
  CvPoints reported(kPoints);
  for (std::size_t i = 0; i < kPoints; ++i)
    reported[i] = placed[i] - cv::Point2f(pose.linear(cv::Point2d(s.inset[i])));
  if (o.lip_shape) {
    shape_lips(s.labelled, std::hypot(pose.a, pose.b), reported);
    const MouthFrame mouth(reported);
    for (const FP side : {FP::LowerLipLeft, FP::LowerLipRight})
      reported[at(side)] = search_across(s.labelled_pyramid[0], s.labels[at(side)], next_pyramid[0],
                                         reported[at(side)], mouth.across, o.side_search_px);
    // Followed from there (they have no stand-in) in the next step.
    for (std::size_t i = 0; i < kPoints; ++i)
      if ((shaped >> i) & 1u || i == at(FP::UpperLipTop) || i == at(FP::LowerLipBottom))
        placed[i] = reported[i];
    out.reestimated &= ~shaped;
    out.refined &= ~shaped;
  }
  for (std::size_t i = 0; i < kPoints; ++i) out.points[i] = from_cv(reported[i]);
  s.current = std::move(placed);
  s.points = out.points;
  s.prev_pyramid = next_pyramid;
  return out;
}

}  // namespace talkface::platform::track
