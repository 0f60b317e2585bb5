#pragma once
/// \file make_face_job.hpp
/// `talkface make-face`'s work, built only where make-face's parts are (TALKFACE_MAKE_FACE:
/// FFmpeg's libraries, aubio, OpenCV's video module; docs/make-face.md): a recording of a
/// speaker reading a known script becomes a face folder. cmd_make_face.cpp parses the command
/// line and calls these.

#include <optional>
#include <string>

namespace talkface::app {

struct MakeFaceRequest {
  std::string video;
  std::string label;                  ///< LabelMe file of the frame at label_time
  double label_time = 0;              ///< seconds
  std::optional<std::string> text;    ///< --text
  std::optional<std::string> script;  ///< --script FILE
  std::string out;                    ///< the face folder to make
  std::string crop;                   ///< "X,Y,W,H", empty: around the tracked points
  std::string contact_sheet;          ///< PNG of the keys, empty: none
  std::string data_dir;               ///< --data-dir
};

/// Makes the face; prints progress on a terminal, then check-face's report. Returns the exit
/// code: 0, 2 usage, 3 an input that cannot be used (video, label, script), 5 output, 6 the face
/// was written but fails check-face.
int run_make_face(const MakeFaceRequest& request);

/// `make-face VIDEO --still S --out FILE.png`: the frame shown at S, for labelling.
int run_make_face_still(const std::string& video, double time_s, const std::string& out);

}  // namespace talkface::app
