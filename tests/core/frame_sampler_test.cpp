#include "talkface/core/warp/frame_sampler.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "talkface/core/warp/fold_check.hpp"
#include "warp_fixture.hpp"

// GCC sees malloc/free behind the replaced operators and warns of a mismatch that is not one.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

// A counting allocator for this test binary: every operator new goes through here, so a test
// can show that a stretch of code allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace talkface::core {
namespace {

TEST(FrameSamplerTest, PerFramePathAllocatesNothing) {
  const DisplacementBank& bank = test::basic_bank();
  FrameSampler sampler(bank);
  FrameGeometry g(bank.node_count());
  FrameDescription d;
  const long before = g_allocations.load();
  long sum = 0;
  for (int f = 0; f < 2000; ++f) {
    const FrameState s{std::uint16_t(f % 4), std::uint16_t((f / 4) % 4), std::uint16_t((f * 97) % 32769)};
    if (sampler.sample(s, d, g)) sum += g.positions[0][100];
    BlendState b;
    b.count = 3;
    b.keys[0] = {0, 10000};
    b.keys[1] = {1, std::uint16_t(f * 7 % 20000)};
    b.keys[2] = {3, 5000};
    if (sampler.describe(b, d)) sampler.positions(d, g);
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_NE(sum, 0);
  // The counter does count: a vector allocates.
  std::vector<int>* v = new std::vector<int>(10);
  EXPECT_GT(g_allocations.load(), after);
  delete v;
}

struct EndCase {
  std::uint16_t c;
  int passes;
  int at_rest_pass;  // the pass whose key is drawn undeformed
};

TEST(FrameSamplerTest, EndsOfATransitionAreTheKeysThemselves) {
  const DisplacementBank& bank = test::basic_bank();
  FrameSampler sampler(bank);
  FrameGeometry g(bank.node_count());
  FrameDescription d;
  const std::vector<EndCase> cases{{0, 1, 0}, {32768, 1, 0}, {16384, 2, -1}};
  for (const EndCase& c : cases) {
    ASSERT_TRUE(sampler.sample({0, 1, c.c}, d, g));
    ASSERT_EQ(d.pass_count, c.passes) << c.c;
    int total = 0;
    for (int p = 0; p < d.pass_count; ++p) total += d.passes[p].blend_q15;
    EXPECT_EQ(total, kQ15One);
    if (c.at_rest_pass >= 0) {
      const int key = c.c == 0 ? 0 : 1;
      EXPECT_EQ(d.passes[0].key, key);
      // The pass at rest is its key's own layout, exactly.
      for (std::size_t i = 0; i < bank.rest(key).size(); ++i)
        ASSERT_EQ(g.positions[0][i], bank.rest(key)[i]);
    }
  }
}

// Fixed point against the float reference: rest + c * D(A->B) and rest + (1-c) * D(B->A),
// within 1/16 px for every transition and a sweep of c.
TEST(FrameSamplerTest, FixedPositionsAgreeWithFloatPath) {
  const FaceModel& face = test::basic_face();
  const FaceMesh& mesh = test::basic_mesh();
  const DisplacementBank& bank = test::basic_bank();
  FrameSampler sampler(bank);
  FrameGeometry g(bank.node_count());
  FrameDescription d;
  float worst = 0;
  for (const auto& [a, b] : test::ordered_pairs()) {
    const auto dab = pair_displacements(face, mesh, a, b, WarpSettings{}).value();
    const auto dba = pair_displacements(face, mesh, b, a, WarpSettings{}).value();
    for (int ci = 1; ci < 16; ++ci) {
      const float c = float(ci) / 16;
      ASSERT_TRUE(sampler.sample({std::uint16_t(a), std::uint16_t(b), std::uint16_t(ci * 2048)}, d, g));
      ASSERT_EQ(d.pass_count, 2);
      ASSERT_EQ(d.passes[0].key, a);
      for (int n = 0; n < mesh.node_count(); ++n) {
        const Vec2 ra = mesh.rest(a)[std::size_t(n)], rb = mesh.rest(b)[std::size_t(n)];
        const float ax = ra.x + c * dab[std::size_t(n)].x, ay = ra.y + c * dab[std::size_t(n)].y;
        const float bx = rb.x + (1 - c) * dba[std::size_t(n)].x, by = rb.y + (1 - c) * dba[std::size_t(n)].y;
        worst = std::max({worst, std::abs(from_q4(g.positions[0][std::size_t(2 * n)]) - ax),
                          std::abs(from_q4(g.positions[0][std::size_t(2 * n + 1)]) - ay),
                          std::abs(from_q4(g.positions[1][std::size_t(2 * n)]) - bx),
                          std::abs(from_q4(g.positions[1][std::size_t(2 * n + 1)]) - by)});
      }
    }
  }
  EXPECT_LE(worst, 1.0f / 16);
}

struct BlendCase {
  const char* name;
  BlendState state;
  bool ok;
  int passes;
};

TEST(FrameSamplerTest, GeneralBlendIsNormalisedAndChecked) {
  const DisplacementBank& bank = test::basic_bank();
  FrameSampler sampler(bank);
  auto bs = [](std::initializer_list<KeyWeight> kw) {
    BlendState b;
    for (const KeyWeight& k : kw) b.keys[b.count++] = k;
    return b;
  };
  const std::vector<BlendCase> cases{
      {"four keys", bs({{0, 8000}, {1, 8000}, {2, 8000}, {3, 8768}}), true, 4},
      {"unnormalised", bs({{0, 1}, {1, 3}}), true, 2},
      {"same key twice merges", bs({{2, 20000}, {2, 20000}}), true, 1},
      {"zero weight dropped", bs({{0, 0}, {1, 5}}), true, 1},
      {"all zero", bs({{0, 0}, {1, 0}}), false, 0},
      {"key out of range", bs({{0, 100}, {9, 100}}), false, 0},
      {"empty", BlendState{}, false, 0},
  };
  std::uint32_t refused = 0;
  for (const BlendCase& c : cases) {
    FrameDescription d;
    EXPECT_EQ(sampler.describe(c.state, d), c.ok) << c.name;
    if (!c.ok) {
      EXPECT_EQ(sampler.failures(), ++refused) << c.name;
      continue;
    }
    EXPECT_EQ(d.pass_count, c.passes) << c.name;
    int total = 0;
    for (int p = 0; p < d.pass_count; ++p) {
      total += d.passes[p].blend_q15;
      EXPECT_EQ(d.passes[p].term_count, d.pass_count - 1) << c.name;
    }
    EXPECT_EQ(total, kQ15One) << c.name;
  }
  FrameDescription d;
  EXPECT_FALSE(sampler.describe(FrameState{0, 1, 40000}, d));
}

}  // namespace
}  // namespace talkface::core
