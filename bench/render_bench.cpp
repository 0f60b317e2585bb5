// render_bench: frames per second of the GLES2 renderer on this machine's EGL (llvmpipe here),
// held against a bare full-screen blend of two textures, and of the CPU renderer.
// Prints its figures; every GL frame ends with glFinish, so a frame is a whole frame's work.
//
//   render_bench [--seconds S] [--text TEXT] [--breakdown]
//
// (a) bare blend: one full-screen quad, two textures of the face's size, mix() - the fill-rate
//                 ceiling the ratios are taken against; (a4) the same with four textures, the
//                 ceiling of a 4-key frame. Also with 512x512 textures (the bench's old rows).
// --breakdown:    the bare blends again with one part of a talkface frame added at a time
//                 (clear, the face mesh, a texture coordinate per texture): where the one-pass
//                 draw's cost over the bare blend comes from.
// (b) talkface:   the frames of a sentence (track sampled at 30 fps, cycled), pairwise: the
//                 passes of the paper's equation (--passes exact), static GL_SHORT maps and
//                 streamed, and --passes auto (one pass where the keys are within the bound).
// (b4)            the sentence's co-articulated frames of 4 keys, exact and auto.
// "one pass forced": every frame in one pass whatever its spread (not a mode of the app): the
// cost of the one-pass draw itself, against (a) and (a4).
// CPU time outside GL: track.sample + FrameSampler::describe (+ positions when streamed),
// per frame, measured on the thread's CPU clock around exactly that code.
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "bare_blend.hpp"
#include "face/face_loader.hpp"
#include "gl/headless_context.hpp"
#include "gl/offscreen_target.hpp"
#include "render/frame_source.hpp"
#include "speech_pipeline.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/warp/cpu_renderer.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace core = talkface::core;
namespace gl = talkface::platform::gl;
namespace render = talkface::platform::render;

double cpu_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
double thread_cpu_seconds() { return cpu_seconds(CLOCK_THREAD_CPUTIME_ID); }
// CPU time of the whole process, llvmpipe's rasteriser threads included: the work of a frame,
// which other loads on a shared machine change much less than they change its wall time.
double process_cpu_seconds() { return cpu_seconds(CLOCK_PROCESS_CPUTIME_ID); }

struct Figure {
  double fps = 0;
  int frames = 0;
};

// Runs draw(i) until `seconds` have passed (at least 10 frames), after 3 warm-up frames that
// leave out shader compilation and first-use texture layout work.
template <class Draw>
Figure measure(double seconds, bool finish, Draw&& draw) {
  for (int i = 0; i < 3; ++i) {
    draw(i);
    if (finish) glFinish();
  }
  const auto start = Clock::now();
  int n = 0;
  double elapsed = 0;
  while (n < 10 || elapsed < seconds) {
    draw(n);
    if (finish) glFinish();
    ++n;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return {n / elapsed, n};
}

int fail(const std::string& what) {
  std::fprintf(stderr, "render_bench: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 2.0;
  bool breakdown = false;
  std::string text = "The quick brown fox jumps over the lazy dog, and then it rests.";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--breakdown") == 0)
      breakdown = true;
    else if (i + 1 < argc && std::strcmp(argv[i], "--seconds") == 0)
      seconds = std::atof(argv[++i]);
    else if (i + 1 < argc && std::strcmp(argv[i], "--text") == 0)
      text = argv[++i];
  }

  auto pipeline = talkface::app::SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR);
  if (!pipeline) return fail(pipeline.error().message);
  const auto spoken = pipeline.value().speak(text, core::NormalizeOptions{}, core::TimingOptions{});
  const core::Track& track = spoken.track;
  talkface::platform::face::FaceLoadOptions lo;
  lo.check_fold_overs = false;
  auto face = talkface::platform::face::load_face(
      std::string(TALKFACE_BUILD_ASSETS_DIR) + "/faces/default", lo);
  if (!face) return fail(face.error().message);
  auto prepared = render::prepare_face(std::move(face.value()));
  if (!prepared) return fail(prepared.error().message);
  const render::RenderFace& rf = prepared.value();

  // The sentence's frame states at 30 fps; the benchmark cycles through them.
  std::vector<core::FrameState> states;
  const int n_states = std::max(1, int(std::ceil(track.duration() * 30.0)));
  for (int i = 0; i < n_states; ++i) {
    const core::TrackSample s = track.sample(double(i) / 30.0);
    states.push_back({std::uint16_t(render::key_of(rf.face, s.a)),
                      std::uint16_t(render::key_of(rf.face, s.b)),
                      std::uint16_t(std::lround(s.c * 32768.0f))});
  }
  // Its co-articulated frames of 4 keys (the dominance model, docs/timing.md).
  std::vector<core::BlendState> blends4;
  for (int i = 0; i < n_states; ++i) {
    const core::VisemeBlend vb = track.sample(double(i) / 30.0, core::Coarticulation::On);
    if (vb.count != 4) continue;
    core::BlendState bs;
    bs.count = 4;
    for (std::size_t j = 0; j < 4; ++j)
      bs.keys[j] = {std::uint16_t(render::key_of(rf.face, vb.keys[j].viseme)),
                    std::uint16_t(std::lround(vb.keys[j].weight * 32768.0f))};
    blends4.push_back(bs);
  }
  if (blends4.empty()) return fail("the sentence has no frame of 4 keys");
  std::printf(
      "sentence: \"%s\" (%.2f s, %d frames at 30 fps, %zu of them of 4 keys co-articulated); "
      "face %dx%d, %zu keys, mesh %d nodes / %d triangles, bank %.2f MB\n",
      text.c_str(), track.duration(), n_states, blends4.size(), rf.face.width(), rf.face.height(),
      rf.face.keys.size(), rf.mesh.node_count(), rf.mesh.triangle_count(),
      double(rf.bank.bytes()) / 1e6);

  auto ctx = gl::HeadlessContext::create();
  if (!ctx) return fail(ctx.error().message);
  std::printf("%s\n\n", ctx.value().description().c_str());
  // The bare blends: of the face's size (the ceiling), of 512x512, and with parts of a
  // talkface frame added (--breakdown).
  using talkface::bench::BareBlend;
  struct Bare {
    std::string name;
    int textures;
    int size;  ///< 0: the face's size, else size x size
    BareBlend::Parts parts;
    std::optional<BareBlend> blend;
  };
  const std::string face_size =
      std::to_string(rf.face.width()) + "x" + std::to_string(rf.face.height());
  std::vector<Bare> bares;
  for (int n : {2, 4}) {
    const std::string tex = n == 2 ? " 2 tex" : " 4 tex";
    bares.push_back({"bare blend," + tex + " " + face_size, n, 0, {}, {}});
    bares.push_back({"bare blend," + tex + " 512x512", n, 512, {}, {}});
    if (!breakdown) continue;
    bares.push_back({"  + clear", n, 0, {true, nullptr, false}, {}});
    bares.push_back({"  + face mesh", n, 0, {false, &rf.mesh, false}, {}});
    bares.push_back({"  + face mesh + uv per texture", n, 0, {false, &rf.mesh, true}, {}});
    bares.push_back({"  + clear + mesh + uv per texture", n, 0, {true, &rf.mesh, true}, {}});
  }
  for (Bare& b : bares) {
    auto made = b.size == 0
                    ? BareBlend::create(rf.face.width(), rf.face.height(), b.textures, b.parts)
                    : BareBlend::create(b.size, b.size, b.textures, b.parts);
    if (!made) return fail(made.error().message);
    b.blend.emplace(std::move(made.value()));
  }
  // Fill covers the whole target as the bare blend does (the like-for-like ratio); fit draws
  // the face into a centred square and clears the bars, which costs less.
  gl::RendererOptions static_opts, streamed_opts, fit_opts, auto_opts;
  static_opts.fit = gl::FitMode::Fill;
  static_opts.passes = gl::PassMode::Exact;
  streamed_opts.fit = gl::FitMode::Fill;
  streamed_opts.path = gl::VertexPath::Streamed;
  streamed_opts.passes = gl::PassMode::Exact;
  fit_opts.passes = gl::PassMode::Exact;
  auto_opts.fit = gl::FitMode::Fill;
  // Every frame of 2-4 keys in one pass, whatever its spread: what the one-pass draw costs.
  gl::RendererOptions forced_opts = auto_opts;
  forced_opts.one_pass_bound_px = 1e9f;
  auto r_static = gl::Gles2Renderer::create(rf.face, rf.mesh, rf.bank, static_opts);
  if (!r_static) return fail(r_static.error().message);
  auto r_streamed = gl::Gles2Renderer::create(rf.face, rf.mesh, rf.bank, streamed_opts);
  if (!r_streamed) return fail(r_streamed.error().message);
  auto r_fit = gl::Gles2Renderer::create(rf.face, rf.mesh, rf.bank, fit_opts);
  if (!r_fit) return fail(r_fit.error().message);
  auto r_auto = gl::Gles2Renderer::create(rf.face, rf.mesh, rf.bank, auto_opts);
  if (!r_auto) return fail(r_auto.error().message);
  auto r_forced = gl::Gles2Renderer::create(rf.face, rf.mesh, rf.bank, forced_opts);
  if (!r_forced) return fail(r_forced.error().message);
  const core::PassSpread& spread = r_auto.value().pass_spread();
  // A pair within twice the bound is within it at every c (its weighted spread at c = 0.5 is
  // half its spread).
  std::printf(
      "one pass within a weighted spread of %.2f px: %d of %d ordered pairs of the face at every "
      "c; ",
      auto_opts.one_pass_bound_px, spread.pairs_within(2.0f * auto_opts.one_pass_bound_px),
      spread.key_count() * (spread.key_count() - 1));
  {
    core::FrameSampler s(rf.bank);
    core::FrameDescription d;
    int two_keys = 0, two_one = 0, four_one = 0;
    for (const core::FrameState& st : states)
      if (s.describe(st, d) && d.pass_count == 2)
        ++two_keys, two_one += r_auto.value().draws_in_one_pass(d);
    for (const core::BlendState& b : blends4)
      four_one += s.describe(b, d) && r_auto.value().draws_in_one_pass(d);
    std::printf("of the sentence's frames, %d of %d of 2 keys and %d of %zu of 4 keys\n", two_one,
                two_keys, four_one, blends4.size());
    // Other bounds, for the choice of the default (docs/rendering.md): 2 keys by their weighted
    // spread, 4 by their passes' deviation, as the renderer chooses.
    for (const float bound : {2.0f, 3.0f, 4.0f, 5.0f}) {
      int two = 0, four = 0;
      for (const core::FrameState& st : states)
        two += s.describe(st, d) && d.pass_count == 2 && spread.within(d, bound);
      for (const core::BlendState& b : blends4)
        four += s.describe(b, d) && core::pass_deviation_px(rf.bank, d) <= bound;
      std::printf("  within %.1f px: %d of 2 keys, %d of 4 keys\n", bound, two, four);
    }
  }
  std::printf("static vertex data uploaded: %.2f MB (static path), %.3f MB (streamed path)\n\n",
              double(r_static.value().vertex_bytes()) / 1e6,
              double(r_streamed.value().vertex_bytes()) / 1e6);

  core::FrameSampler sampler(rf.bank);
  core::FrameDescription desc;
  core::FrameGeometry geometry(rf.bank.node_count());
  const int sizes[][2] = {{1280, 720}, {1920, 1080}};
  for (const auto& s : sizes) {
    const int w = s[0], h = s[1];
    auto target = gl::OffscreenTarget::create(w, h);
    if (!target) return fail(target.error().message);
    target.value().bind();
    // (a) and the (b) variants run interleaved in short slices, round after round, so that a
    // load change on this shared machine hits all of them alike and the ratios stay fair.
    struct Item {
      std::string name;
      gl::Gles2Renderer* r;
      int keys = 2;  ///< the bare blend's textures, or the frames': the sentence's pairs or 4 keys
      BareBlend* bare = nullptr;
      double time = 0, cpu = 0, work = 0, main = 0;
      int frames = 0;
    };
    std::vector<Item> items;
    for (Bare& b : bares)
      items.push_back(
          {(b.textures == 2 ? "(a) " : "(a4) ") + b.name, nullptr, b.textures, &*b.blend});
    // The ratios are against the bare blends of the face's own size, the first of each count.
    const std::size_t a2 = 0, a4 = std::size_t(breakdown ? 6 : 2);
    for (Item it :
         std::vector<Item>{{"(b) talkface frames, static, fill", &r_static.value()},
                           {"(b) talkface frames, streamed, fill", &r_streamed.value()},
                           {"(b) talkface frames, static, fit", &r_fit.value()},
                           {"(b) talkface frames, auto, fill", &r_auto.value()},
                           {"(b4) 4-key frames, static, fill", &r_static.value(), 4},
                           {"(b4) 4-key frames, auto, fill", &r_auto.value(), 4},
                           {"(b) one pass forced (no bound), fill", &r_forced.value()},
                           {"(b4) one pass forced (no bound), fill", &r_forced.value(), 4}})
      items.push_back(it);
    // One frame of an item: the bare blend, or a frame of the sentence described as the app
    // does it per frame (track sample + describe), with that CPU time added to `cpu`.
    const auto draw_item = [&](Item& it, int i) {
      if (it.r == nullptr) {
        it.bare->draw(w, h, float(i % 30) / 30.0f);
        return;
      }
      const double t0 = thread_cpu_seconds();
      if (it.keys == 4) {
        const std::size_t k = std::size_t(i) % blends4.size();
        const core::VisemeBlend vb = track.sample(double(k) / 30.0, core::Coarticulation::On);
        (void)vb;
        sampler.describe(blends4[k], desc);
      } else {
        const std::size_t k = std::size_t(i) % states.size();
        const core::TrackSample ts = track.sample(double(k) / 30.0);
        (void)ts;
        sampler.describe(states[k], desc);
      }
      it.cpu += thread_cpu_seconds() - t0;
      it.r->draw(desc, w, h);
    };
    for (Item& it : items) {  // warm-up: shader compilation and first texture use
      for (int i = 0; i < 3; ++i) {
        draw_item(it, i);
        glFinish();
      }
      it.cpu = 0;
    }
    const int rounds = 8;
    for (int round = 0; round < rounds; ++round)
      for (Item& it : items) {
        const auto start = Clock::now();
        const double work0 = process_cpu_seconds(), main0 = thread_cpu_seconds();
        double elapsed = 0;
        while (elapsed < seconds / rounds) {
          draw_item(it, it.frames);
          glFinish();
          ++it.frames;
          elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        }
        it.time += elapsed;
        it.work += process_cpu_seconds() - work0;
        it.main += thread_cpu_seconds() - main0;
      }
    const double fps_a = items[a2].frames / items[a2].time,
                 fps_a4 = items[a4].frames / items[a4].time;
    // Work per frame: process CPU time (all threads); "ratio" is the bare blend's work over the
    // item's, a throughput ratio that the machine's other load disturbs far less than fps.
    // "main": the part of it on this thread (GL calls: vertex stage, triangle setup and binning),
    // which llvmpipe does not spread over its rasteriser threads.
    const auto work = [](const Item& it) { return it.work / it.frames; };
    const double work_a = work(items[a2]), work_a4 = work(items[a4]);
    for (const Item& it : items) {
      const double fps = it.frames / it.time;
      const bool four = it.keys == 4;
      const double ratio = fps / (four ? fps_a4 : fps_a),
                   work_ratio = (four ? work_a4 : work_a) / work(it);
      const char* rn = it.r == nullptr ? (four ? "/a4" : "/a") : (four ? "b4/a4" : "b/a");
      std::printf(
          "%dx%d  %-40s %7.1f fps  (%4d frames)  %-5s = %.2f  work %6.2f ms/frame, ratio %.2f, "
          "main %5.2f ms",
          w, h, it.name.c_str(), fps, it.frames, rn, ratio, 1e3 * work(it), work_ratio,
          1e3 * it.main / it.frames);
      if (it.r != nullptr) std::printf("  CPU outside GL %.2f us/frame", 1e6 * it.cpu / it.frames);
      std::printf("\n");
    }
    // The offline path: draw, read back, as `talkface render` does before the Y4M conversion.
    core::ImageRgba8 img;
    const Figure rb = measure(seconds, false, [&](int i) {
      sampler.describe(states[std::size_t(i) % states.size()], desc);
      r_static.value().draw(desc, w, h);
      target.value().read_rgba(img);
    });
    std::printf("%dx%d  %-40s %7.1f fps\n", w, h, "(b') static, fill + glReadPixels", rb.fps);

    // The CPU renderer: the frame at the face's size, then resampled into the output size.
    render::SourceOptions so;
    so.width = w;
    so.height = h;
    auto cpu_src = render::make_cpu_source(rf, so);
    if (!cpu_src) return fail(cpu_src.error().message);
    double cpu_time = 0;
    const Figure c = measure(seconds, false, [&](int i) {
      const double t0 = thread_cpu_seconds();
      sampler.describe(states[std::size_t(i) % states.size()], desc);
      (void)cpu_src.value()->render(desc, img);
      cpu_time += thread_cpu_seconds() - t0;
    });
    const std::string cpu_label = "(c) --renderer cpu (" + std::to_string(rf.face.width()) + "x" +
                                  std::to_string(rf.face.height()) + " + resample)";
    std::printf("%dx%d  %-40s %7.1f fps  CPU %.2f ms/frame\n\n", w, h, cpu_label.c_str(), c.fps,
                1e3 * cpu_time / (c.frames + 3));
  }
  // The CPU reference alone at the face's size (no resampling).
  core::CpuRenderer cpu(rf.face.width(), rf.face.height());
  core::ImageRgba8 native(rf.face.width(), rf.face.height());
  double cpu_time = 0;
  const Figure n = measure(seconds, false, [&](int i) {
    const double t0 = thread_cpu_seconds();
    sampler.describe(states[std::size_t(i) % states.size()], desc);
    sampler.positions(desc, geometry);
    cpu.render(rf.face, rf.mesh, rf.bank.rest(), desc, geometry, native);
    cpu_time += thread_cpu_seconds() - t0;
  });
  std::printf("%dx%d    %-40s %7.1f fps  CPU %.2f ms/frame\n", rf.face.width(), rf.face.height(),
              "(c) CPU reference renderer alone", n.fps, 1e3 * cpu_time / (n.frames + 3));
  return 0;
}
