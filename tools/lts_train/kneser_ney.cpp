#include "kneser_ney.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "talkface/core/text/lts_model_format.hpp"

namespace talkface::lts_train {
namespace {

namespace layout = core::lts_format;
constexpr int kMax = static_cast<int>(layout::kMaxOrder);
using Key = std::array<std::uint16_t, kMax>;  // unused tail positions are 0

struct Entry {
  Key t{};
  std::uint32_t raw = 0;  // times seen
  std::uint32_t cnt = 0;  // the count KN uses: raw at the top order, else continuation
  double prob = 0.0;
  double bow = 1.0;
  bool keep = true;
};

Key shifted(const Key& k, int len) {  // drops the oldest token of a len-gram
  Key s{};
  for (int i = 1; i < len; ++i) s[i - 1] = k[i];
  return s;
}
Key prefix(const Key& k, int len) {  // drops the newest token of a len-gram
  Key s = k;
  s[len - 1] = 0;
  return s;
}

std::size_t find(const std::vector<Entry>& level, const Key& k) {
  auto it = std::lower_bound(level.begin(), level.end(), k,
                             [](const Entry& e, const Key& key) { return e.t < key; });
  if (it == level.end() || it->t != k) throw std::logic_error("kneser_ney: missing lower n-gram");
  return static_cast<std::size_t>(it - level.begin());
}

std::vector<Entry> count_order(const std::vector<std::vector<std::uint16_t>>& seqs, int k) {
  std::vector<Key> grams;
  std::vector<std::uint16_t> s;
  for (const auto& g : seqs) {
    s.assign(1, static_cast<std::uint16_t>(layout::kStartToken));
    s.insert(s.end(), g.begin(), g.end());
    s.push_back(static_cast<std::uint16_t>(layout::kEndToken));
    for (std::size_t e = static_cast<std::size_t>(k) - 1; e < s.size(); ++e) {
      if (e == 0 && k == 1) continue;  // <s> as a unigram is added once below
      Key key{};
      for (int i = 0; i < k; ++i) key[i] = s[e + 1 - k + i];
      grams.push_back(key);
    }
  }
  if (k == 1) grams.push_back(Key{static_cast<std::uint16_t>(layout::kStartToken)});
  std::sort(grams.begin(), grams.end());
  std::vector<Entry> level;
  for (const Key& g : grams) {
    if (level.empty() || level.back().t != g) level.push_back(Entry{g});
    ++level.back().raw;
  }
  if (k == 1) level[find(level, Key{static_cast<std::uint16_t>(layout::kStartToken)})].raw =
      static_cast<std::uint32_t>(seqs.size());
  return level;
}

std::array<double, 4> discounts(const std::vector<Entry>& level) {
  double n[5] = {0, 0, 0, 0, 0};
  for (const Entry& e : level)
    if (e.cnt >= 1 && e.cnt <= 4) n[e.cnt] += 1;
  std::array<double, 4> d{0.0, 0.5, 1.0, 1.5};
  if (n[1] > 0 && n[2] > 0 && n[3] > 0 && n[4] > 0) {
    double y = n[1] / (n[1] + 2 * n[2]);
    d[1] = 1 - 2 * y * n[2] / n[1];
    d[2] = 2 - 3 * y * n[3] / n[2];
    d[3] = 3 - 4 * y * n[4] / n[3];
  }
  for (int i = 1; i <= 3; ++i) d[i] = std::clamp(d[i], 0.05, static_cast<double>(i));
  return d;
}

std::uint16_t to_cost(double p, double scale) {
  if (!(p > 0.0)) return layout::kMaxCost;
  double c = std::round(-std::log10(p) * scale);
  return static_cast<std::uint16_t>(std::clamp(c, 0.0, static_cast<double>(layout::kMaxCost)));
}

}  // namespace

NgramTrie train_kneser_ney(const std::vector<std::vector<std::uint16_t>>& seqs,
                           std::uint32_t vocab, const NgramOptions& o) {
  const int n = o.order;
  if (n < 1 || n > kMax) throw std::invalid_argument("kneser_ney: order out of range");
  std::vector<std::vector<Entry>> lv(n + 1);
  for (int k = 1; k <= n; ++k) lv[k] = count_order(seqs, k);

  // Continuation counts: how many distinct graphones precede an n-gram. N-grams that begin
  // with <s> have no left context and keep their raw counts.
  for (int k = 1; k <= n; ++k)
    for (Entry& e : lv[k]) e.cnt = (k == n || e.t[0] == layout::kStartToken) ? e.raw : 0;
  for (int k = 1; k < n; ++k)
    for (const Entry& e : lv[k + 1])
      if (e.t[0] != layout::kStartToken) ++lv[k][find(lv[k], shifted(e.t, k + 1))].cnt;
  lv[1][find(lv[1], Key{static_cast<std::uint16_t>(layout::kStartToken)})].cnt = 0;

  // Interpolated probabilities, order by order.
  for (int k = 1; k <= n; ++k) {
    const auto d = discounts(lv[k]);
    auto& level = lv[k];
    for (std::size_t b = 0; b < level.size();) {
      std::size_t e = b;
      const Key ctx = prefix(level[b].t, k);
      double sum = 0.0, mass = 0.0;
      while (e < level.size() && prefix(level[e].t, k) == ctx) {
        sum += level[e].cnt;
        mass += d[std::min<std::uint32_t>(level[e].cnt, 3)] * (level[e].cnt > 0);
        ++e;
      }
      const double gamma = sum > 0 ? mass / sum : 1.0;
      for (std::size_t i = b; i < e; ++i) {
        Entry& x = level[i];
        const double lower = k == 1 ? 1.0 / (vocab - 1) : lv[k - 1][find(lv[k - 1], shifted(x.t, k))].prob;
        const double disc = x.cnt > 0 ? (x.cnt - d[std::min<std::uint32_t>(x.cnt, 3)]) / sum : 0.0;
        x.prob = std::max(disc, 0.0) + gamma * lower;
      }
      if (k >= 2) lv[k - 1][find(lv[k - 1], ctx)].bow = gamma;
      b = e;
    }
  }
  lv[1][find(lv[1], Key{static_cast<std::uint16_t>(layout::kStartToken)})].prob = 0.0;

  // Count pruning with non-decreasing thresholds, so that every kept n-gram keeps its prefix
  // (its history node) and its suffix (its backoff target).
  std::uint32_t threshold = 1;
  for (int k = 2; k <= n; ++k) {
    if (k < static_cast<int>(o.min_count.size())) threshold = std::max(threshold, o.min_count[k]);
    for (Entry& e : lv[k]) e.keep = e.raw >= threshold;
  }
  // Backoff weights renormalised over what was kept: bow(h) = (1 - sum p(w|h)) /
  // (1 - sum p(w|h')) over the kept n-grams h w.
  for (int k = 1; k < n; ++k) {
    for (Entry& e : lv[k]) e.bow = 1.0;
    const auto& up = lv[k + 1];
    for (std::size_t b = 0; b < up.size();) {
      std::size_t e = b;
      const Key ctx = prefix(up[b].t, k + 1);
      double num = 1.0, den = 1.0;
      bool any = false;
      while (e < up.size() && prefix(up[e].t, k + 1) == ctx) {
        if (up[e].keep) {
          any = true;
          num -= up[e].prob;
          den -= k == 1 ? lv[1][find(lv[1], shifted(up[e].t, 2))].prob
                        : lv[k][find(lv[k], shifted(up[e].t, k + 1))].prob;
        }
        ++e;
      }
      Entry& c = lv[k][find(lv[k], ctx)];
      if (any) c.bow = (num > 1e-12 && den > 1e-12) ? num / den : 1e-6;
      b = e;
    }
  }

  // Breadth-first trie: root, then each order's kept n-grams in lexicographic order, which
  // keeps every node's children contiguous and in the order of their parents.
  NgramTrie trie;
  trie.per_order.assign(n + 1, 0);
  std::vector<std::vector<const Entry*>> kept(n + 1);
  for (int k = 1; k <= n; ++k)
    for (const Entry& e : lv[k])
      if (e.keep) kept[k].push_back(&e);
  std::size_t total = 1;
  std::vector<std::size_t> offset(n + 2);
  for (int k = 1; k <= n; ++k) {
    offset[k] = total;
    total += kept[k].size();
    trie.per_order[k] = kept[k].size();
  }
  offset[n + 1] = total;
  trie.token.push_back(0);
  trie.cost.push_back(0);
  trie.backoff.push_back(0);
  trie.child_begin.push_back(1);
  for (int k = 1; k <= n; ++k) {
    std::size_t j = 0;
    for (const Entry* e : kept[k]) {
      trie.token.push_back(e->t[k - 1]);
      trie.cost.push_back(to_cost(e->prob, o.cost_scale));
      trie.child_begin.push_back(static_cast<std::uint32_t>(offset[k + 1] + j));
      std::size_t before = j;
      if (k < n)
        while (j < kept[k + 1].size() && prefix(kept[k + 1][j]->t, k + 1) == e->t) ++j;
      // A history without children is never a backoff state: its weight is 1.
      trie.backoff.push_back(j > before ? to_cost(e->bow, o.cost_scale) : 0);
    }
    if (k < n && j != kept[k + 1].size()) throw std::logic_error("kneser_ney: orphan n-gram");
  }
  trie.child_begin.push_back(static_cast<std::uint32_t>(total));
  return trie;
}

}  // namespace talkface::lts_train
