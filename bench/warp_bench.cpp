// warp_bench: the warp engine's costs (issue 3).
//  - Precompute: every ordered pair of a 27-key 512x512 face with the default meshes.
//  - FrameSampler: one frame's description and node positions (both passes).
//  - CpuReferenceFrame: a mid-transition frame at 512x512 on the CPU reference renderer.
//  - DenseRbfFrame: the pixel-morphing baseline: the RBF evaluated at every output pixel of
//    every frame (both passes), bilinear sampling and blending, at the same size.
//  - MeshVsDense: both per-frame costs measured in one run, and their ratio.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "talkface/core/warp/cpu_renderer.hpp"
#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/frame_sampler.hpp"
#include "talkface/core/warp/rbf_warp.hpp"
#include "test_face.hpp"

using namespace talkface;

namespace {

const core::FaceModel& face27() {
  static const core::FaceModel f = test::make_test_face(512, test::many_shapes(27), false);
  return f;
}
const core::FaceModel& face4() {
  static const core::FaceModel f = test::make_basic_face(512);
  return f;
}
struct Setup {
  core::FaceMesh mesh;
  core::DisplacementBank bank;
};
const Setup& setup4() {
  static const Setup s = [] {
    Setup out{core::build_face_mesh(face4()).value(), {}};
    out.bank = core::DisplacementBank::build(face4(), out.mesh, core::WarpSettings{}).value();
    return out;
  }();
  return s;
}

// Arg 1: the default mesh; arg 0: without nodes for the points outside the mouth grid (the
// mesh before they were added), for a before/after in one run.
void BM_PrecomputeAllPairs27Keys(benchmark::State& state) {
  const core::FaceModel& f = face27();
  core::GridSettings grid = f.grid;
  grid.face_point_nodes = state.range(0) != 0;
  const core::FaceMesh mesh = core::build_face_mesh(f, grid).value();
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto bank = core::DisplacementBank::build(f, mesh, core::WarpSettings{});
    bytes = bank.value().bytes();
    benchmark::DoNotOptimize(bank);
  }
  state.counters["pairs"] = 27 * 26;
  state.counters["nodes"] = mesh.node_count();
  state.counters["bank_KiB"] = double(bytes) / 1024;
}
BENCHMARK(BM_PrecomputeAllPairs27Keys)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_FrameSampler(benchmark::State& state) {
  const Setup& s = setup4();
  core::FrameSampler sampler(s.bank);
  core::FrameGeometry g(s.bank.node_count());
  core::FrameDescription d;
  std::uint16_t c = 1;
  for (auto _ : state) {
    c = static_cast<std::uint16_t>((c * 7 + 1001) & 32767);
    sampler.sample({0, 1, c}, d, g);
    benchmark::DoNotOptimize(g.positions[1].data());
    benchmark::ClobberMemory();
  }
  state.counters["nodes"] = s.bank.node_count();
}
BENCHMARK(BM_FrameSampler);

double mesh_frame(core::CpuRenderer& r, core::ImageRgba8& out, std::uint16_t c) {
  const Setup& s = setup4();
  core::FrameSampler sampler(s.bank);
  static core::FrameGeometry g(s.bank.node_count());
  core::FrameDescription d;
  sampler.sample({0, 1, c}, d, g);
  r.render(face4(), s.mesh, s.bank.rest(), d, g, out);
  return out.pixels[out.pixels.size() / 2];
}

// The dense baseline: a float evaluator of one RBF (Gaussian kernels and affine term).
struct DenseRbf {
  std::vector<float> cx, cy, inv_w, kx, ky;
  float ax[3] = {}, ay[3] = {};
  float scale = 1;
  bool tps = false;
  explicit DenseRbf(const core::RbfWarp& w) {
    const auto& b = w.basis();
    const auto& c = w.coefficients();
    scale = float(b.scale());
    tps = b.kernel_kind() == core::RbfKernel::ThinPlate;
    for (int i = 0; i < b.centre_count(); ++i) {
      cx.push_back(float(b.centres()(i, 0)));
      cy.push_back(float(b.centres()(i, 1)));
      inv_w.push_back(float(1.0 / b.widths()(i)));
      kx.push_back(float(c(i, 0)));
      ky.push_back(float(c(i, 1)));
    }
    if (b.has_affine())
      for (int k = 0; k < 3; ++k) {
        ax[k] = float(c(b.centre_count() + k, 0));
        ay[k] = float(c(b.centre_count() + k, 1));
      }
  }
  void eval(float px, float py, float& dx, float& dy) const {
    const float x = px * scale, y = py * scale;
    dx = ax[0] + ax[1] * x + ax[2] * y;
    dy = ay[0] + ay[1] * x + ay[2] * y;
    for (std::size_t i = 0; i < cx.size(); ++i) {
      const float ex = x - cx[i], ey = y - cy[i], r2 = ex * ex + ey * ey;
      const float h = tps ? (r2 > 0 ? 0.5f * r2 * std::log(r2) : 0.0f) : std::exp(-r2 * inv_w[i]);
      dx += h * kx[i];
      dy += h * ky[i];
    }
  }
};

void bilinear(const core::ImageRgba8& t, float u, float v, float* out) {
  u = std::clamp(u - 0.5f, 0.0f, float(t.width - 1));
  v = std::clamp(v - 0.5f, 0.0f, float(t.height - 1));
  const int x0 = int(u), y0 = int(v), x1 = std::min(x0 + 1, t.width - 1), y1 = std::min(y0 + 1, t.height - 1);
  const float fx = u - float(x0), fy = v - float(y0);
  const std::uint8_t *a = t.at(x0, y0), *b = t.at(x1, y0), *c = t.at(x0, y1), *d = t.at(x1, y1);
  for (int ch = 0; ch < 4; ++ch)
    out[ch] = (a[ch] * (1 - fx) + b[ch] * fx) * (1 - fy) + (c[ch] * (1 - fx) + d[ch] * fx) * fy;
}

double dense_frame(const DenseRbf& ab, const DenseRbf& ba, core::ImageRgba8& out, float c) {
  const core::ImageRgba8& ta = face4().keys[0].image;
  const core::ImageRgba8& tb = face4().keys[1].image;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const float px = float(x) + 0.5f, py = float(y) + 0.5f;
      float dx, dy, sa[4], sb[4];
      // Backward map to first order: the pixel shows A's texel that moved here.
      ab.eval(px, py, dx, dy);
      bilinear(ta, px - c * dx, py - c * dy, sa);
      ba.eval(px, py, dx, dy);
      bilinear(tb, px - (1 - c) * dx, py - (1 - c) * dy, sb);
      std::uint8_t* o = out.at(x, y);
      for (int ch = 0; ch < 4; ++ch) o[ch] = std::uint8_t((1 - c) * sa[ch] + c * sb[ch] + 0.5f);
    }
  return out.pixels[out.pixels.size() / 2];
}

struct Dense {
  DenseRbf ab, ba;
};
const Dense& dense() {
  static const Dense d{DenseRbf(core::RbfWarp::solve(face4(), 0, 1, core::WarpSettings{}).value()),
                       DenseRbf(core::RbfWarp::solve(face4(), 1, 0, core::WarpSettings{}).value())};
  return d;
}

void BM_CpuReferenceFrame512(benchmark::State& state) {
  core::CpuRenderer r(512, 512);
  core::ImageRgba8 out(512, 512);
  setup4();
  for (auto _ : state) benchmark::DoNotOptimize(mesh_frame(r, out, 16384));
}
BENCHMARK(BM_CpuReferenceFrame512)->Unit(benchmark::kMillisecond);

void BM_DenseRbfFrame512(benchmark::State& state) {
  core::ImageRgba8 out(512, 512);
  const Dense& d = dense();
  for (auto _ : state) benchmark::DoNotOptimize(dense_frame(d.ab, d.ba, out, 0.5f));
}
BENCHMARK(BM_DenseRbfFrame512)->Unit(benchmark::kMillisecond);

// Both per-frame costs in one run, alternating, so that machine load hits both alike.
void BM_MeshVsDenseRatio(benchmark::State& state) {
  core::CpuRenderer r(512, 512);
  core::ImageRgba8 out(512, 512);
  const Dense& d = dense();
  setup4();
  double mesh_s = 0, dense_s = 0;
  long frames = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(mesh_frame(r, out, 16384));
    auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(dense_frame(d.ab, d.ba, out, 0.5f));
    auto t2 = std::chrono::steady_clock::now();
    mesh_s += std::chrono::duration<double>(t1 - t0).count();
    dense_s += std::chrono::duration<double>(t2 - t1).count();
    ++frames;
  }
  state.counters["mesh_ms"] = 1e3 * mesh_s / double(frames);
  state.counters["dense_ms"] = 1e3 * dense_s / double(frames);
  state.counters["dense_over_mesh"] = dense_s / mesh_s;
}
BENCHMARK(BM_MeshVsDenseRatio)->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace

BENCHMARK_MAIN();
