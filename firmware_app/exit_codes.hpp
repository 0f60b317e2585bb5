#pragma once
/// \file exit_codes.hpp
/// The exit codes of every `talkface` subcommand (docs/cli.md lists them). Only firmware_app
/// turns failures into exit codes.

namespace talkface::app {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,  ///< anything not named below
  kExitUsage = 2,    ///< bad command line
  kExitData = 3,     ///< lexicon, letter-to-sound model or face missing or corrupt
  kExitDisplay = 4,  ///< no display / no EGL / GL failure
  kExitOutput = 5,   ///< an output file could not be written
  kExitBadFace = 6,  ///< check-face found errors in the face
  kExitControl = 7,  ///< say/stop/events: the control socket cannot be reached (or closed)
};

}  // namespace talkface::app
