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
/// The parameters, one row per viseme class, are in one table (coarticulation.cpp) with their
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

/// The dominance function of one viseme class (seconds).
struct Dominance {
  float alpha = 1;       ///< the peak, at the target
  float theta_rise = 1;  ///< rate before the target (anticipation), 1/s^c
  float theta_fall = 1;  ///< rate after it (carry-over), 1/s^c
  float c = 1;           ///< the exponent of |tau|
};

/// The row of the table for a viseme class.
const Dominance& dominance_of(Viseme v);

/// D(tau) of a class, tau = t - target time in seconds.
float dominance(const Dominance& d, double tau);

/// How far from a target (seconds) its dominance is still looked at. Beyond it every class is
/// below 0.2 % of its peak (checked by the tests), so leaving it out changes no weight visibly.
inline constexpr double kDominanceHorizon = 0.5;

}  // namespace talkface::core
