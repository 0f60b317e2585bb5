// motion_bench: the per-frame cost of what the frame loop asks of the core for one frame
// with head motion (docs/motion.md): the track's co-articulated sample, the sampler's frame
// description, the head pose and its transform. The bound: within 2 µs a frame.
// On the synthetic 27-key face (the sampler's cost depends on the key count, not the images)
// and a timed utterance of 60 phonemes made by hand (no lexicon needed).
#include <benchmark/benchmark.h>

#include "talkface/core/text/head_motion.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/frame_sampler.hpp"
#include "talkface/core/warp/head_transform.hpp"
#include "test_face.hpp"

namespace talkface {
namespace {

struct Setup {
  core::FaceModel face = test::make_test_face(512, test::many_shapes(27), false);
  core::FaceMesh mesh = core::build_face_mesh(face).value();
  core::DisplacementBank bank = core::DisplacementBank::build(face, mesh, {}).value();
  core::Track track;
  Setup() {
    core::TimedUtterance u;
    const core::Phoneme cycle[] = {core::Phoneme::HH, core::Phoneme::EH, core::Phoneme::L,
                                   core::Phoneme::OW, core::Phoneme::B,  core::Phoneme::AA,
                                   core::Phoneme::M,  core::Phoneme::IY, core::Phoneme::S,
                                   core::Phoneme::UW};
    double t = 0.1;
    for (int i = 0; i < 60; ++i) {
      const double len = i % 4 == 1 ? 0.16 : 0.08;
      u.segments.push_back({core::TimedSegment::Kind::Phoneme, cycle[i % 10], i / 3, t, t + len});
      t += len;
    }
    u.duration = t + 0.2;
    track = core::Track(u);
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void BM_SamplerPlusMotion(benchmark::State& state) {
  const Setup& s = setup();
  core::FrameSampler sampler(s.bank);
  core::HeadMotion motion({float(state.range(0)) / 10.0f, 1, s.mesh.head_height});
  motion.speak(s.track, 0.0);
  core::FrameDescription d;
  std::int64_t frame = 0;
  for (auto _ : state) {
    const double t = double(frame++ % 600) / 60.0;
    const core::VisemeBlend v = s.track.sample(t, core::Coarticulation::On);
    core::BlendState b;
    b.count = v.count;
    for (int i = 0; i < v.count; ++i)
      b.keys[std::size_t(i)] = {std::uint16_t(int(v.keys[std::size_t(i)].viseme) % 27),
                                std::uint16_t(v.keys[std::size_t(i)].weight * 32767.0f)};
    sampler.describe(b, d);
    d.head = core::head_transform(motion.pose(t), s.mesh.head_pivot);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_SamplerPlusMotion)->Arg(0)->Arg(3)->Arg(10);

void BM_MotionPoseOnly(benchmark::State& state) {
  const Setup& s = setup();
  core::HeadMotion motion({1.0f, 1, s.mesh.head_height});
  motion.speak(s.track, 0.0);
  std::int64_t frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(motion.pose(double(frame++ % 600) / 60.0));
}
BENCHMARK(BM_MotionPoseOnly);

}  // namespace
}  // namespace talkface

BENCHMARK_MAIN();
