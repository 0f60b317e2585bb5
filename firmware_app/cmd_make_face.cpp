// talkface make-face VIDEO --label POINTS.json [--label-time S] [--text TEXT | --script FILE]
// --out DIR [--crop X,Y,W,H] [--contact-sheet FILE.png], and make-face VIDEO --still S --out
// FILE.png (docs/make-face.md). The work is make_face_job.cpp, in builds that have make-face's
// parts; without them this says what to install.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <string>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "make_face_job.hpp"

namespace talkface::app {

int cmd_make_face(int argc, char** argv) {
  CLI::App app{"Make a face folder from one video of a speaker reading a known script",
               "talkface make-face"};
  MakeFaceRequest rq;
  std::optional<double> still;
  app.add_option("VIDEO", rq.video,
                 "The recording: any file FFmpeg reads (MP4, MKV, WebM), with its sound")
      ->required();
  app.add_option("--label", rq.label,
                 "LabelMe file with the 17 points of the frame at --label-time");
  app.add_option(
         "--label-time", rq.label_time,
         "Time of the labelled frame, seconds (default 0: the speaker at rest, mouth closed)")
      ->check(CLI::NonNegativeNumber);
  auto* text = app.add_option("--text", rq.text, "The words the speaker reads");
  app.add_option("--script", rq.script,
                 "File of the words the speaker reads (default: talkface's script)")
      ->excludes(text);
  app.add_option("--out", rq.out, "The face folder to make (new or empty); with --still, the PNG")
      ->required();
  app.add_option("--crop", rq.crop,
                 "X,Y,W,H: the part of the frame the keys show (default: a 16:9 box around the "
                 "tracked points)");
  app.add_option("--contact-sheet", rq.contact_sheet, "Write a PNG of every key with its points");
  app.add_option("--still", still,
                 "Write the frame shown at this time (seconds) to --out, for labelling")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--data-dir", rq.data_dir,
                 "Folder with lexicon.bin, lts.bin and the script (default: build tree or "
                 "/usr/share/talkface)");
  try {
    app.parse(argc, argv);
    if (!still && rq.label.empty()) throw CLI::RequiredError("--label (or --still S)");
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
#if TALKFACE_HAS_MAKE_FACE
  if (still) return run_make_face_still(rq.video, *still, rq.out);
  return run_make_face(rq);
#else
  std::fprintf(stderr,
               "make-face: this talkface was built without make-face. It needs FFmpeg's "
               "libraries, aubio and OpenCV's video module: apt-get install libavformat-dev "
               "libavcodec-dev libswscale-dev libswresample-dev libaubio-dev "
               "libopencv-video-dev, then configure with -DTALKFACE_MAKE_FACE=on "
               "(docs/make-face.md)\n");
  return kExitFailure;
#endif
}

}  // namespace talkface::app
