#pragma once
/// \file coarticulation.hpp
/// Co-articulation in the manner of Cohen and Massaro (1993): every viseme target of a track
/// carries a dominance function around its time, and at each instant the face shows the
/// normalised dominances of the nearby targets as the weights of up to 4 keys. The paper's
/// pairwise blend (Track::sample(t)) ignores co-articulation; this is the general form that
/// core::FrameSampler's BlendState takes (converted where the sampler is called, so core/text
/// does not depend on core/warp).
///
/// The dominance of a target at time t_k, seen at t (tau = t - t_k, seconds):
///     D(tau) = alpha * exp(-theta_rise * |tau|^c)   for tau < 0 (before the target)
///     D(tau) = alpha * exp(-theta_fall * |tau|^c)   for tau >= 0 (after it)
/// with theta from the class's widths and the target's local spacing (target_dominance). The
/// parameters, one row per viseme class, are in one table (coarticulation.cpp) with their
/// sources; docs/timing.md describes the model and how the values were chosen.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "talkface/core/viseme.hpp"

namespace talkface::core {

/// How Track::sample blends keys: the paper's pairwise transition, or dominance functions.
enum class Coarticulation : std::uint8_t { Off, On };

/// "off" or "on".
std::string_view coarticulation_name(Coarticulation mode);
/// Parses "on" or "off" as coarticulation_name prints them.
std::optional<Coarticulation> parse_coarticulation(std::string_view name);

inline constexpr int kMaxVisemeBlend = 4;  ///< as many keys as core::FrameSampler blends

struct VisemeWeight {
  Viseme viseme = Viseme::CM;
  float weight = 0;  ///< 0..1
};

/// Up to 4 distinct visemes with weights summing to 1 (within float rounding). With
/// co-articulation the heaviest key comes first; the pairwise form keeps the paper's order
/// (A with 1 - c, then B with c), so that its conversion to fixed point stays exact.
struct VisemeBlend {
  std::array<VisemeWeight, kMaxVisemeBlend> keys{};
  std::uint8_t count = 0;
};

/// The dominance function of one viseme class. Its widths are fractions of the target's local
/// spacing (the mean of the intervals to the targets before and after it, seconds), so a class
/// overlaps its neighbours by the same share at every speech rate, as the pairwise blend does.
struct Dominance {
  float alpha = 1;  ///< the peak, at the target
  float rise = 1;   ///< half-width before the target (anticipation), in local spacings
  float fall = 1;   ///< half-width after it (carry-over), in local spacings
  float c = 2;      ///< the exponent of |tau|
};

/// The row of the table for a viseme class.
const Dominance& dominance_of(Viseme v);

/// The local spacing is held to this range: a target next to a long pause does not spread
/// over the pause, and two targets at nearly one time do not become spikes.
inline constexpr double kMinSpacing = 0.03;
inline constexpr double kMaxSpacing = 0.25;

/// One target's dominance function, made once per target when the track is built:
/// D(tau) = alpha * exp(-theta * |tau|^c), theta = (width * spacing)^-c on each side.
struct TargetDominance {
  double alpha = 1;
  double theta_rise = 1;  ///< 1/s^c, for tau < 0 (before the target)
  double theta_fall = 1;  ///< 1/s^c, for tau >= 0
  double c = 2;
  double reach = 0;  ///< |tau| (s) beyond which D < 1e-4 alpha: left out of the sum
};

/// What rest (CM) gains over the lead-in and the tail as the other targets fade out (x 1 - the
/// envelope): ten times a vowel's peak, so the face is at rest well before the blend's ends.
inline constexpr double kRestHold = 10;

/// The dominance function of a target of class v whose local spacing is `spacing` seconds.
TargetDominance target_dominance(Viseme v, double spacing);

/// D(tau), tau = t - the target's time in seconds (0 beyond the reach).
double dominance(const TargetDominance& d, double tau);

}  // namespace talkface::core
