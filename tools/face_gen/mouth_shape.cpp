#include "mouth_shape.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace talkface::tools::face_gen {

MouthShape mouth_for(std::string_view key) {
  // {half_width, lip_up, jaw, lower_show, upper_thick, lower_thick, round, smile, tongue, tip, tuck}
  // Closed: lips meet (a 2 px dark seam, so that the inner points stay distinct). Open vowels
  // drop the jaw; spread vowels widen and raise the upper lip to show teeth; rounded ones narrow
  // and thicken the lips.
  const std::string k(key);
  if (k == "P") return {48, 1, 0, 0.5f, 8, 9.5f, 0.05f, 0, 0, false, false};  // pressed lips, P B M
  if (k == "F") return {50, 5, 1.5f, -2.5f, 8.5f, 7.5f, 0, 0.5f, 0, false, true};  // lower lip under upper teeth
  if (k == "TH") return {49, 3, 5, 2, 8.5f, 10, 0, 0, 0.3f, true, false};
  if (k == "W") return {29, 2.5f, 3, 1.5f, 12, 13.5f, 1, 0, 0, false, false};
  if (k == "UW") return {27, 3.5f, 4, 2.5f, 12, 13, 1, 0, 0, false, false};
  if (k == "OW") return {33, 5, 9, 4, 11, 12.5f, 0.85f, 0, 0.2f, false, false};
  if (k == "OY") return {35, 5, 10, 4, 10.5f, 12, 0.75f, 0, 0.2f, false, false};
  if (k == "AO") return {40, 6, 16, 5, 9.5f, 11, 0.5f, 0, 0.4f, false, false};
  if (k == "AA") return {47, 8, 26, 6, 8.5f, 10, 0.15f, 0, 0.6f, false, false};
  if (k == "AW") return {44, 7, 22, 5.5f, 9, 10.5f, 0.3f, 0, 0.5f, false, false};
  if (k == "AY") return {49, 8, 22, 6, 8.5f, 10, 0.1f, 1, 0.5f, false, false};
  if (k == "AE") return {54, 8, 17, 6, 8, 9.5f, 0, 2, 0.5f, false, false};
  if (k == "AH") return {48, 6, 15, 5, 8.5f, 10, 0.1f, 0, 0.4f, false, false};
  if (k == "EH") return {54, 7, 10, 4, 8, 9.5f, 0, 2, 0.4f, false, false};
  if (k == "EY") return {57, 7, 6, 3.5f, 8, 9.5f, 0, 3, 0.3f, false, false};
  if (k == "IY") return {60, 6.5f, 2, 3.5f, 7.5f, 9, 0, 4, 0, false, false};   // spread, teeth together
  if (k == "IH") return {56, 6.5f, 4.5f, 3, 8, 9.5f, 0, 3, 0.2f, false, false};
  if (k == "ER") return {40, 4, 6, 2.5f, 10, 11.5f, 0.55f, 0, 0.2f, false, false};
  if (k == "UH") return {39, 4.5f, 7, 3, 10, 11.5f, 0.6f, 0, 0.1f, false, false};
  if (k == "CH") return {40, 5, 2, 3, 10.5f, 12, 0.6f, 0, 0, false, false};  // protruded, teeth together
  if (k == "K") return {50, 5, 8, 3.5f, 8.5f, 10, 0, 1, 0.5f, false, false};
  if (k == "T") return {52, 5, 3, 3, 8.5f, 10, 0, 1.5f, 0, false, false};   // teeth close, T D S Z
  if (k == "HH") return {50, 5, 12, 4, 8.5f, 10, 0.1f, 0, 0.3f, false, false};
  if (k == "Y") return {55, 5, 4, 2.5f, 8, 9.5f, 0, 3, 0.2f, false, false};
  if (k == "NG") return {50, 4.5f, 9, 3, 8.5f, 10, 0, 0.5f, 0.8f, false, false};
  return {50, 1, 0, 0.5f, 9, 11, 0, 0, 0, false, false};  // CM and blink: rest
}

MouthCurves::MouthCurves(const MouthShape& s) : s_(s), w_(s.half_width) {
  // Rounded lips keep a small round opening inside thick lips; spread lips open nearly to the
  // corners.
  const float open = s.lip_up + s.jaw + s.lower_show;
  wi_ = std::max(2.f, w_ - 3.f - s.round * std::max(0.f, w_ - 3.f - (0.55f * open + 6.f)));
}

float MouthCurves::rest(float u) const {
  const float t = u / w_;
  return -s_.smile * t * t;
}

float MouthCurves::env_out(float u) const {
  const float t = std::min(1.f, std::abs(u) / w_);
  return std::pow(1.f - std::pow(t, 2.2f - 0.2f * s_.round), 0.55f);
}

float MouthCurves::env_in(float u) const {
  const float t = std::min(1.f, std::abs(u) / wi_);
  const float p = 3.2f - 1.2f * s_.round;  // squarer opening when spread, elliptic when round
  return std::pow(1.f - std::pow(t, p), 0.6f - 0.1f * s_.round);
}

float MouthCurves::upper_inner(float u) const { return rest(u) - s_.lip_up * env_in(u); }

float MouthCurves::lower_inner(float u) const {
  return rest(u) + (s_.jaw + s_.lower_show) * env_in(u);
}

float MouthCurves::upper_outer(float u) const {
  const float t = std::abs(u) / w_;
  // Cupid's bow: a dip on the mid-line between two peaks.
  const float bow = 1.f - 0.2f * std::exp(-(t / 0.09f) * (t / 0.09f)) +
                    0.1f * std::exp(-((t - 0.3f) / 0.15f) * ((t - 0.3f) / 0.15f));
  const float base = rest(u) - (s_.lip_up * env_in(u) + s_.upper_thick * bow * env_out(u));
  return std::min(base, upper_inner(u));
}

float MouthCurves::lower_outer(float u) const {
  const float t = std::min(1.f, std::abs(u) / w_);
  const float full = std::pow(1.f - std::pow(t, 2.5f), 0.7f);
  return std::max(rest(u) + (s_.jaw + s_.lower_show) * env_in(u) + s_.lower_thick * full, lower_inner(u));
}

}  // namespace talkface::tools::face_gen
