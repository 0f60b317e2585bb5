#pragma once
/// \file label_points.hpp
/// make-face's --label: the 17 points of one frame, as LabelMe writes them for a still of it.

#include <string>

#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::platform::makeface {

/// Reads the LabelMe file at `path` for a frame of `frame_w` × `frame_h`. One error lists every
/// problem, one a line, each naming the file: unreadable, not LabelMe JSON, a label that is not
/// one of the 17, given twice or missing, a point outside the frame, a file made for a still of
/// another size.
core::Result<core::FeaturePoints> read_label_points(const std::string& path, int frame_w,
                                                    int frame_h);

}  // namespace talkface::platform::makeface
