// face_to_frames FACE_DIR DATA_DIR TEXT OUT_DIR [FPS]: draws FACE_DIR's face saying TEXT, one
// PNG a frame (OUT_DIR/frame-0000.png, ...), with talkface::core alone: text to track, the face
// to a displacement bank (the RBF warps of every key pair, precomputed once), then per frame
// the track sampled at t = i / FPS, the sampler's integer frame description, and the CPU
// reference renderer. FACE_DIR is a face folder (face.json and its key images, as
// docs/face-format.md describes; an installed talkface has one in
// <prefix>/share/talkface/faces/default); DATA_DIR holds lexicon.bin and lts.bin.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "png_files.hpp"
#include "talkface/core/text/letter_to_sound.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/timing_model.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/viseme.hpp"
#include "talkface/core/warp/cpu_renderer.hpp"
#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace tc = talkface::core;

namespace {

int fail(const std::string& why) {
  std::fprintf(stderr, "face_to_frames: %s\n", why.c_str());
  return 1;
}

std::optional<std::vector<std::uint8_t>> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// face.json's keys (image + 17 named points) and grid into a FaceModel. A short reader for the
// example: talkface's own loader (platform/face) also checks every field and lists each problem.
bool read_face(const std::string& dir, tc::FaceModel& face, std::string& error) {
  std::ifstream in(dir + "/face.json");
  const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.contains("keys")) {
    error = dir + "/face.json: not a face manifest";
    return false;
  }
  face.name = j.value("name", "face");
  if (const auto g = j.find("grid"); g != j.end()) {
    face.grid.face_cols = g->value("face_cols", face.grid.face_cols);
    face.grid.face_rows = g->value("face_rows", face.grid.face_rows);
    face.grid.mouth_cols = g->value("mouth_cols", face.grid.mouth_cols);
    face.grid.mouth_rows = g->value("mouth_rows", face.grid.mouth_rows);
    face.grid.mouth_margin = g->value("mouth_margin", face.grid.mouth_margin);
  }
  for (const auto& [name, key] : j["keys"].items()) {
    tc::FaceKey k;
    k.name = name;
    if (!read_png(dir + "/" + key.value("image", ""), k.image, error)) return false;
    for (const auto& [label, xy] : key["points"].items()) {
      const auto p = tc::parse_feature_point(label);
      if (!p || !xy.is_array() || xy.size() != 2) {
        error = dir + "/face.json: key " + name + ": bad point '" + label + "'";
        return false;
      }
      k.points[std::size_t(*p)] = {xy[0].get<float>(), xy[1].get<float>()};
    }
    face.keys.push_back(std::move(k));
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || argc > 6) {
    std::fprintf(stderr, "usage: face_to_frames FACE_DIR DATA_DIR TEXT OUT_DIR [FPS]\n");
    return 2;
  }
  const std::string face_dir = argv[1], data_dir = argv[2], out_dir = argv[4];
  const int fps = argc == 6 ? std::atoi(argv[5]) : 25;
  if (fps <= 0 || fps > 240) return fail("FPS must be 1 to 240");

  // Text to track. The byte vectors outlive the views into them.
  const auto lex_bytes = read_file(data_dir + "/lexicon.bin");
  const auto lts_bytes = read_file(data_dir + "/lts.bin");
  if (!lex_bytes || !lts_bytes) return fail(data_dir + ": cannot read lexicon.bin and lts.bin");
  auto lexicon = tc::Lexicon::view(*lex_bytes, "lexicon.bin");
  if (!lexicon) return fail(lexicon.error().message);
  auto lts = tc::LetterToSound::view(*lts_bytes, "lts.bin");
  if (!lts) return fail(lts.error().message);
  const auto utterance =
      tc::phonemize(tc::normalize_text(argv[3]), lexicon.value(), &lts.value());
  const tc::Track track(tc::time_utterance(utterance));

  // The face: the mesh, then every key pair's RBF warp, quantised into the bank (once).
  tc::FaceModel face;
  std::string error;
  if (!read_face(face_dir, face, error)) return fail(error);
  auto mesh = tc::build_face_mesh(face);
  if (!mesh) return fail(mesh.error().message);
  auto bank = tc::DisplacementBank::build(face, mesh.value(), tc::WarpSettings{});
  if (!bank) return fail(bank.error().message);
  std::array<int, tc::kVisemeCount> key_of{};
  for (int v = 0; v < tc::kVisemeCount; ++v) {
    key_of[std::size_t(v)] = face.find_key(tc::viseme_name(tc::Viseme(v)));
    if (key_of[std::size_t(v)] < 0)
      return fail(face_dir + ": no key " + std::string(tc::viseme_name(tc::Viseme(v))));
  }

  // Per frame: integers from here on, no allocation in sample() or render().
  const tc::FrameSampler sampler(bank.value());
  tc::CpuRenderer renderer(face.width(), face.height());
  tc::FrameDescription desc;
  tc::FrameGeometry geometry(bank.value().node_count());
  tc::ImageRgba8 frame(face.width(), face.height());
  const int frames = int(std::ceil(track.duration() * fps)) + 1;
  for (int i = 0; i < frames; ++i) {
    const tc::TrackSample s = track.sample(double(i) / fps);
    const tc::FrameState state{
        std::uint16_t(key_of[std::size_t(s.a)]), std::uint16_t(key_of[std::size_t(s.b)]),
        std::uint16_t(std::lround(double(s.c) * tc::kQ15One))};
    if (!sampler.sample(state, desc, geometry) ||
        !renderer.render(face, mesh.value(), bank.value().rest(), desc, geometry, frame))
      return fail("frame " + std::to_string(i) + " could not be drawn");
    char name[32];
    std::snprintf(name, sizeof name, "/frame-%04d.png", i);
    if (!write_png(out_dir + name, frame, error)) return fail(error);
  }
  std::printf("face_to_frames: %d frames of %dx%d at %d fps (%.2f s) in %s\n", frames,
              face.width(), face.height(), fps, track.duration(), out_dir.c_str());
  return 0;
}
