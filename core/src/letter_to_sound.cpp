#include "talkface/core/letter_to_sound.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "talkface/core/lts_model_format.hpp"

namespace talkface::core {

namespace fmt = lts_format;

/// The loaded model: the graphone table, the n-gram trie of lts_model_format.hpp, and two
/// indexes built at load: the suffix link of every node and the graphones of every letter chunk.
struct LetterToSound::Model {
  std::uint32_t order = 0;
  std::vector<std::array<std::uint8_t, 4>> graphones;
  std::vector<std::uint16_t> token, cost, backoff;
  std::vector<std::uint32_t> child_begin;  // node_count + 1
  std::vector<std::uint32_t> suffix;       // node of the history minus its oldest graphone
  std::uint32_t start_state = 0;           // the node of <s>
  // Graphones by letter chunk: chunk c = letter1 * 28 + letter2 owns
  // chunk_graphones[chunk_begin[c] .. chunk_begin[c + 1]).
  std::vector<std::uint32_t> chunk_begin;
  std::vector<std::uint16_t> chunk_graphones;

  /// The child of `node` with `tok`, or 0 (the root is never a child).
  std::uint32_t child(std::uint32_t node, std::uint16_t tok) const {
    const std::uint16_t* first = token.data() + child_begin[node];
    const std::uint16_t* last = token.data() + child_begin[node + 1];
    const std::uint16_t* it = std::lower_bound(first, last, tok);
    return (it != last && *it == tok) ? static_cast<std::uint32_t>(it - token.data()) : 0;
  }
  bool has_children(std::uint32_t node) const { return child_begin[node + 1] > child_begin[node]; }

  /// Cost of graphone `tok` after history `state` (backing off), and the history that follows.
  std::uint32_t score(std::uint32_t state, std::uint16_t tok, std::uint32_t& next) const {
    std::uint32_t total = 0;
    for (std::uint32_t node = state;;) {
      if (std::uint32_t c = child(node, tok)) {
        total += cost[c];
        // The next state is the longest suffix that is itself a history of some n-gram.
        while (c != 0 && !has_children(c)) c = suffix[c];
        next = c;
        return total;
      }
      if (node == 0) {  // not even a unigram: only reachable for graphones the trie lacks
        next = 0;
        return total + fmt::kMaxCost;
      }
      total += backoff[node];
      node = suffix[node];
    }
  }
};

namespace {

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& b) : b_(b) {}
  std::uint32_t u32(std::size_t at) const {
    return static_cast<std::uint32_t>(b_[at]) | static_cast<std::uint32_t>(b_[at + 1]) << 8 |
           static_cast<std::uint32_t>(b_[at + 2]) << 16 | static_cast<std::uint32_t>(b_[at + 3]) << 24;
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

// Hypotheses of the beam search; `parent` indexes the arena, -1 for the start.
struct Hyp {
  std::uint32_t state;
  std::uint32_t cost;
  std::int32_t parent;
  std::uint16_t graphone;
};
constexpr std::uint16_t kSkip = 0xFFFF;     // a letter no graphone covers: read as silent
constexpr std::uint32_t kSkipCost = 8 * 4096;
constexpr std::size_t kBeam = 16;           // hypotheses kept per letter position

}  // namespace

Result<LetterToSound> LetterToSound::from_bytes(std::vector<std::uint8_t> bytes, std::string_view name) {
  if (bytes.empty()) return fail(name, "empty letter-to-sound model");
  if (bytes.size() < fmt::kHeaderSize + 4) return fail(name, "truncated header");
  if (std::memcmp(bytes.data(), fmt::kMagic, sizeof fmt::kMagic) != 0)
    return fail(name, "bad magic (not a letter-to-sound model)");
  const Reader r(bytes);
  if (r.u32(8) != fmt::kVersion) return fail(name, "unsupported version " + std::to_string(r.u32(8)));
  const std::uint32_t order = r.u32(12), g_count = r.u32(16), n_count = r.u32(20);
  if (order < 1 || order > fmt::kMaxOrder) return fail(name, "order out of range");
  if (g_count < 3 || g_count > 0xFFFF) return fail(name, "graphone count out of range");
  if (n_count < 2 || n_count > (1u << 28)) return fail(name, "node count out of range");
  if (r.u32(24) != 4096 || r.u32(28) != 0) return fail(name, "unexpected cost scale or flags");
  const std::size_t g_at = fmt::kHeaderSize, tok_at = g_at + 4ull * g_count;
  const std::size_t cost_at = tok_at + 2ull * n_count, bow_at = cost_at + 2ull * n_count;
  const std::size_t cb_at = bow_at + 2ull * n_count, sum_at = cb_at + 4ull * (n_count + 1);
  if (bytes.size() != sum_at + 4)
    return fail(name, "size " + std::to_string(bytes.size()) + " does not match its header (expected " +
                          std::to_string(sum_at + 4) + ")");
  if (fmt::fnv1a32(bytes.data(), sum_at) != r.u32(sum_at)) return fail(name, "checksum mismatch");

  auto m = std::make_unique<Model>();
  m->order = order;
  m->graphones.resize(g_count);
  for (std::uint32_t g = 0; g < g_count; ++g) {
    auto& x = m->graphones[g];
    for (int i = 0; i < 4; ++i) x[i] = bytes[g_at + 4 * g + i];
    const bool special = g < 2;
    const bool letters_ok = special ? (x[0] == 0 && x[1] == 0)
                                    : (x[0] >= 1 && x[0] <= fmt::kLetterCount && x[1] <= fmt::kLetterCount);
    const bool phones_ok = x[2] <= kPhonemeCount && x[3] <= kPhonemeCount && (x[3] == 0 || x[2] != 0) &&
                           (!special || x[2] == 0);
    if (!letters_ok || !phones_ok) return fail(name, "graphone " + std::to_string(g) + " out of range");
  }
  m->token.resize(n_count);
  m->cost.resize(n_count);
  m->backoff.resize(n_count);
  m->child_begin.resize(n_count + 1);
  for (std::uint32_t i = 0; i < n_count; ++i) {
    m->token[i] = r.u16(tok_at + 2ull * i);
    m->cost[i] = r.u16(cost_at + 2ull * i);
    m->backoff[i] = r.u16(bow_at + 2ull * i);
  }
  for (std::uint32_t i = 0; i <= n_count; ++i) m->child_begin[i] = r.u32(cb_at + 4ull * i);

  // The children ranges must tile nodes 1..N-1 in order, each after its parent, so that the
  // trie is a tree walked by increasing index (no loops, no reads out of bounds).
  if (m->child_begin[0] != 1 || m->child_begin[n_count] != n_count)
    return fail(name, "trie child ranges do not cover the nodes");
  std::vector<std::uint32_t> parent(n_count, 0);
  std::vector<std::uint8_t> depth(n_count, 0);
  for (std::uint32_t i = 0; i < n_count; ++i) {
    const std::uint32_t b = m->child_begin[i], e = m->child_begin[i + 1];
    if (e < b) return fail(name, "trie child ranges out of order at node " + std::to_string(i));
    if (b == e) continue;
    if (b <= i) return fail(name, "trie node " + std::to_string(i) + " has children before it");
    if (depth[i] >= order) return fail(name, "trie deeper than the model order");
    for (std::uint32_t c = b; c < e; ++c) {
      if (m->token[c] >= g_count) return fail(name, "trie token out of range at node " + std::to_string(c));
      if (c > b && m->token[c] <= m->token[c - 1]) return fail(name, "trie children not sorted");
      parent[c] = i;
      depth[c] = static_cast<std::uint8_t>(depth[i] + 1);
    }
  }
  // Suffix links: the node of "t2..tk" for the node of "t1..tk". A backoff model without them
  // cannot back off, so a missing one is an error, not a silent zero.
  m->suffix.assign(n_count, 0);
  for (std::uint32_t c = 1; c < n_count; ++c) {
    if (parent[c] == 0) continue;
    const std::uint32_t s = m->child(m->suffix[parent[c]], m->token[c]);
    if (s == 0) return fail(name, "trie lacks the backoff n-gram of node " + std::to_string(c));
    m->suffix[c] = s;
  }
  m->start_state = m->child(0, static_cast<std::uint16_t>(fmt::kStartToken));
  if (m->start_state == 0) return fail(name, "no start-of-word history");

  // Graphones by letter chunk, for the search to expand.
  constexpr std::uint32_t kChunks = 28 * 28;
  m->chunk_begin.assign(kChunks + 1, 0);
  for (std::uint32_t g = 2; g < g_count; ++g) ++m->chunk_begin[m->graphones[g][0] * 28u + m->graphones[g][1] + 1];
  for (std::uint32_t c = 0; c < kChunks; ++c) m->chunk_begin[c + 1] += m->chunk_begin[c];
  m->chunk_graphones.resize(g_count - 2);
  std::vector<std::uint32_t> fill(m->chunk_begin.begin(), m->chunk_begin.end() - 1);
  for (std::uint32_t g = 2; g < g_count; ++g)
    m->chunk_graphones[fill[m->graphones[g][0] * 28u + m->graphones[g][1]]++] = static_cast<std::uint16_t>(g);
  return LetterToSound(std::move(m));
}

std::vector<Phoneme> LetterToSound::pronounce(std::string_view word) const {
  const Model& m = *model_;
  std::vector<std::uint8_t> letters;
  for (char c : word)
    if (int code = fmt::letter_code(c)) letters.push_back(static_cast<std::uint8_t>(code));
  const std::size_t n = letters.size();
  std::vector<Phoneme> out;
  if (n == 0) return out;

  // Beam search over graphone sequences: hypotheses at letter position i have consumed i
  // letters; equal histories recombine (Viterbi), the best kBeam survive each position.
  std::vector<Hyp> arena;
  arena.reserve(n * kBeam * 24);
  std::vector<std::vector<std::int32_t>> at(n + 1);
  arena.push_back({m.start_state, 0, -1, kSkip});
  at[0].push_back(0);
  auto prune = [&](std::vector<std::int32_t>& v) {
    std::sort(v.begin(), v.end(), [&](std::int32_t a, std::int32_t b) {
      const Hyp &x = arena[a], &y = arena[b];
      return x.state != y.state ? x.state < y.state : x.cost < y.cost;
    });
    v.erase(std::unique(v.begin(), v.end(),
                        [&](std::int32_t a, std::int32_t b) { return arena[a].state == arena[b].state; }),
            v.end());
    if (v.size() > kBeam) {
      std::nth_element(v.begin(), v.begin() + kBeam, v.end(),
                       [&](std::int32_t a, std::int32_t b) { return arena[a].cost < arena[b].cost; });
      v.resize(kBeam);
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    prune(at[i]);
    for (std::int32_t h : at[i]) {
      for (std::size_t len = 1; len <= 2 && i + len <= n; ++len) {
        const std::uint32_t chunk = letters[i] * 28u + (len == 2 ? letters[i + 1] : 0u);
        const std::uint32_t b = m.chunk_begin[chunk], e = m.chunk_begin[chunk + 1];
        if (b == e && len == 1) {
          const Hyp& src = arena[h];
          Hyp skip{src.state, src.cost + kSkipCost, h, kSkip};
          arena.push_back(skip);
          at[i + 1].push_back(static_cast<std::int32_t>(arena.size() - 1));
        }
        for (std::uint32_t k = b; k < e; ++k) {
          const std::uint16_t g = m.chunk_graphones[k];
          std::uint32_t next = 0;
          const std::uint32_t c = arena[h].cost + m.score(arena[h].state, g, next);
          arena.push_back({next, c, h, g});
          at[i + len].push_back(static_cast<std::int32_t>(arena.size() - 1));
        }
      }
    }
  }
  std::int32_t best = -1;
  std::uint32_t best_cost = 0;
  for (std::int32_t h : at[n]) {
    std::uint32_t next = 0;
    const std::uint32_t c = arena[h].cost + m.score(arena[h].state, static_cast<std::uint16_t>(fmt::kEndToken), next);
    if (best < 0 || c < best_cost) {
      best = h;
      best_cost = c;
    }
  }
  for (std::int32_t h = best; h > 0; h = arena[h].parent) {
    const std::uint16_t g = arena[h].graphone;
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
