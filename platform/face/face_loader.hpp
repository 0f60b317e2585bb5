#pragma once
/// \file face_loader.hpp
/// Loads a face folder (docs/face-format.md): face.json, one PNG or JPEG per key, the feature
/// points inline or in LabelMe files beside the images. Validation collects every problem it
/// finds, each naming the file, the key and the field, instead of stopping at the first.
///
/// Load time only; allocation and file access. Not thread-safe per call arguments; distinct
/// calls may run on distinct threads.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "face/face_error.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_model.hpp"
#include "talkface/core/warp/warp_settings.hpp"

namespace talkface::platform::face {

/// The schema versions this loader reads.
inline constexpr int kFaceSchemaVersion = 1;

/// The manifest's file name inside a face folder.
inline constexpr const char* kManifestName = "face.json";

/// Extra keys accepted besides the 26 visemes.
inline constexpr const char* kBlinkKey = "blink";

struct FaceLoadOptions {
  /// Run the fold-over check over all ordered transitions (the costliest part: 702 warps for
  /// 27 keys). Structural errors skip it, since the warps need a well-formed face.
  bool check_fold_overs = true;
  /// At most this many fold-over transitions are listed one by one; the rest are counted.
  int max_fold_errors_listed = 40;
  /// The warp the fold check uses: the player's default unless told otherwise.
  core::WarpSettings warp;
};

/// What loading found: the face when there were no errors, and every error.
struct FaceLoadReport {
  std::optional<core::FaceModel> face;  ///< set iff errors is empty
  std::vector<FaceError> errors;
  std::string manifest_path;    ///< the face.json that was read
  int transitions_checked = 0;  ///< ordered key pairs whose warp was checked for folds
  int fold_overs = 0;           ///< transitions that fold the mesh
};

/// Loads the face in `dir` (a folder holding face.json, or the path of a face.json). Keys come
/// out in viseme order (core::Viseme, CH first, CM 26th), then "blink" if present, so that key
/// index i of the first 26 is viseme i.
FaceLoadReport load_face_report(const std::string& dir, const FaceLoadOptions& options = {});

/// load_face_report with the manifest given as text (for tests and the fuzzer): `dir` is the
/// folder its image and LabelMe file names are relative to, and messages name the manifest
/// face.json.
FaceLoadReport load_face_report_from_text(std::string_view manifest_text, const std::string& dir,
                                          const FaceLoadOptions& options = {});

/// load_face_report as a Result: the face, or one Error whose message lists every problem, one
/// per line ("error: face.json: key AA: keys.AA.image: ...").
core::Result<core::FaceModel> load_face(const std::string& dir,
                                        const FaceLoadOptions& options = {});

/// The face used when none is given: $TALKFACE_FACE_DIR if set, else the build tree's generated
/// face (when running from a build), else the installed one (share/talkface/faces/default).
std::string default_face_dir();

}  // namespace talkface::platform::face
