#include "face_setup.hpp"

#include <algorithm>
#include <cmath>

#include "face/face_loader.hpp"

namespace talkface::app {

namespace {
std::uint16_t q15(float c) {
  return std::uint16_t(std::lround(std::clamp(c, 0.0f, 1.0f) * float(core::kQ15One)));
}
}  // namespace

core::FrameState PlayableFace::state(const core::TrackSample& s, float blink) const {
  const int a = key_of_viseme[std::size_t(s.a)], b = key_of_viseme[std::size_t(s.b)];
  if (blink > 0 && blink_key >= 0 && s.a == core::Viseme::CM &&
      (s.b == core::Viseme::CM || s.c == 0.f))
    return {std::uint16_t(a), std::uint16_t(blink_key), q15(blink)};
  return {std::uint16_t(a), std::uint16_t(b), q15(s.c)};
}

core::BlendState PlayableFace::blend(const core::VisemeBlend& s, float blink) const {
  core::BlendState out;
  bool rest = s.count > 0;
  for (int i = 0; i < s.count; ++i)
    rest = rest && (s.keys[i].viseme == core::Viseme::CM || (i > 0 && s.keys[i].weight == 0.f));
  const auto cm = std::uint16_t(key_of_viseme[std::size_t(core::Viseme::CM)]);
  if (blink > 0 && blink_key >= 0 && rest) {
    const std::uint16_t b = q15(blink);
    out.count = 2;
    out.keys[0] = {cm, std::uint16_t(core::kQ15One - b)};
    out.keys[1] = {std::uint16_t(blink_key), b};
    return out;
  }
  // The first key takes what the others leave, as FrameSampler::describe(FrameState) does.
  std::int32_t others = 0;
  out.count = s.count;
  for (int i = 1; i < s.count; ++i) {
    const std::uint16_t w = q15(s.keys[i].weight);
    out.keys[i] = {std::uint16_t(key_of_viseme[std::size_t(s.keys[i].viseme)]), w};
    others += w;
  }
  if (s.count > 0)
    out.keys[0] = {std::uint16_t(key_of_viseme[std::size_t(s.keys[0].viseme)]),
                   std::uint16_t(std::max<std::int32_t>(0, core::kQ15One - others))};
  return out;
}

core::Result<PlayableFace> load_playable_face(const std::string& dir_in) {
  PlayableFace p;
  p.dir = dir_in.empty() ? platform::face::default_face_dir() : dir_in;
  platform::face::FaceLoadOptions lo;
  lo.check_fold_overs = false;  // the bank counts the folds of what is actually drawn
  auto face = platform::face::load_face(p.dir, lo);
  if (!face) return core::Error{"face " + p.dir + ":\n" + face.error().message};
  auto prepared = platform::render::prepare_face(std::move(face.value()));
  if (!prepared) return core::Error{"face " + p.dir + ": " + prepared.error().message};
  p.face = std::move(prepared.value());
  for (int v = 0; v < core::kVisemeCount; ++v) {
    p.key_of_viseme[std::size_t(v)] = platform::render::key_of(p.face.face, core::Viseme(v));
    if (p.key_of_viseme[std::size_t(v)] < 0)
      return core::Error{"face " + p.dir + " has no key " +
                         std::string(core::viseme_name(core::Viseme(v)))};
  }
  p.blink_key = p.face.face.find_key("blink");
  return p;
}

}  // namespace talkface::app
