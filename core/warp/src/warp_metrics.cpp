#include "talkface/core/warp/warp_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/rbf_warp.hpp"

namespace talkface::core {
namespace {

float dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
Vec2 add(Vec2 p, Vec2 d, float c) { return {p.x + c * d.x, p.y + c * d.y}; }

float min_ratio(const FaceMesh& mesh, std::span<const Vec2> rest, const std::vector<Vec2>& d) {
  float mn = 1;
  for (const auto& t : mesh.triangles)
    mn =
        std::min(mn, min_area_ratio(rest[t[0]], rest[t[1]], rest[t[2]], d[t[0]], d[t[1]], d[t[2]]));
  return mn;
}

}  // namespace

void WarpMetrics::merge(const WarpMetrics& o) {
  folds += o.folds;
  min_area_ratio = std::min(min_area_ratio, o.min_area_ratio);
  rbf_error = std::max(rbf_error, o.rbf_error);
  mesh_error_lips = std::max(mesh_error_lips, o.mesh_error_lips);
  mesh_error_all = std::max(mesh_error_all, o.mesh_error_all);
  rbf_misalign = std::max(rbf_misalign, o.rbf_misalign);
  mesh_misalign_lips = std::max(mesh_misalign_lips, o.mesh_misalign_lips);
  mesh_misalign_jaw = std::max(mesh_misalign_jaw, o.mesh_misalign_jaw);
  if (o.mesh_misalign_all > mesh_misalign_all) {
    mesh_misalign_all = o.mesh_misalign_all;
    worst_point = o.worst_point;
  }
}

Result<WarpMetrics> measure_transition(const FaceModel& face, const FaceMesh& mesh, int a, int b,
                                       const WarpSettings& s) {
  auto wab = RbfWarp::solve(face, a, b, s);
  if (!wab) return wab.error();
  auto wba = RbfWarp::solve(face, b, a, s);
  if (!wba) return wba.error();
  auto dab = pair_displacements(face, mesh, a, b, s);
  if (!dab) return dab.error();
  auto dba = pair_displacements(face, mesh, b, a, s);
  if (!dba) return dba.error();
  WarpMetrics m;
  const auto ra_rest = mesh.rest(a), rb_rest = mesh.rest(b);
  m.folds = count_inverted_triangles(mesh, ra_rest, dab.value()) +
            count_inverted_triangles(mesh, rb_rest, dba.value());
  m.min_area_ratio =
      std::min(min_ratio(mesh, ra_rest, dab.value()), min_ratio(mesh, rb_rest, dba.value()));
  const FeaturePoints& pa = face.keys[static_cast<std::size_t>(a)].points;
  const FeaturePoints& pb = face.keys[static_cast<std::size_t>(b)].points;
  for (int i = 0; i < kFeaturePointCount; ++i) {
    const bool lip = i < kLipPointCount;
    const Vec2 ra = wab.value().displacement(pa[i]), rb = wba.value().displacement(pb[i]);
    const Vec2 ma = interpolate(mesh, locate(mesh, ra_rest, pa[i]), dab.value());
    const Vec2 mb = interpolate(mesh, locate(mesh, rb_rest, pb[i]), dba.value());
    m.rbf_error =
        std::max({m.rbf_error, dist(add(pa[i], ra, 1), pb[i]), dist(add(pb[i], rb, 1), pa[i])});
    const float me = std::max(dist(add(pa[i], ma, 1), pb[i]), dist(add(pb[i], mb, 1), pa[i]));
    m.mesh_error_all = std::max(m.mesh_error_all, me);
    if (lip) m.mesh_error_lips = std::max(m.mesh_error_lips, me);
    m.rbf_misalign = std::max(m.rbf_misalign, dist(add(pa[i], ra, 0.5f), add(pb[i], rb, 0.5f)));
    const float mm = dist(add(pa[i], ma, 0.5f), add(pb[i], mb, 0.5f));
    if (mm > m.mesh_misalign_all) {
      m.mesh_misalign_all = mm;
      m.worst_point = i;
    }
    if (lip) m.mesh_misalign_lips = std::max(m.mesh_misalign_lips, mm);
    const auto f = static_cast<FeaturePoint>(i);
    if (f == FeaturePoint::Chin || f == FeaturePoint::JawLeft || f == FeaturePoint::JawRight)
      m.mesh_misalign_jaw = std::max(m.mesh_misalign_jaw, mm);
  }
  return m;
}

}  // namespace talkface::core
