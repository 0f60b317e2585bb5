// warp_kernel_table: the measurement behind the default warp kernel (docs/warp.md).
//
// For every candidate WarpSettings, over every transition of the synthetic test face (and of a
// face given as --face-from-test-size N), prints: fold-overs (triangles inverting for some c in
// [0,1], both passes), the largest feature-point error at c = 1, the largest misalignment at
// c = 0.5 (RBF and through the mesh, lips and all points), the smallest triangle area ratio and
// the time to precompute every ordered pair of a 27-key face with the default meshes.
//
// Usage: warp_kernel_table [--markdown]

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/rbf_warp.hpp"
#include "talkface/core/warp/warp_metrics.hpp"
#include "test_face.hpp"

using namespace talkface;
using core::RbfKernel;
using core::RbfUnits;
using core::WarpSettings;

namespace {

std::vector<WarpSettings> candidates() {
  std::vector<WarpSettings> out;
  auto add = [&](RbfKernel k, RbfUnits u, bool affine, bool repair, double width = 2.0,
                 double lambda = 0.01) {
    WarpSettings s;
    s.kernel = k;
    s.units = u;
    s.affine = affine;
    s.repair_folds = repair;
    s.width_scale = width;
    s.lambda = lambda;
    out.push_back(s);
  };
  out.push_back(WarpSettings::paper());
  add(RbfKernel::GaussianPaper, RbfUnits::Normalized, false, false);
  add(RbfKernel::GaussianPaper, RbfUnits::Pixels, true, false);
  add(RbfKernel::GaussianPaper, RbfUnits::Normalized, true, false);
  add(RbfKernel::GaussianPaper, RbfUnits::Pixels, false, true);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, false, false, 1.0);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, false, false, 2.0);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, true, false, 1.0);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, true, false, 2.0);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, true, false, 3.0);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, true, true, 2.0);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, false, true, 1.0);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, true, true, 1.0);
  add(RbfKernel::GaussianNearest, RbfUnits::Pixels, true, true, 1.5);
  add(RbfKernel::ThinPlate, RbfUnits::Pixels, true, false, 2.0, 0.0);
  add(RbfKernel::ThinPlate, RbfUnits::Pixels, true, false);
  add(RbfKernel::ThinPlate, RbfUnits::Normalized, true, false);
  add(RbfKernel::ThinPlate, RbfUnits::Pixels, true, true);
  add(RbfKernel::ThinPlate, RbfUnits::Normalized, true, true);
  return out;
}

struct Row {
  std::string name;
  core::WarpMetrics m;
  double precompute_ms = 0;
  std::string error;
};

double precompute_ms(const WarpSettings& s) {
  static const core::FaceModel face27 = [] {
    const auto shapes = test::many_shapes(27);
    return test::make_test_face(512, shapes, false);
  }();
  auto mesh = core::build_face_mesh(face27);
  if (!mesh) return -1;
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    auto bank = core::DisplacementBank::build(face27, mesh.value(), s);
    const auto t1 = std::chrono::steady_clock::now();
    if (!bank) return -1;
    best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const bool md = argc > 1 && std::strcmp(argv[1], "--markdown") == 0;
  const core::FaceModel face = test::make_basic_face(512);
  auto mesh = core::build_face_mesh(face);
  if (!mesh) {
    std::fprintf(stderr, "warp_kernel_table: %s\n", mesh.error().message.c_str());
    return 1;
  }
  const int k = static_cast<int>(face.keys.size());
  std::printf("test face: %d keys, %dx%d, mesh %d nodes, %d triangles, %d transitions\n", k,
              face.width(), face.height(), mesh.value().node_count(),
              mesh.value().triangle_count(), k * (k - 1) / 2);
  std::vector<Row> rows;
  for (const WarpSettings& s : candidates()) {
    Row r;
    r.name = core::describe(s);
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b) {
        auto m = core::measure_transition(face, mesh.value(), a, b, s);
        if (!m) {
          r.error = m.error().message;
          continue;
        }
        r.m.merge(m.value());
      }
    r.precompute_ms = precompute_ms(s);
    rows.push_back(r);
  }
  if (md) {
    std::printf("| candidate | folds | min area | err c=1 RBF | err c=1 mesh lips | err c=1 mesh all |"
                " misalign c=0.5 RBF | misalign mesh lips | misalign mesh chin/jaw | misalign mesh all | precompute 27 keys |\n"
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  } else {
    std::printf("%-34s %6s %8s %8s %8s %8s %8s %8s %8s %8s %9s\n", "candidate", "folds", "minarea",
                "errRBF", "errMlip", "errMall", "misRBF", "misMlip", "misMjaw", "misMall", "pre27ms");
  }
  for (const Row& r : rows) {
    if (!r.error.empty()) {
      std::printf(md ? "| %s | error: %s |\n" : "%-34s error: %s\n", r.name.c_str(), r.error.c_str());
      continue;
    }
    const auto& m = r.m;
    std::printf(md ? "| %s | %d | %.3f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f (%s) | %.2f ms |\n"
                   : "%-34s %6d %8.3f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %-8s %6.2f\n",
                r.name.c_str(), m.folds, m.min_area_ratio, m.rbf_error, m.mesh_error_lips,
                m.mesh_error_all, m.rbf_misalign, m.mesh_misalign_lips, m.mesh_misalign_jaw, m.mesh_misalign_all,
                std::string(core::feature_point_label(static_cast<core::FeaturePoint>(m.worst_point))).c_str(),
                r.precompute_ms);
  }
  return 0;
}
