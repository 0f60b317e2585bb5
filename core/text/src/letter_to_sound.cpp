#include "talkface/core/text/letter_to_sound.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <string>

#include "talkface/core/text/lts_model_format.hpp"

namespace talkface::core {

namespace fmt = lts_format;

/// The loaded model: the graphone table and the n-gram trie of lts_model_format.hpp, re-laid
/// for decoding. Each node is one 16-byte record, so that scoring touches one cache line per
/// trie node instead of one per array.
struct LetterToSound::Model {
  struct Node {
    std::uint32_t
        child_begin;  // first child; children are [child_begin, child_begin + child_count)
    /// For a node with children: its suffix link (the history minus its oldest graphone), the
    /// backoff target. For a leaf: the longest suffix that has children, i.e. the decoder state
    /// after this n-gram (a leaf is never a history).
    std::uint32_t link;
    std::uint16_t token, cost, backoff, child_count;
  };
  static constexpr std::uint32_t kLinearChildren = 8;  // up to this many: scanned, else bisected

  std::uint32_t order = 0;
  std::vector<std::array<std::uint8_t, 4>> graphones;
  std::vector<Node> nodes;
  std::vector<std::uint32_t> root_child;  // unigram node of each graphone, 0 if none
  std::uint32_t start_state = 0;          // the state after <s>
  // Graphones by letter chunk: the file lists graphones sorted by their letters (checked at
  // load), so chunk c = letter1 * 28 + letter2 owns the ids [chunk_begin[c], chunk_begin[c + 1]),
  // and the children of a trie node that fit a chunk are one contiguous run of its children.
  std::vector<std::uint16_t> chunk_begin;

  /// The first child of `p` whose token is >= tok (or its end).
  std::uint32_t lower_child(const Node& p, std::uint32_t tok) const {
    std::uint32_t c = p.child_begin;
    if (p.child_count <= kLinearChildren) {
      const std::uint32_t end = c + p.child_count;
      while (c < end && nodes[c].token < tok) ++c;
      return c;
    }
    for (std::uint32_t count = p.child_count; count > 0;) {
      const std::uint32_t half = count / 2;
      if (nodes[c + half].token < tok) {
        c += half + 1;
        count -= half + 1;
      } else {
        count = half;
      }
    }
    return c;
  }
  /// The child of `node` with `tok`, or 0 (the root is never a child).
  std::uint32_t child(std::uint32_t node, std::uint16_t tok) const {
    if (node == 0) return tok < root_child.size() ? root_child[tok] : 0;
    const Node& p = nodes[node];
    const std::uint32_t c = lower_child(p, tok);
    return c < p.child_begin + p.child_count && nodes[c].token == tok ? c : 0;
  }
  /// The decoder state after reaching node `c`.
  std::uint32_t state_after(std::uint32_t c) const {
    return nodes[c].child_count != 0 ? c : nodes[c].link;
  }
};

namespace {

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& b) : b_(b) {}
  std::uint32_t u32(std::size_t at) const {
    return static_cast<std::uint32_t>(b_[at]) | static_cast<std::uint32_t>(b_[at + 1]) << 8 |
           static_cast<std::uint32_t>(b_[at + 2]) << 16 |
           static_cast<std::uint32_t>(b_[at + 3]) << 24;
  }
  std::uint16_t u16(std::size_t at) const {
    return static_cast<std::uint16_t>(b_[at] | b_[at + 1] << 8);
  }

 private:
  const std::vector<std::uint8_t>& b_;
};

Error fail(std::string_view name, std::string_view why) {
  std::string m(name);
  m += ": ";
  m += why;
  return Error{std::move(m)};
}

// A hypothesis of the beam search; `parent` is the flat index (position * kBeam + slot) of
// the hypothesis it extends, -1 for the start.
struct Hyp {
  std::uint32_t state;
  std::uint32_t cost;
  std::int32_t parent;
  std::uint16_t graphone;
};
constexpr std::uint16_t kSkip = 0xFFFF;  // a letter no graphone covers: read as silent
constexpr std::uint32_t kSkipCost = 8 * 4096;
constexpr std::uint32_t kBeam = 16;      // hypotheses kept per letter position
constexpr std::size_t kShortWord = 32;   // letters decoded without touching the heap
constexpr std::uint32_t kMaxChunk = 64;  // graphones of one letter chunk: one bit each in a u64

/// The kBeam cheapest distinct states reaching one letter position, filled as hypotheses
/// arrive. Keeping only the best per state and the kBeam best states is the same as keeping
/// everything and pruning afterwards, because a state's cost only ever goes down and the worst
/// kept cost never goes up; it lets a candidate be rejected before its next state is known.
class Beam {
 public:
  /// Costs at or above this cannot enter.
  std::uint32_t bound() const { return count_ < kBeam ? UINT32_MAX : worst_cost_; }
  void offer(Hyp* slots, const Hyp& h) {
    for (std::uint32_t j = 0; j < count_; ++j)
      if (slots[j].state == h.state) {
        if (h.cost < slots[j].cost) {
          slots[j] = h;
          if (j == worst_) find_worst(slots);
        }
        return;
      }
    if (count_ < kBeam) {
      if (count_ == 0 || h.cost > worst_cost_) {
        worst_ = count_;
        worst_cost_ = h.cost;
      }
      slots[count_++] = h;
    } else if (h.cost < worst_cost_) {
      slots[worst_] = h;
      find_worst(slots);
    }
  }
  std::uint32_t size() const { return count_; }

 private:
  void find_worst(const Hyp* slots) {
    worst_ = 0;
    for (std::uint32_t j = 1; j < count_; ++j)
      if (slots[j].cost > slots[worst_].cost) worst_ = j;
    worst_cost_ = slots[worst_].cost;
  }
  std::uint32_t count_ = 0, worst_ = 0, worst_cost_ = 0;
};

}  // namespace

Result<LetterToSound> LetterToSound::from_bytes(std::vector<std::uint8_t> bytes,
                                                std::string_view name) {
  if (bytes.empty()) return fail(name, "empty letter-to-sound model");
  if (bytes.size() < fmt::kHeaderSize + 4) return fail(name, "truncated header");
  if (std::memcmp(bytes.data(), fmt::kMagic, sizeof fmt::kMagic) != 0)
    return fail(name, "bad magic (not a letter-to-sound model)");
  const Reader r(bytes);
  if (r.u32(8) != fmt::kVersion)
    return fail(name, "unsupported version " + std::to_string(r.u32(8)));
  const std::uint32_t order = r.u32(12), g_count = r.u32(16), n_count = r.u32(20);
  if (order < 1 || order > fmt::kMaxOrder) return fail(name, "order out of range");
  if (g_count < 3 || g_count > 0xFFFF) return fail(name, "graphone count out of range");
  if (n_count < 2 || n_count > (1u << 28)) return fail(name, "node count out of range");
  if (r.u32(24) != 4096 || r.u32(28) != 0) return fail(name, "unexpected cost scale or flags");
  const std::size_t g_at = fmt::kHeaderSize, tok_at = g_at + 4ull * g_count;
  const std::size_t cost_at = tok_at + 2ull * n_count, bow_at = cost_at + 2ull * n_count;
  const std::size_t cb_at = bow_at + 2ull * n_count, sum_at = cb_at + 4ull * (n_count + 1);
  if (bytes.size() != sum_at + 4)
    return fail(name, "size " + std::to_string(bytes.size()) +
                          " does not match its header (expected " + std::to_string(sum_at + 4) +
                          ")");
  if (fmt::fnv1a32(bytes.data(), sum_at) != r.u32(sum_at)) return fail(name, "checksum mismatch");

  auto m = std::make_unique<Model>();
  m->order = order;
  m->graphones.resize(g_count);
  for (std::uint32_t g = 0; g < g_count; ++g) {
    auto& x = m->graphones[g];
    for (int i = 0; i < 4; ++i) x[i] = bytes[g_at + 4 * g + i];
    const bool special = g < 2;
    const bool letters_ok =
        special ? (x[0] == 0 && x[1] == 0)
                : (x[0] >= 1 && x[0] <= fmt::kLetterCount && x[1] <= fmt::kLetterCount);
    const bool phones_ok = x[2] <= kPhonemeCount && x[3] <= kPhonemeCount &&
                           (x[3] == 0 || x[2] != 0) && (!special || x[2] == 0);
    if (!letters_ok || !phones_ok)
      return fail(name, "graphone " + std::to_string(g) + " out of range");
  }
  std::vector<std::uint32_t> child_begin(n_count + 1);
  for (std::uint32_t i = 0; i <= n_count; ++i) child_begin[i] = r.u32(cb_at + 4ull * i);
  m->nodes.resize(n_count);
  for (std::uint32_t i = 0; i < n_count; ++i)
    m->nodes[i] = {
        0, 0, r.u16(tok_at + 2ull * i), r.u16(cost_at + 2ull * i), r.u16(bow_at + 2ull * i), 0};

  // The children ranges must tile nodes 1..N-1 in order, each after its parent, so that the
  // trie is a tree walked by increasing index (no loops, no reads out of bounds).
  if (child_begin[0] != 1 || child_begin[n_count] != n_count)
    return fail(name, "trie child ranges do not cover the nodes");
  std::vector<std::uint32_t> parent(n_count, 0);
  std::vector<std::uint8_t> depth(n_count, 0);
  for (std::uint32_t i = 0; i < n_count; ++i) {
    const std::uint32_t b = child_begin[i], e = child_begin[i + 1];
    if (e < b) return fail(name, "trie child ranges out of order at node " + std::to_string(i));
    if (b == e) continue;
    if (b <= i) return fail(name, "trie node " + std::to_string(i) + " has children before it");
    if (depth[i] >= order) return fail(name, "trie deeper than the model order");
    for (std::uint32_t c = b; c < e; ++c) {
      if (m->nodes[c].token >= g_count)
        return fail(name, "trie token out of range at node " + std::to_string(c));
      if (c > b && m->nodes[c].token <= m->nodes[c - 1].token)
        return fail(name, "trie children not sorted");
      parent[c] = i;
      depth[c] = static_cast<std::uint8_t>(depth[i] + 1);
    }
    // Sorted distinct tokens below g_count <= 0xFFFF: the count fits in 16 bits.
    m->nodes[i].child_begin = b;
    m->nodes[i].child_count = static_cast<std::uint16_t>(e - b);
  }
  m->root_child.assign(g_count, 0);
  for (std::uint32_t c = child_begin[0]; c < child_begin[1]; ++c)
    m->root_child[m->nodes[c].token] = c;
  // Suffix links: the node of "t2..tk" for the node of "t1..tk". A backoff model without them
  // cannot back off, so a missing one is an error, not a silent zero. Nodes are breadth first,
  // so a suffix (one graphone shorter) comes before its node and its own link is final.
  for (std::uint32_t c = 1; c < n_count; ++c) {
    if (parent[c] == 0) continue;
    const std::uint32_t p = parent[c];
    // The parent has children, so its link is its plain suffix.
    const std::uint32_t s = m->child(m->nodes[p].link, m->nodes[c].token);
    if (s == 0) return fail(name, "trie lacks the backoff n-gram of node " + std::to_string(c));
    m->nodes[c].link = s;
  }
  // A leaf is never a state: link it straight to the longest suffix that has children. The
  // suffix of a history is a history (its backoff n-grams exist), so links of histories stay.
  for (std::uint32_t c = 1; c < n_count; ++c)
    if (m->nodes[c].child_count == 0) m->nodes[c].link = m->state_after(m->nodes[c].link);
  m->start_state = m->child(0, static_cast<std::uint16_t>(fmt::kStartToken));
  if (m->start_state == 0) return fail(name, "no start-of-word history");
  m->start_state = m->state_after(m->start_state);

  // Graphones by letter chunk, for the search to expand.
  constexpr std::uint32_t kChunks = 28 * 28;
  m->chunk_begin.assign(kChunks + 1, static_cast<std::uint16_t>(g_count));
  for (std::uint32_t g = g_count; g-- > 2;)
    m->chunk_begin[m->graphones[g][0] * 28u + m->graphones[g][1]] = static_cast<std::uint16_t>(g);
  for (std::uint32_t c = kChunks; c-- > 0;)
    m->chunk_begin[c] = std::min(m->chunk_begin[c], m->chunk_begin[c + 1]);
  for (std::uint32_t g = 3; g < g_count; ++g) {
    const auto& x = m->graphones[g - 1];
    const auto& y = m->graphones[g];
    if (x[0] * 28u + x[1] > y[0] * 28u + y[1])
      return fail(name, "graphones not sorted by their letters");
  }
  for (std::uint32_t c = 0; c < kChunks; ++c)
    if (static_cast<std::uint32_t>(m->chunk_begin[c + 1] - m->chunk_begin[c]) > kMaxChunk)
      return fail(name,
                  "more than " + std::to_string(kMaxChunk) + " graphones share their letters");
  return LetterToSound(std::move(m));
}

std::vector<Phoneme> LetterToSound::pronounce(std::string_view word) const {
  const Model& m = *model_;
  std::vector<Phoneme> out;
  std::size_t n = 0;
  for (char c : word) n += fmt::letter_code(c) != 0;
  if (n == 0) return out;

  // Scratch on the stack for ordinary words; only very long ones allocate.
  std::array<std::uint8_t, kShortWord> letters_small;
  std::array<Hyp, (kShortWord + 1) * kBeam> hyps_small;
  std::array<Beam, kShortWord + 1> beams_small{};
  std::vector<std::uint8_t> letters_big;
  std::vector<Hyp> hyps_big;
  std::vector<Beam> beams_big;
  std::uint8_t* letters = letters_small.data();
  Hyp* hyps = hyps_small.data();
  Beam* beams = beams_small.data();
  if (n > kShortWord) {
    letters_big.resize(n);
    hyps_big.resize((n + 1) * kBeam);
    beams_big.resize(n + 1);
    letters = letters_big.data();
    hyps = hyps_big.data();
    beams = beams_big.data();
  }
  std::size_t k = 0;
  for (char c : word)
    if (int code = fmt::letter_code(c)) letters[k++] = static_cast<std::uint8_t>(code);

  // Beam search over graphone sequences: hypotheses at letter position i have consumed i
  // letters; equal histories recombine (Viterbi), the best kBeam survive each position.
  beams[0].offer(hyps, {m.start_state, 0, -1, kSkip});
  struct Level {
    std::uint32_t node, backoff;  // a history on the backoff path and the backoff cost to reach it
  };
  std::array<Level, fmt::kMaxOrder + 1> path;
  const Model::Node* nodes = m.nodes.data();
  const std::uint32_t* root_child = m.root_child.data();
  for (std::size_t i = 0; i < n; ++i) {
    Hyp* here = hyps + i * kBeam;
    // Cheapest first: they set the bounds of the next positions early.
    std::sort(here, here + beams[i].size(),
              [](const Hyp& a, const Hyp& b) { return a.cost < b.cost; });
    for (std::uint32_t j = 0; j < beams[i].size(); ++j) {
      const Hyp h = here[j];
      const auto from = static_cast<std::int32_t>(i * kBeam + j);
      // The backoff path of this history, shared by every graphone tried after it.
      std::size_t levels = 0;
      for (std::uint32_t node = h.state, bow = 0;; node = nodes[node].link) {
        path[levels++] = {node, bow};
        if (node == 0) break;
        bow += nodes[node].backoff;
      }
      for (std::size_t len = 1; len <= 2 && i + len <= n; ++len) {
        Beam& to = beams[i + len];
        Hyp* to_slots = hyps + (i + len) * kBeam;
        const std::uint32_t chunk = letters[i] * 28u + (len == 2 ? letters[i + 1] : 0u);
        const std::uint32_t lo = m.chunk_begin[chunk], hi = m.chunk_begin[chunk + 1];
        if (lo == hi) {
          if (len == 1) to.offer(to_slots, {h.state, h.cost + kSkipCost, from, kSkip});
          continue;
        }
        // Each graphone of the chunk is scored at the longest history on the path that has it
        // as a child: walk down the path, taking at each history its children in [lo, hi) not
        // taken before. Backing off only adds cost, so the walk stops once the beam is out of
        // reach.
        std::uint64_t open =
            hi - lo == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << (hi - lo)) - 1;
        for (std::size_t l = 0; l < levels && open != 0; ++l) {
          const std::uint32_t base = h.cost + path[l].backoff;
          if (base >= to.bound()) break;
          const std::uint32_t node = path[l].node;
          if (node == 0) {
            for (; open != 0; open &= open - 1) {
              const auto g = static_cast<std::uint16_t>(
                  lo + static_cast<std::uint32_t>(std::countr_zero(open)));
              const std::uint32_t c = root_child[g];
              // A graphone that is not even a unigram (the trie lacks it) gets the maximum cost.
              const std::uint32_t cost = base + (c != 0 ? nodes[c].cost : fmt::kMaxCost);
              if (cost < to.bound())
                to.offer(to_slots, {c != 0 ? m.state_after(c) : 0, cost, from, g});
            }
            break;
          }
          const Model::Node& p = nodes[node];
          const std::uint32_t end = p.child_begin + p.child_count;
          for (std::uint32_t c = m.lower_child(p, lo); c < end && nodes[c].token < hi; ++c) {
            const std::uint64_t bit = std::uint64_t{1} << (nodes[c].token - lo);
            if ((open & bit) == 0) continue;
            open &= ~bit;
            const std::uint32_t cost = base + nodes[c].cost;
            if (cost < to.bound())
              to.offer(to_slots, {m.state_after(c), cost, from, nodes[c].token});
          }
        }
      }
    }
  }
  // Close the word with </s>.
  std::int32_t best = -1;
  std::uint32_t best_cost = UINT32_MAX;
  for (std::uint32_t j = 0; j < beams[n].size(); ++j) {
    const Hyp& h = hyps[n * kBeam + j];
    std::uint32_t cost = h.cost;
    for (std::uint32_t node = h.state;; node = m.nodes[node].link) {
      if (const std::uint32_t c = m.child(node, static_cast<std::uint16_t>(fmt::kEndToken))) {
        cost += m.nodes[c].cost;
        break;
      }
      if (node == 0) {
        cost += fmt::kMaxCost;
        break;
      }
      cost += m.nodes[node].backoff;
    }
    if (cost < best_cost) {
      best = static_cast<std::int32_t>(n * kBeam + j);
      best_cost = cost;
    }
  }
  for (std::int32_t h = best; h >= 0 && hyps[h].parent >= 0; h = hyps[h].parent) {
    const std::uint16_t g = hyps[h].graphone;
    if (g == kSkip) continue;
    const auto& x = m.graphones[g];
    if (x[3] != 0) out.push_back(static_cast<Phoneme>(x[3] - 1));
    if (x[2] != 0) out.push_back(static_cast<Phoneme>(x[2] - 1));
  }
  std::reverse(out.begin(), out.end());
  return out;
}

LetterToSound::LetterToSound(std::unique_ptr<Model> model) : model_(std::move(model)) {}
LetterToSound::LetterToSound(LetterToSound&&) noexcept = default;
LetterToSound& LetterToSound::operator=(LetterToSound&&) noexcept = default;
LetterToSound::~LetterToSound() = default;

}  // namespace talkface::core
