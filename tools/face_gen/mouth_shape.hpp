#pragma once
/// \file mouth_shape.hpp
/// MouthShape: the mouth of one viseme key as a handful of numbers (pixels at 512 x 512, in
/// face-local coordinates: u to the right from the mouth centre, v down from the rest line
/// where closed lips meet), and the lip curves they define.

#include <string_view>

namespace talkface::tools::face_gen {

struct MouthShape {
  float half_width = 50;   ///< centre to each corner
  float lip_up = 1;        ///< upper lip's inner edge above the rest line, at the centre
  float jaw = 0;           ///< jaw drop: lower teeth, chin and jaw line move down by this
  float lower_show = 1;    ///< lower lip's inner edge below the lower teeth's top (may be < 0)
  float upper_thick = 9;   ///< red of the upper lip at the centre
  float lower_thick = 11;  ///< red of the lower lip at the centre
  float round = 0;         ///< 0 spread/neutral .. 1 rounded, pushed-out lips
  float smile = 0;         ///< corners raised by this
  float tongue = 0;        ///< 0 none .. 1 tongue body visible in the opening
  bool tongue_tip = false; ///< tongue tip between the teeth (TH)
  bool tuck = false;       ///< lower lip tucked under the upper teeth (F)
};

/// The mouth of a key by its name: a viseme ("AA"), "blink" (as CM) or anything else (as CM).
MouthShape mouth_for(std::string_view key);

/// Upper teeth's edge below the rest line (fixed to the skull).
inline constexpr float kUpperTeethEdge = 2.5f;

/// The lip curves of a shape, v as a function of u (face-local pixels).
class MouthCurves {
 public:
  explicit MouthCurves(const MouthShape& s);
  float half_width() const { return w_; }
  float inner_half_width() const { return wi_; }
  float rest(float u) const;         ///< rest line (corners raised by smile)
  float upper_outer(float u) const;  ///< top of the upper lip
  float upper_inner(float u) const;  ///< bottom of the upper lip (top of the opening)
  float lower_inner(float u) const;  ///< top of the lower lip (bottom of the opening)
  float lower_outer(float u) const;  ///< bottom of the lower lip
  float lower_teeth_top() const { return s_.jaw + 0.5f; }
  const MouthShape& shape() const { return s_; }

 private:
  float env_out(float u) const;
  float env_in(float u) const;
  MouthShape s_;
  float w_, wi_;
};

}  // namespace talkface::tools::face_gen
