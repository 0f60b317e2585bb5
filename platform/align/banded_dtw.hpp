#pragma once
/// \file banded_dtw.hpp
/// Dynamic time warping of one MFCC sequence onto another inside a band around their scaled
/// diagonal (Sakoe and Chiba's band; the aeneas aligner's approach): the path pairs every
/// frame of the query (Flite's synthetic reading) with frames of the reference (the
/// recording), and its mean cost says how well the two match (a script that is not what was
/// said costs clearly more). Pure.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "align/mfcc.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::align {

/// The band: cells more than `band_frames` away from the diagonal (scaled to the two lengths)
/// are never visited, so the work and memory are about 2 · band_frames per query frame
/// instead of the reference's length. 1,000 frames (10 s at a 10 ms hop) lets a reader drift
/// ten seconds from an even pace; a minute against a minute is then 12 M cells (12 MB of step
/// marks) instead of 36 M, and a ten-minute reading stays linear in its length.
struct DtwOptions {
  std::size_t band_frames = 1000;
};

/// One step of the path: a query frame matched with a reference frame.
struct WarpStep {
  std::uint32_t query = 0;
  std::uint32_t reference = 0;
};

/// The cheapest path from (0, 0) to (last, last), monotone in both sequences.
struct WarpPath {
  std::vector<WarpStep> steps;  ///< in order; both indices never decrease, each by ≤ 1
  double mean_cost = 0;         ///< the path's summed frame cost over its steps, in [0, 2]
};

/// Aligns `query` to `reference`. The frame cost is the cosine distance (1 − cos) of c1..cN
/// after each sequence's cepstral mean is taken away: c0 (loudness) is left out and the mean
/// removes the microphone's and the voice's average spectral tilt, so a female synthetic voice
/// and a male speaker still compare by what they say. Steps: right, down, diagonal, each
/// paying the cost of the cell it enters. Errors: an empty sequence; sequences of different
/// coefficient counts, rates or hops (their frames would not mean the same time).
core::Result<WarpPath> banded_dtw(const MfccFeatures& query, const MfccFeatures& reference,
                                  const DtwOptions& options = {});

}  // namespace talkface::platform::align
