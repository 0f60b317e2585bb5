#pragma once
/// \file sheet_label.hpp
/// The label of a frame on `render`'s contact sheet (and in its refusal messages): the time and
/// the keys shown. Its own file so that cmd_render.cpp stays the command's wiring.

#include <string>

#include "talkface/core/text/coarticulation.hpp"

namespace talkface::app {

/// "1.23 s  AA (P>AA 0.62)" for the pairwise blend (the key that dominates first), or
/// "1.23 s  AA 0.61 P 0.30" with co-articulation (the heaviest keys, those of 5 % or more).
std::string sheet_label(double t, const core::VisemeBlend& blend, core::Coarticulation mode);

}  // namespace talkface::app
