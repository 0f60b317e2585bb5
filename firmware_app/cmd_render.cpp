// talkface render --text TEXT --out FILE.y4m|FILE.mp4|FILE.mkv [--size WxH] [--fps N] [--face DIR]
//                 [--contact-sheet FILE.png] [--png-dir DIR] [--renderer gles2|cpu] [--fit
//                 fit|fill] [--points FILE.tsv]
//
// Renders an utterance headless at a fixed frame rate. Frame i shows time i / fps (never a
// clock), the frame count is ceil(duration * fps), and both renderers are integer- or
// GL-deterministic, so the same text, face, size and fps give byte-identical files.
// An .mp4 or .mkv --out is encoded with the voice inside (video_output.hpp), where the build has
// the encoder.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "face_setup.hpp"
#include "frame_size.hpp"
#include "io/output_check.hpp"
#include "io/output_file.hpp"
#include "io/stop_signal_guard.hpp"
#include "render/frame_points.hpp"
#include "render/frame_source.hpp"
#include "sheet_label.hpp"
#include "speech/wav_writer.hpp"
#include "talkface/core/text/head_motion.hpp"
#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/frame_sampler.hpp"
#include "text_input.hpp"
#include "video/contact_sheet.hpp"
#include "video/png_writer.hpp"
#include "video/text_painter.hpp"
#include "video/video_container.hpp"
#include "video_output.hpp"

namespace talkface::app {
namespace {

struct RenderArgs {
  std::string out;
  std::string size = "1280x720";
  int fps = 30;
  int crf = 18;  // H.264 quality of .mp4/.mkv (media_encoder.hpp)
  std::string face_dir;
  std::string contact_sheet;
  std::string png_dir;
  std::string points;  // every frame's true feature points (TSV, frame_points.hpp)
  std::string renderer = "gles2";
  std::string fit = "fit";
  std::string passes = "auto";
  int sheet_tiles = 24;
  std::string coarticulation = "on";
  float motion = 0.3f;     // head motion and breathing, 0..1 (docs/motion.md)
  std::uint32_t seed = 1;  // of the head motion: fixed, so a render is reproducible
};

/// Frames of a track of `duration` seconds at `fps`: ceil(duration * fps), at least 1. The
/// small tolerance keeps a duration of exactly k / fps (up to rounding) at k frames.
int frame_count(double duration, int fps) {
  const double n = std::ceil(duration * fps - 1e-9);
  return std::max(1, static_cast<int>(n));
}

/// The voice's file beside a Y4M video: F.y4m → F.wav; none for another --out (/dev/null, a
/// pipe) or without a voice (docs/speech.md).
std::string wav_beside(const RenderArgs& a, const TextInput& in) {
  const std::string ext = ".y4m";
  if (in.speech.engine == SpeechEngine::None || a.out.size() <= ext.size() ||
      a.out.compare(a.out.size() - ext.size(), ext.size(), ext) != 0)
    return "";
  return a.out.substr(0, a.out.size() - ext.size()) + ".wav";
}

/// Checks --out, the WAV beside it, --contact-sheet, --points and --png-dir (docs/cli.md: exit 5
/// for an output error).
int check_outputs(const RenderArgs& a, const std::string& wav) {
  const std::pair<const char*, const std::string*> files[] = {{"--out", &a.out},
                                                              {"the voice", &wav},
                                                              {"--contact-sheet", &a.contact_sheet},
                                                              {"--points", &a.points}};
  for (const auto& [option, path] : files) {
    if (path->empty()) continue;
    if (auto st = platform::check_output_file(*path); !st) {
      std::fprintf(stderr, "talkface render: %s %s\n", option, st.error().message.c_str());
      return kExitOutput;
    }
  }
  if (!a.png_dir.empty())
    if (auto st = platform::check_output_folder(a.png_dir); !st) {
      std::fprintf(stderr, "talkface render: --png-dir %s\n", st.error().message.c_str());
      return kExitOutput;
    }
  return kExitOk;
}

}  // namespace

int cmd_render(int argc, char** argv) {
  CLI::App app{"Render TEXT spoken by a face to a video (Y4M, or MP4/MKV with the voice), headless",
               "talkface render"};
  TextInput in;
  in.add_to(app, /*positional=*/false);
  RenderArgs a;
  app.add_option("--out", a.out,
                 "Output video: F.y4m (YUV4MPEG2, the voice beside it as F.wav), or F.mp4 / F.mkv "
                 "(H.264 + AAC, the voice inside; builds with the encoder)")
      ->required();
  app.add_option("--size", a.size, "Output size WxH")->capture_default_str();
  app.add_option("--fps", a.fps, "Frames per second")
      ->check(CLI::Range(1, 240))
      ->capture_default_str();
  app.add_option("--crf", a.crf,
                 "H.264 quality of .mp4/.mkv: 0 lossless to 51 smallest (18: visually lossless)")
      ->check(CLI::Range(0, 51))
      ->capture_default_str();
  app.add_option("--face", a.face_dir, "Face folder (default: the generated default face)");
  app.add_option("--contact-sheet", a.contact_sheet,
                 "Also write a PNG of sampled frames labelled with time and viseme");
  app.add_option("--sheet-tiles", a.sheet_tiles, "Frames on the contact sheet")
      ->check(CLI::Range(1, 400))
      ->capture_default_str();
  app.add_option("--png-dir", a.png_dir, "Also write every frame as DIR/frame_00000.png ...");
  app.add_option("--points", a.points,
                 "Also write every frame's true feature-point positions, output pixels (TSV)");
  app.add_option("--renderer", a.renderer,
                 "gles2 (headless EGL) or cpu (reference renderer, no EGL)")
      ->check(CLI::IsMember({"gles2", "cpu"}))
      ->capture_default_str();
  app.add_option("--fit", a.fit, "fit: whole face visible; fill: target covered, face cropped")
      ->check(CLI::IsMember({"fit", "fill"}))
      ->capture_default_str();
  app.add_option("--coarticulation", a.coarticulation,
                 "on: dominance functions over up to 4 keys; off: the paper's pairwise blend")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--passes", a.passes,
                 "gles2: auto (one pass where the keys are within the measured bound) or exact "
                 "(one pass per key, always)")
      ->check(CLI::IsMember({"auto", "exact"}))
      ->capture_default_str();
  app.add_option("--motion", a.motion,
                 "Head motion and breathing, 0 (only lips and blinks) to 1 (lively)")
      ->check(CLI::Range(0.0f, 1.0f))
      ->capture_default_str();
  app.add_option("--seed", a.seed, "Seed of the head motion (the same seed, the same motion)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  const auto size = parse_size(a.size);
  if (!size) {
    std::fprintf(stderr, "talkface render: %s\n", size.error().message.c_str());
    return kExitUsage;
  }
  // The container by --out's extension: an encoded one needs the encoder in this build and an
  // even size (docs/cli.md).
  const auto container = platform::video::choose_container(a.out, encoder_built());
  if (!container) {
    std::fprintf(stderr, "talkface render: --out %s\n", container.error().message.c_str());
    return kExitOutput;
  }
  if (auto st = platform::video::check_container_size(container.value(), size.value().width,
                                                      size.value().height);
      !st) {
    std::fprintf(stderr, "talkface render: %s\n", st.error().message.c_str());
    return kExitUsage;
  }
  platform::render::SourceOptions so;
  so.width = size.value().width;
  so.height = size.value().height;
  so.fit = a.fit == "fill" ? platform::render::FitMode::Fill : platform::render::FitMode::Fit;
  so.passes = *platform::gl::parse_pass_mode(a.passes);

  // Every output can be made before the slow start (speech data, face, EGL), so that a typo in
  // a path costs nothing and leaves nothing behind.
  const std::string wav = wav_beside(a, in);
  if (const int c = check_outputs(a, wav); c != kExitOk) return c;

  int code = kExitOk;
  const auto spoken = in.speak("talkface render", code);
  if (!spoken) return code;
  const core::Track& track = spoken->track;

  auto playable = load_playable_face(a.face_dir);
  if (!playable) {
    std::fprintf(stderr, "talkface render: %s\n", playable.error().message.c_str());
    return kExitData;
  }
  const PlayableFace& face = playable.value();
  const platform::render::RenderFace& rf = face.face;

  auto source = a.renderer == "cpu" ? platform::render::make_cpu_source(rf, so)
                                    : platform::render::make_gl_source(rf, so);
  if (!source) {
    std::fprintf(stderr, "talkface render: %s\n", source.error().message.c_str());
    return a.renderer == "cpu" ? kExitFailure : kExitDisplay;
  }
  platform::render::FrameSource& src = *source.value();

  const int frames = frame_count(track.duration(), a.fps);
  std::fprintf(stderr,
               "render: face %s (%zu keys, %dx%d, %s), %s\nrender: %dx%d at %d fps, %.3f s, "
               "%d frames -> %s\n",
               face.dir.c_str(), rf.face.keys.size(), rf.face.width(), rf.face.height(),
               core::fold_over_count(rf.bank.folds()).c_str(), src.description().c_str(), so.width,
               so.height, a.fps, track.duration(), frames, a.out.c_str());

  auto video =
      open_video_output(container.value(), a.out, so.width, so.height, a.fps, spoken->audio, a.crf);
  if (!video) {
    std::fprintf(stderr, "talkface render: %s\n", video.error().message.c_str());
    return kExitOutput;
  }
  if (!a.png_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.png_dir, ec);
    if (ec) {
      std::fprintf(stderr, "talkface render: %s: cannot create folder: %s\n", a.png_dir.c_str(),
                   ec.message().c_str());
      return kExitOutput;
    }
  }
  std::optional<platform::render::FramePoints> points;
  std::string points_tsv;
  if (!a.points.empty()) {
    auto fp = platform::render::FramePoints::create(rf, so);
    if (!fp) {
      std::fprintf(stderr, "talkface render: %s\n", fp.error().message.c_str());
      return kExitData;
    }
    points.emplace(std::move(fp.value()));
    points_tsv = platform::render::points_tsv_header();
  }
  std::optional<platform::video::TextPainter> painter;
  std::unique_ptr<platform::video::ContactSheet> sheet;
  std::vector<int> sheet_frames;
  if (!a.contact_sheet.empty()) {
    auto p = platform::video::TextPainter::open(platform::video::default_font_path(), 13);
    if (!p) {
      std::fprintf(stderr, "talkface render: %s\n", p.error().message.c_str());
      return kExitData;
    }
    painter.emplace(std::move(p.value()));
    const int tiles = std::min(a.sheet_tiles, frames);
    sheet = std::make_unique<platform::video::ContactSheet>(
        *painter, tiles <= 12 ? std::min(tiles, 4) : 6, 200);
    // Evenly spaced frames, the first and the last included.
    for (int i = 0; i < tiles; ++i)
      sheet_frames.push_back(
          tiles == 1 ? 0 : int((std::int64_t(i) * (frames - 1) + (tiles - 1) / 2) / (tiles - 1)));
  }

  // Ctrl+C or SIGTERM ends the loop between frames, so that an encoded output's temporary file
  // is removed rather than left beside it.
  platform::StopSignalGuard stop_guard;
  const bool progress = isatty(STDERR_FILENO) != 0;
  core::ImageRgba8 frame;
  core::FrameSampler sampler(rf.bank);
  core::FrameDescription desc;
  const core::Coarticulation coarticulation = *core::parse_coarticulation(a.coarticulation);
  core::HeadMotion motion({a.motion, a.seed, rf.mesh.head_height});
  motion.speak(track, 0.0);
  std::size_t next_tile = 0;
  for (int i = 0; i < frames; ++i) {
    if (platform::StopSignalGuard::stop_requested()) {
      std::fprintf(stderr, "%stalkface render: interrupted at frame %d of %d\n",
                   progress ? "\n" : "", i, frames);
      return kExitFailure;
    }
    const double t = double(i) / double(a.fps);
    const core::VisemeBlend s = track.sample(t, coarticulation);
    const core::BlendState bs = face.blend(s, /*blink=*/0.0f);  // render has no blinks
    if (!sampler.describe(bs, desc)) {
      std::fprintf(stderr, "%stalkface render: frame %d: the sampler refused %s\n",
                   progress ? "\n" : "", i, sheet_label(t, s, core::Coarticulation::On).c_str());
      return kExitFailure;
    }
    desc.head = core::head_transform(motion.pose(t), rf.mesh.head_pivot);
    if (core::FeaturePoints p; points && points->compute(desc, p))  // desc comes from rf's bank
      platform::render::append_points_tsv_row(points_tsv, i, t, p);
    if (auto st = src.render(desc, frame); !st) {
      std::fprintf(stderr, "%stalkface render: frame %d: %s\n", progress ? "\n" : "", i,
                   st.error().message.c_str());
      return a.renderer == "cpu" ? kExitFailure : kExitDisplay;
    }
    if (auto st = video.value()->write_frame(frame); !st) {
      std::fprintf(stderr, "%stalkface render: %s\n", progress ? "\n" : "",
                   st.error().message.c_str());
      return kExitOutput;
    }
    if (!a.png_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", i);
      if (auto st =
              platform::video::write_png((std::filesystem::path(a.png_dir) / name).string(), frame);
          !st) {
        std::fprintf(stderr, "%stalkface render: %s\n", progress ? "\n" : "",
                     st.error().message.c_str());
        return kExitOutput;
      }
    }
    while (sheet && next_tile < sheet_frames.size() && sheet_frames[next_tile] == i) {
      (void)sheet->add(frame,
                       sheet_label(t, s, coarticulation));  // every frame has the source's size
      ++next_tile;
    }
    if (progress && (i % 5 == 0 || i + 1 == frames))
      std::fprintf(stderr, "\rrender: frame %d/%d (%d%%)", i + 1, frames, (i + 1) * 100 / frames);
  }
  if (progress) std::fputc('\n', stderr);
  if (auto st = video.value()->finish(); !st) {
    std::fprintf(stderr, "talkface render: %s\n", st.error().message.c_str());
    return kExitOutput;
  }
  if (sheet) {
    auto img = sheet->compose();
    if (!img) {
      std::fprintf(stderr, "talkface render: %s\n", img.error().message.c_str());
      return kExitOutput;
    }
    if (auto st = platform::video::write_png(a.contact_sheet, img.value()); !st) {
      std::fprintf(stderr, "talkface render: %s\n", st.error().message.c_str());
      return kExitOutput;
    }
  }
  if (points)
    if (auto st = platform::write_output_file(a.points, points_tsv); !st) {
      std::fprintf(stderr, "talkface render: --points %s\n", st.error().message.c_str());
      return kExitOutput;
    }
  if (!wav.empty()) {
    if (auto st = platform::speech::write_wav(wav, spoken->audio); !st) {
      std::fprintf(stderr, "talkface render: %s\n", st.error().message.c_str());
      return kExitOutput;
    }
  }
  const bool voice_inside =
      platform::video::needs_encoder(container.value()) && !spoken->audio.samples.empty();
  std::fprintf(stderr, "render: wrote %d frames to %s%s%s%s%s%s\n", frames, a.out.c_str(),
               voice_inside ? " with the voice" : "", wav.empty() ? "" : ", the voice to ",
               wav.c_str(), sheet ? ", contact sheet " : "", sheet ? a.contact_sheet.c_str() : "");
  return kExitOk;
}

}  // namespace talkface::app
