// one_pass_table: the measured table that chooses the one-pass bound (docs/rendering.md, "One
// pass per frame"). For the default face, every unordered pair of keys at c = 0.05 ... 0.95
// and the 3- and 4-key frames of co-articulated sentences are drawn three ways: in one pass (the
// mean geometry, bound lifted so that every frame takes it), with one pass per key (exact), and
// by the CPU reference. The frames are grouped by the largest spread of their pairs (the first
// bound's measure), by their weighted spread (core::PassSpread::weighted_px, what the bound
// holds for 2 keys) and by their passes' deviation (core::pass_deviation_px, what it holds for
// 3-4 keys), and the worst PSNR of each group printed, with the count of ordered pairs within
// each spread.
//
//   one_pass_table [--step N] [--spread-only] [--own-layouts]
//     --step N: every N-th pair only, for a quick look; --spread-only: the spread figures, no
//     frames; --own-layouts: each key's own layout (GridSettings::warp_layouts = false), to
//     compare with the layouts that follow the warp.
//   one_pass_table [--own-layouts] --frame A B C OUT.png
//     the CPU reference frame of keys A -> B at c = C, as a PNG, to look at (double lip, chin).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "face/face_loader.hpp"
#include "face/image_io.hpp"
#include "gl/headless_context.hpp"
#include "gl/offscreen_target.hpp"
#include "render/frame_source.hpp"
#include "speech_pipeline.hpp"
#include "talkface/core/warp/pass_spread.hpp"

namespace {

namespace core = talkface::core;
namespace gl = talkface::platform::gl;
namespace render = talkface::platform::render;

double psnr(const core::ImageRgba8& a, const core::ImageRgba8& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (i % 4 == 3) continue;  // RGB, as the tests measure
    const double d = double(a.pixels[i]) - double(b.pixels[i]);
    se += d * d;
  }
  if (se == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / (se / (double(a.pixels.size()) * 0.75)));
}

// Spread groups: [edge[i], edge[i + 1]) px.
constexpr double kEdges[] = {0.0, 0.5, 1.0, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0, 8.0, 12.0, 1e9};
constexpr int kGroups = int(std::size(kEdges)) - 1;
// The same for the frame's weighted spread (PassSpread::weighted_px), which the bound holds.
constexpr double kWeightedEdges[] = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0,
                                     3.5, 4.0, 5.0, 6.0, 8.0, 1e9};
constexpr int kWeightedGroups = int(std::size(kWeightedEdges)) - 1;

struct Group {
  int frames = 0;
  double one_vs_exact = std::numeric_limits<double>::infinity();
  double one_vs_cpu = std::numeric_limits<double>::infinity();
  double exact_vs_cpu = std::numeric_limits<double>::infinity();
};

// One table of frames grouped by `what`: per group the worst PSNR of the three comparisons.
template <std::size_t N>
void print_table(const char* what, const Group (&groups)[2][N], const double* edges, int count) {
  std::printf(
      "\n| frames | %s | frames drawn | worst PSNR one pass vs per-key passes | worst one "
      "pass vs CPU reference | worst per-key passes vs CPU reference |\n",
      what);
  std::printf("|---|---|---:|---:|---:|---:|\n");
  for (int kind = 0; kind < 2; ++kind)
    for (int gi = 0; gi < count; ++gi) {
      const Group& gr = groups[kind][gi];
      if (gr.frames == 0) continue;
      const std::string range = gi + 1 == count ? ">= " + std::to_string(edges[gi]).substr(0, 4)
                                                : std::to_string(edges[gi]).substr(0, 4) + " - " +
                                                      std::to_string(edges[gi + 1]).substr(0, 4);
      std::printf("| %s | %s | %d | %.1f dB | %.1f dB | %.1f dB |\n",
                  kind == 0 ? "2 keys" : "3-4 keys", range.c_str(), gr.frames, gr.one_vs_exact,
                  gr.one_vs_cpu, gr.exact_vs_cpu);
    }
}

int fail(const std::string& what) {
  std::fprintf(stderr, "one_pass_table: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  int step = 1;
  bool spread_only = false, own_layouts = false;
  const char *frame_a = nullptr, *frame_b = nullptr, *frame_png = nullptr;
  float frame_c = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--step") == 0 && i + 1 < argc)
      step = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--frame") == 0 && i + 4 < argc) {
      frame_a = argv[++i];
      frame_b = argv[++i];
      frame_c = std::strtof(argv[++i], nullptr);
      frame_png = argv[++i];
    } else if (std::strcmp(argv[i], "--spread-only") == 0)
      spread_only = true;
    else if (std::strcmp(argv[i], "--own-layouts") == 0)
      own_layouts = true;
    else
      return fail(std::string("unknown argument '") + argv[i] + "'");
  }

  talkface::platform::face::FaceLoadOptions lo;
  lo.check_fold_overs = false;
  auto face = talkface::platform::face::load_face(
      std::string(TALKFACE_BUILD_ASSETS_DIR) + "/faces/default", lo);
  if (!face) return fail(face.error().message);
  if (own_layouts) face.value().grid.warp_layouts = false;
  auto prepared = render::prepare_face(std::move(face.value()));
  if (!prepared) return fail(prepared.error().message);
  const render::RenderFace& rf = prepared.value();
  const int w = rf.face.width(), h = rf.face.height(), k = int(rf.face.keys.size());
  const core::PassSpread spread = core::PassSpread::measure(rf.bank);
  if (frame_png) {
    const int a = rf.face.find_key(frame_a), b = rf.face.find_key(frame_b);
    if (a < 0 || b < 0 || a == b || !(frame_c >= 0 && frame_c <= 1))
      return fail("--frame: two different keys of the face and c in [0, 1]");
    core::FrameDescription d;
    core::FrameSampler sampler(rf.bank);
    if (!sampler.describe(core::FrameState{std::uint16_t(a), std::uint16_t(b),
                                           std::uint16_t(std::lround(frame_c * 32768.0f))},
                          d))
      return fail("--frame: the sampler took no frame");
    auto cpu = render::make_cpu_source(rf, render::SourceOptions{});
    if (!cpu) return fail(cpu.error().message);
    core::ImageRgba8 img;
    if (!cpu.value()->render(d, img).ok()) return fail("CPU frame");
    if (auto st = talkface::platform::face::write_png(frame_png, img); !st)
      return fail(st.error().message);
    return 0;
  }

  std::printf(
      "default face %dx%d, %d keys, %d ordered pairs; %s; spread largest %.2f px; %d folds\n", w, h,
      k, k * (k - 1),
      rf.mesh.layout_reference_key >= 0
          ? ("layouts follow the warp from " +
             rf.face.keys[std::size_t(rf.mesh.layout_reference_key)].name)
                .c_str()
          : ("each key's own layout" +
             (rf.mesh.layout_note.empty() ? "" : " (" + rf.mesh.layout_note + ")"))
                .c_str(),
      spread.max_px(), rf.bank.folds());
  std::printf("ordered pairs within:");
  for (const double b : {0.5, 1.0, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0, 8.0, 12.0})
    std::printf("  %.2f px: %d", b, spread.pairs_within(float(b)));
  std::printf("\n");
  // Where the spread lies: at the 17 feature nodes (which every key's layout puts on its own
  // points) against the rest of the mesh (grid nodes that lie at the same place in every key's
  // layout while the warp moves them with the head).
  double feature_worst = 0, all_worst = 0;
  int worst_node = -1, worst_a = 0, worst_b = 0;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const auto ra = rf.bank.rest(a), rb = rf.bank.rest(b), ab = rf.bank.pair(a, b),
                 ba = rf.bank.pair(b, a);
      for (int n = 0; n < rf.bank.node_count(); ++n) {
        const std::size_t i = std::size_t(2 * n);
        const double gx = ra[i] - rb[i], gy = ra[i + 1] - rb[i + 1];
        const double d = std::max(std::hypot(gx - ba[i], gy - ba[i + 1]),
                                  std::hypot(gx + ab[i], gy + ab[i + 1])) /
                         16.0;
        const bool feature = std::find(rf.mesh.feature_nodes.begin(), rf.mesh.feature_nodes.end(),
                                       n) != rf.mesh.feature_nodes.end();
        if (feature) feature_worst = std::max(feature_worst, d);
        if (d > all_worst) all_worst = d, worst_node = n, worst_a = a, worst_b = b;
      }
    }
  std::printf(
      "largest spread at the feature nodes %.2f px; over all nodes %.2f px (node %d, %s, "
      "%s-%s)\n\n",
      feature_worst, all_worst, worst_node,
      worst_node >= rf.mesh.mouth_node_begin && worst_node < rf.mesh.mouth_node_end
          ? "mouth grid"
          : "face grid or frame",
      rf.face.keys[std::size_t(worst_a)].name.c_str(),
      rf.face.keys[std::size_t(worst_b)].name.c_str());
  if (spread_only) return 0;

  auto ctx = gl::HeadlessContext::create();
  if (!ctx) return fail(ctx.error().message);
  auto target = gl::OffscreenTarget::create(w, h);
  if (!target) return fail(target.error().message);
  target.value().bind();
  gl::RendererOptions one_opts, exact_opts;
  one_opts.one_pass_bound_px = 1e9f;  // every frame of 2-4 keys in one pass
  exact_opts.passes = gl::PassMode::Exact;
  auto one = gl::Gles2Renderer::create(rf.face, rf.mesh, rf.bank, one_opts);
  if (!one) return fail(one.error().message);
  auto exact = gl::Gles2Renderer::create(rf.face, rf.mesh, rf.bank, exact_opts);
  if (!exact) return fail(exact.error().message);
  auto cpu = render::make_cpu_source(rf, render::SourceOptions{});
  if (!cpu) return fail(cpu.error().message);

  // The frames: pairs, then the 3- and 4-key frames of co-articulated sentences at 30 fps.
  core::FrameSampler sampler(rf.bank);
  std::vector<core::FrameDescription> frames;
  int pair_index = 0;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b, ++pair_index) {
      if (pair_index % step != 0) continue;
      for (const float c : {0.05f, 0.1f, 0.25f, 0.5f, 0.75f, 0.9f, 0.95f}) {
        core::FrameDescription d;
        if (sampler.describe(core::FrameState{std::uint16_t(a), std::uint16_t(b),
                                              std::uint16_t(std::lround(c * 32768.0f))},
                             d))
          frames.push_back(d);
      }
    }
  const std::size_t pair_frames = frames.size();
  auto pipeline = talkface::app::SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR);
  if (!pipeline) return fail(pipeline.error().message);
  for (const char* text : {"The quick brown fox jumps over the lazy dog, and then it rests.",
                           "Please stay a moment: the stew is ready, the room is warm.",
                           "Welcome! Your appointment is at twelve past three on Thursday."}) {
    const core::Track track =
        pipeline.value().speak(text, core::NormalizeOptions{}, core::TimingOptions{}).track;
    const int n = std::max(1, int(std::ceil(track.duration() * 30.0)));
    for (int i = 0; i < n; i += step) {
      const core::VisemeBlend vb = track.sample(double(i) / 30.0, core::Coarticulation::On);
      core::BlendState bs;
      bs.count = vb.count;
      for (int j = 0; j < vb.count; ++j)
        bs.keys[std::size_t(j)] = {
            std::uint16_t(render::key_of(rf.face, vb.keys[std::size_t(j)].viseme)),
            std::uint16_t(std::lround(vb.keys[std::size_t(j)].weight * 32768.0f))};
      core::FrameDescription d;
      if (sampler.describe(bs, d) && d.pass_count >= 3) frames.push_back(d);
    }
  }

  Group groups[2][kGroups];                    // [0] pairs, [1] 3-4 keys
  Group weighted_groups[2][kWeightedGroups];   // the same frames by their weighted spread
  Group deviation_groups[2][kWeightedGroups];  // ... and by their passes' deviation
  core::ImageRgba8 g1, g2, c;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const core::FrameDescription& d = frames[f];
    float worst = 0;
    for (int i = 0; i < d.pass_count; ++i)
      for (int j = i + 1; j < d.pass_count; ++j)
        worst =
            std::max(worst, spread.px(d.passes[std::size_t(i)].key, d.passes[std::size_t(j)].key));
    one.value().draw(d, w, h);
    target.value().read_rgba(g1);
    exact.value().draw(d, w, h);
    target.value().read_rgba(g2);
    if (!cpu.value()->render(d, c).ok()) return fail("CPU frame");
    int gi = 0;
    while (gi + 1 < kGroups && worst >= kEdges[gi + 1]) ++gi;
    const float weighted = spread.weighted_px(d);
    int wi = 0;
    while (wi + 1 < kWeightedGroups && weighted >= kWeightedEdges[wi + 1]) ++wi;
    const float deviation = core::pass_deviation_px(rf.bank, d);
    int di = 0;
    while (di + 1 < kWeightedGroups && deviation >= kWeightedEdges[di + 1]) ++di;
    const double one_exact = psnr(g1, g2), one_cpu = psnr(g1, c), exact_cpu = psnr(g2, c);
    const int kind = f < pair_frames ? 0 : 1;
    for (Group* gr : {&groups[kind][gi], &weighted_groups[kind][wi], &deviation_groups[kind][di]}) {
      ++gr->frames;
      gr->one_vs_exact = std::min(gr->one_vs_exact, one_exact);
      gr->one_vs_cpu = std::min(gr->one_vs_cpu, one_cpu);
      gr->exact_vs_cpu = std::min(gr->exact_vs_cpu, exact_cpu);
    }
  }
  if (one.value().one_pass_frames() != frames.size())
    return fail("a frame was not drawn in one pass");

  print_table("largest pair spread (px)", groups, kEdges, kGroups);
  print_table("weighted spread (px)", weighted_groups, kWeightedEdges, kWeightedGroups);
  print_table("passes' deviation (px)", deviation_groups, kWeightedEdges, kWeightedGroups);
  return 0;
}
