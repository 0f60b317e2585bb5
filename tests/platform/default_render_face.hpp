#pragma once
// Shared by the tests that draw or measure the generated default face with the real lexicon:
// the face prepared once per binary (mesh, bank) and the lexicon of the build tree.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "face/face_loader.hpp"
#include "face_test_util.hpp"
#include "render/frame_source.hpp"
#include "talkface/core/text/lexicon.hpp"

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
