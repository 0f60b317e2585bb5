/// \file frame_points.cpp
/// The true feature-point positions of a rendered frame (frame_points.hpp).

#include "render/frame_points.hpp"

#include <cstdio>
#include <span>
#include <utility>

#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/head_transform.hpp"

namespace talkface::platform::render {

FramePoints::FramePoints(const RenderFace& face, gl::Placement placement)
    : face_(&face), placement_(placement), sampler_(face.bank), geometry_(face.bank.node_count()) {}

core::Result<FramePoints> FramePoints::create(const RenderFace& face, const SourceOptions& output) {
  const int iw = face.face.width(), ih = face.face.height();
  if (face.face.keys.empty() || iw <= 0 || ih <= 0) return core::Error{"points: face has no keys"};
  if (face.bank.key_count() != int(face.face.keys.size()) ||
      face.bank.node_count() != face.mesh.node_count())
    return core::Error{"points: the displacement bank was not made for this face and mesh"};
  const int ow = output.width > 0 ? output.width : iw, oh = output.height > 0 ? output.height : ih;
  FramePoints fp(face, gl::place(output.fit, iw, ih, ow, oh));

  // Locate in the bank's Q12.4 rest positions, not the mesh's float layout: those are the
  // texture coordinates the renderers draw with, so a key at rest maps its points onto
  // themselves exactly.
  const int nodes = face.bank.node_count();
  std::vector<core::Vec2> rest(static_cast<std::size_t>(nodes));
  fp.located_.resize(face.face.keys.size());
  for (std::size_t k = 0; k < face.face.keys.size(); ++k) {
    const std::span<const std::int16_t> q = face.bank.rest(int(k));
    for (int n = 0; n < nodes; ++n)
      rest[std::size_t(n)] = {core::from_q4(q[std::size_t(2 * n)]),
                              core::from_q4(q[std::size_t(2 * n + 1)])};
    const core::FaceKey& key = face.face.keys[k];
    for (int i = 0; i < core::kFeaturePointCount; ++i) {
      const core::Vec2 p = key.points[std::size_t(i)];
      fp.located_[k][std::size_t(i)] = core::locate(face.mesh, rest, p);
      if (fp.located_[k][std::size_t(i)].triangle < 0) {
        char at[64];
        std::snprintf(at, sizeof at, "(%.2f, %.2f)", double(p.x), double(p.y));
        return core::Error{"points: key " + key.name + ": " +
                           std::string(core::feature_point_label(core::FeaturePoint(i))) + " " +
                           at + " lies outside the mesh"};
      }
    }
  }
  return fp;
}

bool FramePoints::compute(const core::FrameDescription& d, core::FeaturePoints& out) {
  for (int p = 0; p < d.pass_count; ++p)
    if (std::size_t(d.passes[std::size_t(p)].key) >= located_.size()) return false;
  sampler_.positions(d, geometry_);
  const core::FaceMesh& mesh = face_->mesh;
  // As the renderers do: no head move without a rig, none for an identity transform.
  const bool head = !d.head.identity() && mesh.has_head_rig();
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    double x = 0, y = 0;
    for (int p = 0; p < d.pass_count; ++p) {
      const core::PassDescription& pass = d.passes[std::size_t(p)];
      const core::MeshLocation& at = located_[pass.key][std::size_t(i)];
      const auto& tri = mesh.triangles[std::size_t(at.triangle)];
      const std::vector<std::int16_t>& pos = geometry_.positions[std::size_t(p)];
      core::Vec2 q;  // where this pass draws the point: its triangle's moved corners, weighted
      for (int c = 0; c < 3; ++c) {
        const std::size_t n = tri[std::size_t(c)];
        core::Vec2 v{core::from_q4(pos[2 * n]), core::from_q4(pos[2 * n + 1])};
        if (head) v = core::head_move(d.head, mesh.head_weights[n], v);
        q.x += at.weights[std::size_t(c)] * v.x;
        q.y += at.weights[std::size_t(c)] * v.y;
      }
      const double w = double(pass.blend_q15) / double(core::kQ15One);
      x += w * double(q.x);
      y += w * double(q.y);
    }
    out[std::size_t(i)] = {float(x * double(placement_.scale) + double(placement_.offset_x)),
                           float(y * double(placement_.scale) + double(placement_.offset_y))};
  }
  return true;
}

std::string points_tsv_header() {
  std::string h = "frame\ttime_s";
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    const std::string label(core::feature_point_label(core::FeaturePoint(i)));
    h += "\t" + label + "_x\t" + label + "_y";
  }
  h += '\n';
  return h;
}

void append_points_tsv_row(std::string& tsv, int frame, double time_s,
                           const core::FeaturePoints& points) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%d\t%.6f", frame, time_s);
  tsv += buf;
  for (const core::Vec2& p : points) {
    std::snprintf(buf, sizeof buf, "\t%.3f\t%.3f", double(p.x), double(p.y));
    tsv += buf;
  }
  tsv += '\n';
}

}  // namespace talkface::platform::render
