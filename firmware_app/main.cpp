// talkface: one binary, git-style subcommands. main() only dispatches; each subcommand parses
// its own arguments and returns an exit code (exit_codes.hpp).
#include <cstdio>
#include <cstring>
#include <string_view>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "commands.hpp"
#include "exit_codes.hpp"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Command kCommands[] = {
    {"phonemes", talkface::app::cmd_phonemes, "print the phonemes of each word of a text"},
    {"track", talkface::app::cmd_track, "print the timed viseme track of a text (JSON or TSV)"},
    {"render", talkface::app::cmd_render, "render a face saying a text to a Y4M video (headless)"},
    {"run", talkface::app::cmd_run, "run the kiosk: full screen on KMS, or headless with a script"},
    {"check-face", talkface::app::cmd_check_face, "check a face folder and draw its contact sheet"},
    {"make-face", talkface::app::cmd_make_face,
     "make a face folder from a video of a speaker reading a script"},
    {"say", talkface::app::cmd_say, "say a text through a running kiosk's control socket"},
    {"stop", talkface::app::cmd_stop, "stop what a running kiosk is saying"},
    {"events", talkface::app::cmd_events, "print a running kiosk's events as JSON lines"},
};

void usage(std::FILE* to) {
  std::fprintf(
      to,
      "usage: talkface <command> [options]   (talkface <command> --help for more)\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(to, "  %-12s %s\n", c.name, c.summary);
  std::fprintf(
      to,
      "\nexit codes: 0 ok, 1 failure, 2 usage, 3 data missing or corrupt, 4 display,\n"
      "            5 output not written, 6 face has errors, 7 control socket unreachable\n");
}

}  // namespace

// glibc raises its mmap threshold each time a large mmap'ed block is freed (up to 32 MiB), after
// which such blocks come from the brk heap instead; the renderer's per-frame blocks of varying
// size then fragment it and resident memory creeps up for ever (soak: +9 MB over 100,000 GLES2
// frames with constant bytes in use, flat with the threshold pinned). Setting the threshold
// fixes it at 128 KiB and turns the dynamic rule off, which a process meant to run for months
// wants: large blocks go back to the kernel when freed.
static void pin_malloc_policy() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
}

int main(int argc, char** argv) {
  pin_malloc_policy();
  if (argc < 2) {
    usage(stderr);
    return talkface::app::kExitUsage;
  }
  const std::string_view cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(stdout);
    return talkface::app::kExitOk;
  }
  if (cmd == "--version") {
    std::printf("talkface %s\n", TALKFACE_VERSION);
    return talkface::app::kExitOk;
  }
  for (const auto& c : kCommands)
    if (cmd == c.name) return c.run(argc - 1, argv + 1);
  std::fprintf(stderr, "talkface: '%s' is not a command\n\n", argv[1]);
  usage(stderr);
  return talkface::app::kExitUsage;
}
