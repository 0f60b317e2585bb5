#pragma once
// Shared by the tests that draw or measure the generated default face with the real lexicon:
// the face prepared once per binary (mesh, bank) and the lexicon of the build tree.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "face/face_loader.hpp"
#include "face_test_util.hpp"
#include "render/frame_source.hpp"
#include "talkface/core/text/coarticulation.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::test {

inline const platform::render::RenderFace& default_render_face() {
  static const platform::render::RenderFace f = [] {
    platform::face::FaceLoadOptions o;
    o.check_fold_overs = false;
    auto loaded = platform::face::load_face(default_face_dir().string(), o);
    if (!loaded) ADD_FAILURE() << loaded.error().message;
    auto prepared = platform::render::prepare_face(std::move(loaded).value());
    if (!prepared) ADD_FAILURE() << prepared.error().message;
    return std::move(prepared).value();
  }();
  return f;
}

// The sampler's blend of a track's weighted visemes on `face` (keys found by name, weights to
// Q15), with no blink: what render draws.
inline core::BlendState blend_state(const core::FaceModel& face, const core::VisemeBlend& b) {
  core::BlendState s;
  s.count = b.count;
  for (int i = 0; i < b.count; ++i)
    s.keys[std::size_t(i)] = {
        std::uint16_t(platform::render::key_of(face, b.keys[std::size_t(i)].viseme)),
        std::uint16_t(std::lround(b.keys[std::size_t(i)].weight * float(core::kQ15One)))};
  return s;
}

inline const core::Lexicon& build_lexicon() {
  static const core::Lexicon lex = [] {
    const std::string path = std::string(TALKFACE_BUILD_ASSETS_DIR) + "/lexicon.bin";
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
    auto r = core::Lexicon::from_bytes(std::move(bytes), path);
    if (!r) ADD_FAILURE() << r.error().message;
    return std::move(r).value();
  }();
  return lex;
}

}  // namespace talkface::test
