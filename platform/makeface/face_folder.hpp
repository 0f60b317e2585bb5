#pragma once
/// \file face_folder.hpp
/// Writes a new face folder (docs/face-format.md) as make-face makes it: one PNG per key, the
/// key's 17 points in a LabelMe file beside it (AE.png, AE.json: where LabelMe saves them, so a
/// point is corrected by opening the image in LabelMe and saving), face.json naming the images,
/// and a report of how each key was made. The whole folder is written beside DIR under a
/// temporary name and renamed to DIR when complete, so a failed or interrupted make-face leaves
/// no half-made face; an existing DIR is never replaced (it may hold corrections made by hand).

#include <string>
#include <vector>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::platform::makeface {

struct NewKey {
  std::string name;  ///< a viseme class ("AE") or "blink"
  core::ImageRgba8 image;
  core::FeaturePoints points{};
};

struct NewFace {
  std::string name;          ///< face.json's "name"
  std::string description;   ///< face.json's "description" (where it was made from)
  std::vector<NewKey> keys;  ///< all of one size
  core::GridSettings grid;   ///< face.json's "grid" (its meshes' cells, docs/face-format.md)
  std::string report;        ///< written as make-face.txt
};

/// Whether DIR can be made: it does not exist (or is an empty folder) and its parent does.
/// Checked before the work starts, so a minute of decoding is not spent on a refused output.
core::Status check_new_face_dir(const std::string& dir);

/// Writes the face to DIR (see the file comment). Errors name the path and the reason; after an
/// error nothing is left of the temporary folder.
core::Status write_face_folder(const std::string& dir, const NewFace& face);

}  // namespace talkface::platform::makeface
