/// \file sheet_label.cpp
/// A contact-sheet tile's label (sheet_label.hpp).

#include "sheet_label.hpp"

#include <algorithm>
#include <cstdio>

#include "talkface/core/text/track.hpp"

namespace talkface::app {

std::string sheet_label(double t, const core::VisemeBlend& blend, core::Coarticulation mode) {
  char buf[96];
  if (mode == core::Coarticulation::On) {
    // The keys heaviest first, each with its weight; the three that a tile has room for, and
    // only those that show (5 % or more).
    int n = std::snprintf(buf, sizeof buf, "%.2f s ", t);
    for (int i = 0; i < std::min<int>(blend.count, 3) &&
                    (i == 0 || blend.keys[i].weight >= 0.05f) && n > 0 && n < int(sizeof buf);
         ++i)
      n += std::snprintf(buf + n, sizeof buf - std::size_t(n), " %s %.2f",
                         std::string(core::viseme_name(blend.keys[i].viseme)).c_str(),
                         double(blend.keys[i].weight));
    return buf;
  }
  const core::TrackSample s{blend.keys[0].viseme, blend.keys[1].viseme, blend.keys[1].weight};
  const std::string a(core::viseme_name(s.a)), b(core::viseme_name(s.b));
  // The key that dominates the picture first; the transition and its position after it.
  const std::string& shown = s.c < 0.5f ? a : b;
  if (s.a == s.b || s.c <= 0.0f || s.c >= 1.0f)
    std::snprintf(buf, sizeof buf, "%.2f s  %s", t, shown.c_str());
  else
    std::snprintf(buf, sizeof buf, "%.2f s  %s (%s>%s %.2f)", t, shown.c_str(), a.c_str(),
                  b.c_str(), double(s.c));
  return buf;
}

}  // namespace talkface::app
