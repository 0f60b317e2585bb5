#pragma once
/// \file commands.hpp
/// The subcommands of `talkface`. Each takes the arguments after its own name (argv[0] is the
/// subcommand's name) and returns an exit code from exit_codes.hpp.

namespace talkface::app {

int cmd_phonemes(int argc, char** argv);
int cmd_track(int argc, char** argv);
/// render --text TEXT --out FILE.y4m [...] (cmd_render.cpp): headless video of a face saying TEXT.
int cmd_render(int argc, char** argv);
/// check-face DIR [--contact-sheet FILE.png] [--points] (cmd_check_face.cpp).
int cmd_check_face(int argc, char** argv);
/// make-face VIDEO --label POINTS.json --out DIR [...] (cmd_make_face.cpp): a face from a video.
int cmd_make_face(int argc, char** argv);
/// run [--display kms|headless] [...] (cmd_run.cpp): the kiosk.
int cmd_run(int argc, char** argv);
/// say | stop | events [--control PATH] (cmd_control_client.cpp): the control socket's client.
int cmd_say(int argc, char** argv);
int cmd_stop(int argc, char** argv);
int cmd_events(int argc, char** argv);

}  // namespace talkface::app
