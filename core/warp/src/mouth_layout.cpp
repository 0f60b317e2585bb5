#include "mouth_layout.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Sparse>

namespace talkface::core::detail {
namespace {

using FP = FeaturePoint;

Vec2 pt(const FeaturePoints& p, FP f) { return p[static_cast<int>(f)]; }
Vec2 lerp(Vec2 a, Vec2 b, float t) { return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}; }

// Indices into MouthLayoutPlan::col / ::row.
enum Col {
  kColRingL,
  kColJawL,
  kColCornerL,
  kColLowerL,
  kColMid,
  kColLowerR,
  kColCornerR,
  kColJawR,
  kColRingR
};
enum Row { kRowRingT, kRowUT, kRowUB, kRowSeam, kRowLT, kRowLB, kRowJaw, kRowChin, kRowRingB };

// The mid-line x and y of anchor row r (kRowUT .. kRowLB) of one key.
Vec2 mid_point(const FeaturePoints& p, int r) {
  switch (r) {
    case kRowUT: return pt(p, FP::UpperLipTop);
    case kRowUB: return pt(p, FP::UpperLipBottom);
    case kRowSeam: return lerp(pt(p, FP::UpperLipBottom), pt(p, FP::LowerLipTop), 0.5f);
    case kRowLT: return pt(p, FP::LowerLipTop);
    default: return pt(p, FP::LowerLipBottom);
  }
}

// Splits `cells` cells among gaps of these lengths (weighted), at least one each, the rest to
// where cells would otherwise be longest. Returns the line index of every anchor (0 .. cells).
template <std::size_t N>
std::array<int, N + 1> allocate(const std::array<float, N>& len, const std::array<float, N>& weight,
                                int cells) {
  std::array<int, N> n{};
  n.fill(1);
  for (int extra = cells - static_cast<int>(N); extra > 0; --extra) {
    std::size_t best = 0;
    float best_v = -1;
    for (std::size_t g = 0; g < N; ++g) {
      const float v = std::max(len[g], 1.0f) * weight[g] / static_cast<float>(n[g]);
      if (v > best_v) {
        best_v = v;
        best = g;
      }
    }
    ++n[best];
  }
  std::array<int, N + 1> at{};
  for (std::size_t g = 0; g < N; ++g) at[g + 1] = at[g] + n[g];
  return at;
}

// Piecewise-linear y(x) through points sorted by x (clamped at the ends).
float piecewise(const Vec2* p, int n, float x) {
  if (x <= p[0].x) return p[0].y;
  for (int k = 0; k + 1 < n; ++k)
    if (x <= p[k + 1].x) {
      const float span = p[k + 1].x - p[k].x;
      return span > 0 ? p[k].y + (x - p[k].x) / span * (p[k + 1].y - p[k].y) : p[k].y;
    }
  return p[n - 1].y;
}

}  // namespace

std::optional<MouthLayoutPlan> plan_mouth_layout(const FaceModel& face, RectF R, int cols,
                                                 int rows) {
  if (cols < kMinFeatureCells || rows < kMinFeatureCells || face.keys.empty()) return std::nullopt;
  // Mean anchor positions over the keys.
  std::array<float, 9> cx{}, ry{};
  for (const FaceKey& k : face.keys) {
    const FeaturePoints& p = k.points;
    const float xs[7] = {pt(p, FP::JawLeft).x,       pt(p, FP::MouthLeft).x,
                         pt(p, FP::LowerLipLeft).x,  pt(p, FP::LowerLipBottom).x,
                         pt(p, FP::LowerLipRight).x, pt(p, FP::MouthRight).x,
                         pt(p, FP::JawRight).x};
    const float ys[7] = {
        mid_point(p, kRowUT).y,   mid_point(p, kRowUB).y,
        mid_point(p, kRowSeam).y, mid_point(p, kRowLT).y,
        mid_point(p, kRowLB).y,   0.5f * (pt(p, FP::JawLeft).y + pt(p, FP::JawRight).y),
        pt(p, FP::Chin).y};
    for (int i = 0; i < 7; ++i) {
      cx[std::size_t(i + 1)] += xs[i];
      ry[std::size_t(i + 1)] += ys[i];
    }
  }
  const float inv = 1.0f / static_cast<float>(face.keys.size());
  for (int i = 1; i < 8; ++i) {
    cx[std::size_t(i)] *= inv;
    ry[std::size_t(i)] *= inv;
  }
  cx[0] = R.x0;
  cx[8] = R.x1;
  ry[0] = R.y0;
  ry[8] = R.y1;
  std::array<float, 8> clen{}, rlen{}, cw{}, rw{};
  for (std::size_t g = 0; g < 8; ++g) {
    clen[g] = cx[g + 1] - cx[g];
    rlen[g] = ry[g + 1] - ry[g];
    // The lips get twice the density of their surroundings: that is where the motion is.
    cw[g] = g >= kColCornerL && g < kColCornerR ? 2.0f : 1.0f;
    rw[g] = g >= kRowUT && g < kRowLB ? 2.0f : 1.0f;
  }
  MouthLayoutPlan plan;
  plan.cols = cols;
  plan.rows = rows;
  plan.col = allocate(clen, cw, cols);
  plan.row = allocate(rlen, rw, rows);
  // Lines between anchors evenly; anchors out of order (odd faces) fall back to even spacing.
  auto lines = [](const std::array<int, 9>& at, const std::array<float, 9>& pos, int n) {
    std::vector<float> out(std::size_t(n + 1));
    bool ordered = true;
    for (std::size_t a = 0; a + 1 < 9; ++a) ordered = ordered && pos[a + 1] > pos[a];
    for (int i = 0; i <= n; ++i) {
      const float t = static_cast<float>(i) / static_cast<float>(n);
      out[std::size_t(i)] = pos[0] + t * (pos[8] - pos[0]);
    }
    if (!ordered) return out;
    for (std::size_t a = 0; a + 1 < 9; ++a)
      for (int i = at[a]; i <= at[a + 1]; ++i)
        out[std::size_t(i)] = pos[a] + static_cast<float>(i - at[a]) /
                                           static_cast<float>(at[a + 1] - at[a]) *
                                           (pos[a + 1] - pos[a]);
    return out;
  };
  plan.line_x = lines(plan.col, cx, cols);
  plan.line_y = lines(plan.row, ry, rows);
  plan.line_x.back() = R.x1;  // exact ends
  plan.line_y.back() = R.y1;
  return plan;
}

std::array<std::array<int, 2>, kFeaturePointCount> feature_slots(const MouthLayoutPlan& pl) {
  std::array<std::array<int, 2>, kFeaturePointCount> s{};
  for (auto& v : s) v = {-1, -1};
  auto set = [&](FP f, int c, int r) {
    s[static_cast<std::size_t>(f)] = {pl.col[std::size_t(c)], pl.row[std::size_t(r)]};
  };
  set(FP::MouthLeft, kColCornerL, kRowSeam);
  set(FP::MouthRight, kColCornerR, kRowSeam);
  set(FP::UpperLipTop, kColMid, kRowUT);
  set(FP::UpperLipBottom, kColMid, kRowUB);
  set(FP::LowerLipTop, kColMid, kRowLT);
  set(FP::LowerLipBottom, kColMid, kRowLB);
  set(FP::LowerLipLeft, kColLowerL, kRowLB);
  set(FP::LowerLipRight, kColLowerR, kRowLB);
  set(FP::JawLeft, kColJawL, kRowJaw);
  set(FP::JawRight, kColJawR, kRowJaw);
  set(FP::Chin, kColMid, kRowChin);
  return s;
}

bool layout_mouth(const FaceModel& face, RectF /*region: the ring is in the plan*/,
                  const MouthLayoutPlan& pl, std::vector<std::vector<Vec2>>& out) {
  const int mc = pl.cols, mr = pl.rows, stride = mc + 1;
  const int count = (mc + 1) * (mr + 1);
  auto id = [&](int i, int j) { return j * stride + i; };
  // Fixed nodes: the ring, the lip block, the jaw and chin slots. The same for every key, so
  // the harmonic system is factorised once.
  std::vector<char> fixed(std::size_t(count), 0);
  for (int j = 0; j <= mr; ++j)
    for (int i = 0; i <= mc; ++i)
      if (i == 0 || j == 0 || i == mc || j == mr) fixed[std::size_t(id(i, j))] = 1;
  const int c0 = pl.col[kColCornerL], c1 = pl.col[kColCornerR];
  const int r0 = pl.row[kRowUT], r1 = pl.row[kRowLB];
  for (int j = r0; j <= r1; ++j)
    for (int i = c0; i <= c1; ++i) fixed[std::size_t(id(i, j))] = 1;
  const auto slots = feature_slots(pl);
  for (FP f : {FP::Chin, FP::JawLeft, FP::JawRight})
    fixed[std::size_t(id(slots[std::size_t(f)][0], slots[std::size_t(f)][1]))] = 1;
  std::vector<int> unknown(std::size_t(count), -1);
  int nu = 0;
  for (int n = 0; n < count; ++n)
    if (!fixed[std::size_t(n)]) unknown[std::size_t(n)] = nu++;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  if (nu > 0) {
    std::vector<Eigen::Triplet<double>> t;
    for (int j = 1; j < mr; ++j)
      for (int i = 1; i < mc; ++i) {
        const int u = unknown[std::size_t(id(i, j))];
        if (u < 0) continue;
        t.emplace_back(u, u, 4.0);
        for (const int nb : {id(i - 1, j), id(i + 1, j), id(i, j - 1), id(i, j + 1)})
          if (unknown[std::size_t(nb)] >= 0) t.emplace_back(u, unknown[std::size_t(nb)], -1.0);
      }
    Eigen::SparseMatrix<double> a(nu, nu);
    a.setFromTriplets(t.begin(), t.end());
    solver.compute(a);
    if (solver.info() != Eigen::Success) return false;
  }
  // The rows converging at a mouth corner stay this far apart there (4 px at 512): closer,
  // the thin triangles fold when a corner moves far (rounded W/UW <-> spread IY of the
  // default face); the corner point itself is still a node.
  const float eps = std::max(0.25f, 0.008f * static_cast<float>(face.height()));
  out.assign(face.keys.size(), std::vector<Vec2>(std::size_t(count)));
  for (std::size_t k = 0; k < face.keys.size(); ++k) {
    const FeaturePoints& p = face.keys[k].points;
    std::vector<Vec2>& g = out[k];
    for (int j = 0; j <= mr; ++j)
      for (int i = 0; i <= mc; ++i)
        g[std::size_t(id(i, j))] = {pl.line_x[std::size_t(i)], pl.line_y[std::size_t(j)]};
    // The lip block: the anchor rows along the lip contours, rows between them spread evenly.
    const Vec2 cl = pt(p, FP::MouthLeft), cr = pt(p, FP::MouthRight);
    const Vec2 ll = pt(p, FP::LowerLipLeft), lr = pt(p, FP::LowerLipRight);
    for (int r = kRowUT; r <= kRowLB; ++r) {
      const Vec2 mid = mid_point(p, r);
      const float off = eps * static_cast<float>(r - kRowSeam);
      // x along the row: piecewise linear in the column index through the anchor columns.
      const int ac[5] = {pl.col[kColCornerL], pl.col[kColLowerL], pl.col[kColMid],
                         pl.col[kColLowerR], pl.col[kColCornerR]};
      const float ax[5] = {cl.x, ll.x, mid.x, lr.x, cr.x};
      // y along the row: through the corners and the mid-line point; the outer lower lip also
      // through its two side points.
      const Vec2 ys[5] = {
          {cl.x, cl.y + off}, {ll.x, ll.y}, {mid.x, mid.y}, {lr.x, lr.y}, {cr.x, cr.y + off}};
      const Vec2 ys3[3] = {ys[0], ys[2], ys[4]};
      const int jr = pl.row[std::size_t(r)];
      for (int s = 0; s < 4; ++s)
        for (int i = ac[s]; i <= ac[s + 1]; ++i) {
          const float t = ac[s + 1] > ac[s] ? static_cast<float>(i - ac[s]) /
                                                  static_cast<float>(ac[s + 1] - ac[s])
                                            : 0.0f;
          const float x = ax[s] + t * (ax[s + 1] - ax[s]);
          const float y = r == kRowLB ? piecewise(ys, 5, x) : piecewise(ys3, 3, x);
          g[std::size_t(id(i, jr))] = {x, y};
        }
    }
    for (int r = kRowUT; r < kRowLB; ++r) {
      const int ja = pl.row[std::size_t(r)], jb = pl.row[std::size_t(r + 1)];
      for (int j = ja + 1; j < jb; ++j)
        for (int i = c0; i <= c1; ++i)
          g[std::size_t(id(i, j))] = lerp(g[std::size_t(id(i, ja))], g[std::size_t(id(i, jb))],
                                          static_cast<float>(j - ja) / static_cast<float>(jb - ja));
    }
    for (FP f : {FP::Chin, FP::JawLeft, FP::JawRight})
      g[std::size_t(id(slots[std::size_t(f)][0], slots[std::size_t(f)][1]))] = pt(p, f);
    if (nu == 0) continue;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 2);
    for (int j = 1; j < mr; ++j)
      for (int i = 1; i < mc; ++i) {
        const int u = unknown[std::size_t(id(i, j))];
        if (u < 0) continue;
        for (const int nb : {id(i - 1, j), id(i + 1, j), id(i, j - 1), id(i, j + 1)})
          if (unknown[std::size_t(nb)] < 0) {
            rhs(u, 0) += g[std::size_t(nb)].x;
            rhs(u, 1) += g[std::size_t(nb)].y;
          }
      }
    const Eigen::MatrixXd sol = solver.solve(rhs);
    if (!sol.allFinite()) return false;
    for (int n = 0; n < count; ++n)
      if (const int u = unknown[std::size_t(n)]; u >= 0)
        g[std::size_t(n)] = {static_cast<float>(sol(u, 0)), static_cast<float>(sol(u, 1))};
  }
  return true;
}

}  // namespace talkface::core::detail
