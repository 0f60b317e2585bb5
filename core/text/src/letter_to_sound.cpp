#include "talkface/core/text/letter_to_sound.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <optional>
#include <string>

#include "talkface/core/text/lts_model_format.hpp"

namespace talkface::core {

namespace layout = lts_format;

namespace {

using Node = layout::NodeRecord;

std::uint32_t read_u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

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
constexpr std::uint32_t kChunks = 28 * 28;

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

/// The decoder's scratch: on the stack for ordinary words; only very long ones allocate.
class Scratch {
 public:
  explicit Scratch(std::size_t letters) {
    if (letters > kShortWord) {
      letters_big_.resize(letters);
      hyps_big_.resize((letters + 1) * kBeam);
      beams_big_.resize(letters + 1);
      letters_ = letters_big_.data();
      hyps_ = hyps_big_.data();
      beams_ = beams_big_.data();
    }
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  std::uint8_t* letters() { return letters_; }
  /// The kBeam slots of letter position i.
  Hyp* slots(std::size_t i) { return hyps_ + i * kBeam; }
  Hyp& hyp(std::int32_t flat) { return hyps_[flat]; }
  Beam& beam(std::size_t i) { return beams_[i]; }

 private:
  std::array<std::uint8_t, kShortWord> letters_small_;
  std::array<Hyp, (kShortWord + 1) * kBeam> hyps_small_;
  std::array<Beam, kShortWord + 1> beams_small_{};
  std::vector<std::uint8_t> letters_big_;
  std::vector<Hyp> hyps_big_;
  std::vector<Beam> beams_big_;
  std::uint8_t* letters_ = letters_small_.data();
  Hyp* hyps_ = hyps_small_.data();
  Beam* beams_ = beams_small_.data();
};

/// One history on the backoff path of a state, and the backoff cost to reach it.
struct Level {
  std::uint32_t node, backoff;
};
using BackoffPath = std::array<Level, layout::kMaxOrder + 1>;

}  // namespace

/// The loaded model: the bytes of lts_model_format.hpp, searched in place, plus two small
/// tables built at load from the graphones and the root (O(graphones), a few kilobytes).
struct LetterToSound::Model {
  static constexpr std::uint32_t kLinearChildren = 8;  // up to this many: scanned, else bisected

  std::vector<std::uint8_t> owned;          // from_bytes: the adopted bytes; empty for a view
  std::span<const std::uint8_t> bytes;      // the whole file, for verify()
  std::string file_name;                    // labels verify()'s errors
  const std::uint8_t* graphones = nullptr;  // G x u8[4], inside the bytes
  const std::uint8_t* nodes = nullptr;      // N node records, inside the bytes
  std::uint32_t order = 0;
  std::uint32_t graphone_count = 0;
  std::uint32_t node_count = 0;
  std::uint32_t start_state = 0;          // the state after <s>
  std::vector<std::uint32_t> root_child;  // unigram node of each graphone, 0 if none
  // Graphones by letter chunk: the file lists graphones sorted by their letters (checked at
  // load), so chunk c = letter1 * 28 + letter2 owns the ids [chunk_begin[c], chunk_begin[c + 1]),
  // and the children of a trie node that fit a chunk are one contiguous run of its children.
  std::array<std::uint16_t, kChunks + 1> chunk_begin{};

  /// Node i; past the end (only a damaged file points there, as load does not read every node)
  /// an empty leaf linked to the root, so the search stays inside the file and ends.
  Node node(std::uint32_t i) const { return i < node_count ? layout::node_at(nodes, i) : Node{}; }
  const std::uint8_t* graphone(std::uint32_t g) const { return graphones + 4 * std::size_t{g}; }

  /// The first child of `p` whose token is >= tok (or its end).
  std::uint32_t lower_child(const Node& p, std::uint32_t tok) const {
    std::uint32_t c = p.child_begin;
    if (p.child_count <= kLinearChildren) {
      const std::uint32_t end = c + p.child_count;
      while (c < end && node(c).token < tok) ++c;
      return c;
    }
    for (std::uint32_t count = p.child_count; count > 0;) {
      const std::uint32_t half = count / 2;
      if (node(c + half).token < tok) {
        c += half + 1;
        count -= half + 1;
      } else {
        count = half;
      }
    }
    return c;
  }
  /// The child of `n` with `tok`, or 0 (the root is never a child).
  std::uint32_t child(std::uint32_t n, std::uint16_t tok) const {
    if (n == 0) return tok < root_child.size() ? root_child[tok] : 0;
    const Node p = node(n);
    const std::uint32_t c = lower_child(p, tok);
    return c < p.child_begin + p.child_count && node(c).token == tok ? c : 0;
  }
  /// The decoder state after reaching node `c`.
  std::uint32_t state_after(std::uint32_t c) const {
    const Node n = node(c);
    return n.child_count != 0 ? c : n.link;
  }

  /// Load-time checks (LetterToSound::check); check_graphones also fills chunk_begin,
  /// check_root fills root_child.
  std::optional<Error> check_graphones(std::string_view name);
  std::optional<Error> check_root(std::string_view name);
  /// verify()'s walk over every node.
  std::optional<Error> check_trie(std::string_view name) const;

  std::vector<Phoneme> pronounce(std::string_view word) const;
  /// The histories tried for a state, longest first, ending at the root; returns their count
  /// (at most the order + 1: links of histories shorten by one graphone, which verify()
  /// checks; a damaged file's longer or circular path is cut there).
  std::size_t backoff_path(std::uint32_t state, BackoffPath& path) const;
  /// Extends every hypothesis at letter position i by the graphones that cover the next one
  /// or two letters, into the beams of positions i + 1 and i + 2.
  void extend_position(Scratch& s, std::size_t i, std::size_t n) const;
  /// Offers to `to` the graphones [lo, hi) of one letter chunk after hypothesis `h`, each
  /// scored at the longest history on its backoff path that has it.
  void expand_chunk(const Hyp& h, std::int32_t from, const BackoffPath& path, std::size_t levels,
                    std::uint32_t lo, std::uint32_t hi, Beam& to, Hyp* to_slots) const;
  /// The cost of closing a word with </s> from `state`.
  std::uint32_t end_cost(std::uint32_t state) const;
  /// The flat index of the cheapest complete hypothesis at position n, -1 if none.
  std::int32_t best_final(Scratch& s, std::size_t n) const;
  /// The phonemes of the graphones on the way back from hypothesis `best`.
  std::vector<Phoneme> trace_back(Scratch& s, std::int32_t best) const;
};

Result<LetterToSound> LetterToSound::from_bytes(std::vector<std::uint8_t> bytes,
                                                std::string_view name) {
  const std::span<const std::uint8_t> view_of(bytes);
  return check(std::move(bytes), view_of, name);  // a moved vector keeps its buffer
}

Result<LetterToSound> LetterToSound::view(std::span<const std::uint8_t> bytes,
                                          std::string_view name) {
  return check({}, bytes, name);
}

Result<LetterToSound> LetterToSound::check(std::vector<std::uint8_t> owned,
                                           std::span<const std::uint8_t> bytes,
                                           std::string_view name) {
  const std::uint8_t* b = bytes.data();
  if (bytes.empty()) return fail(name, "empty letter-to-sound model");
  if (bytes.size() < layout::kHeaderSize + 4) return fail(name, "truncated header");
  if (std::memcmp(b, layout::kMagic, sizeof layout::kMagic) != 0)
    return fail(name, "bad magic (not a letter-to-sound model)");
  if (read_u32(b + 8) != layout::kVersion)
    return fail(name, "unsupported version " + std::to_string(read_u32(b + 8)) + ", expected " +
                          std::to_string(layout::kVersion) + " (retrain with talkface-lts-train)");
  const std::uint32_t order = read_u32(b + 12), g_count = read_u32(b + 16),
                      n_count = read_u32(b + 20);
  if (order < 1 || order > layout::kMaxOrder) return fail(name, "order out of range");
  if (g_count < 3 || g_count > 0xFFFF) return fail(name, "graphone count out of range");
  if (n_count < 2 || n_count > (1u << 28)) return fail(name, "node count out of range");
  if (read_u32(b + 24) != 4096 || read_u32(b + 28) != 0)
    return fail(name, "unexpected cost scale or flags");
  const std::size_t g_end = layout::kHeaderSize + 4ull * g_count;
  const std::size_t nodes_at = layout::nodes_offset(g_count);
  const std::size_t sum_at = layout::checksum_offset(g_count, n_count);
  if (bytes.size() != sum_at + 4)
    return fail(name, "size " + std::to_string(bytes.size()) +
                          " does not match its header (expected " + std::to_string(sum_at + 4) +
                          ")");
  for (std::size_t at = g_end; at < nodes_at; ++at)
    if (b[at] != 0) return fail(name, "padding before the trie not zero");

  auto m = std::make_unique<Model>();
  m->owned = std::move(owned);
  m->bytes = bytes;
  m->file_name = std::string(name);
  m->graphones = b + layout::kHeaderSize;
  m->nodes = b + nodes_at;
  m->order = order;
  m->graphone_count = g_count;
  m->node_count = n_count;
  if (auto e = m->check_graphones(name)) return std::move(*e);
  if (auto e = m->check_root(name)) return std::move(*e);
  m->start_state = m->child(0, static_cast<std::uint16_t>(layout::kStartToken));
  if (m->start_state == 0) return fail(name, "no start-of-word history");
  m->start_state = m->state_after(m->start_state);
  return LetterToSound(std::move(m));
}

std::optional<Error> LetterToSound::Model::check_graphones(std::string_view name) {
  const std::uint32_t g_count = graphone_count;
  for (std::uint32_t g = 0; g < g_count; ++g) {
    const std::uint8_t* x = graphone(g);
    const bool special = g < 2;
    const bool letters_ok =
        special ? (x[0] == 0 && x[1] == 0)
                : (x[0] >= 1 && x[0] <= layout::kLetterCount && x[1] <= layout::kLetterCount);
    const bool phones_ok = x[2] <= kPhonemeCount && x[3] <= kPhonemeCount &&
                           (x[3] == 0 || x[2] != 0) && (!special || x[2] == 0);
    if (!letters_ok || !phones_ok)
      return fail(name, "graphone " + std::to_string(g) + " out of range");
  }
  auto chunk_of = [&](std::uint32_t g) { return graphone(g)[0] * 28u + graphone(g)[1]; };
  for (std::uint32_t g = 3; g < g_count; ++g)
    if (chunk_of(g - 1) > chunk_of(g)) return fail(name, "graphones not sorted by their letters");
  chunk_begin.fill(static_cast<std::uint16_t>(g_count));
  for (std::uint32_t g = g_count; g-- > 2;)
    chunk_begin[chunk_of(g)] = static_cast<std::uint16_t>(g);
  for (std::uint32_t c = kChunks; c-- > 0;)
    chunk_begin[c] = std::min(chunk_begin[c], chunk_begin[c + 1]);
  for (std::uint32_t c = 0; c < kChunks; ++c)
    if (static_cast<std::uint32_t>(chunk_begin[c + 1] - chunk_begin[c]) > kMaxChunk)
      return fail(name,
                  "more than " + std::to_string(kMaxChunk) + " graphones share their letters");
  return std::nullopt;
}

// One pass over the nodes in order, with the children of node i read as i is reached (two
// forward streams, no heap): the child ranges must tile nodes 1..N-1 in order, each after its
// parent, so that the trie is a tree walked by increasing index; nodes are breadth first, so
// the depth of node i is known from where the levels end. A history's link must be its suffix
// (the child of its parent's link with its own token): a backoff model without it cannot back
// off, and a link one level up is what bounds the backoff path by the order. A leaf's link must
// be a history (or the root) before it.
// The root's children are read at load to index them by graphone (root_child): they must be a
// range of the nodes after the root, with tokens in range.
std::optional<Error> LetterToSound::Model::check_root(std::string_view name) {
  const Node root = node(0);
  if (root.child_begin != 1 || std::uint64_t{1} + root.child_count > node_count)
    return fail(name, "trie child ranges do not cover the nodes");
  root_child.assign(graphone_count, 0);
  for (std::uint32_t c = 1; c < 1u + root.child_count; ++c) {
    const std::uint16_t tok = node(c).token;
    if (tok >= graphone_count)
      return fail(name, "trie token out of range at node " + std::to_string(c));
    root_child[tok] = c;
  }
  return std::nullopt;
}

Status LetterToSound::verify() const {
  const Model& m = *model_;
  const std::size_t sum_at = m.bytes.size() - 4;
  if (layout::checksum(m.bytes.data(), sum_at) != read_u32(m.bytes.data() + sum_at))
    return fail(m.file_name, "checksum mismatch");
  if (auto e = m.check_trie(m.file_name)) return std::move(*e);
  return {};
}

std::optional<Error> LetterToSound::Model::check_trie(std::string_view name) const {
  const std::uint32_t g_count = graphone_count, n_count = node_count;
  std::uint32_t end = 1;        // where the next node's children must begin
  std::uint32_t level_end = 1;  // nodes before it are at `depth` or above
  std::uint32_t depth = 0;
  for (std::uint32_t i = 0; i < n_count; ++i) {
    if (i == level_end) {
      ++depth;
      level_end = end;
    }
    if (i >= end) return fail(name, "trie child ranges do not cover the nodes");
    const Node p = node(i);
    if (p.child_begin != end)
      return fail(name, "trie child ranges out of order at node " + std::to_string(i));
    if (p.child_count == 0) continue;
    if (std::uint64_t{end} + p.child_count > n_count)
      return fail(name, "trie child ranges do not cover the nodes");
    if (depth >= order) return fail(name, "trie deeper than the model order");
    const Node up = node(p.link);  // the parent's suffix: checked when the parent was a child
    std::uint16_t previous = 0;
    for (std::uint32_t c = p.child_begin; c < p.child_begin + p.child_count; ++c) {
      const Node x = node(c);
      if (x.token >= g_count)
        return fail(name, "trie token out of range at node " + std::to_string(c));
      if (c > p.child_begin && x.token <= previous) return fail(name, "trie children not sorted");
      previous = x.token;
      bool linked;
      if (i == 0)
        linked = x.link == 0;
      else if (x.child_count != 0)
        linked = x.link >= up.child_begin && x.link < up.child_begin + up.child_count &&
                 node(x.link).token == x.token;
      else
        linked = x.link < c && (x.link == 0 || node(x.link).child_count != 0);
      if (!linked) return fail(name, "trie lacks the backoff n-gram of node " + std::to_string(c));
    }
    end += p.child_count;
  }
  if (end != n_count) return fail(name, "trie child ranges do not cover the nodes");
  return std::nullopt;
}

std::vector<Phoneme> LetterToSound::pronounce(std::string_view word) const {
  return model_->pronounce(word);
}

// Beam search over graphone sequences: hypotheses at letter position i have consumed i
// letters; equal histories recombine (Viterbi), the best kBeam survive each position.
std::vector<Phoneme> LetterToSound::Model::pronounce(std::string_view word) const {
  std::size_t n = 0;
  for (char c : word) n += layout::letter_code(c) != 0;
  if (n == 0) return {};
  Scratch s(n);
  std::size_t k = 0;
  for (char c : word)
    if (int code = layout::letter_code(c)) s.letters()[k++] = static_cast<std::uint8_t>(code);
  s.beam(0).offer(s.slots(0), {start_state, 0, -1, kSkip});
  for (std::size_t i = 0; i < n; ++i) extend_position(s, i, n);
  return trace_back(s, best_final(s, n));
}

std::size_t LetterToSound::Model::backoff_path(std::uint32_t state, BackoffPath& path) const {
  std::size_t levels = 0;
  std::uint32_t at = state, bow = 0;
  for (; at != 0 && levels + 1 < path.size(); at = node(at).link) {
    path[levels++] = {at, bow};
    bow += node(at).backoff;
  }
  path[levels++] = {0, bow};
  return levels;
}

void LetterToSound::Model::extend_position(Scratch& s, std::size_t i, std::size_t n) const {
  Hyp* here = s.slots(i);
  const std::uint32_t count = s.beam(i).size();
  // Cheapest first: they set the bounds of the next positions early.
  std::sort(here, here + count, [](const Hyp& a, const Hyp& b) { return a.cost < b.cost; });
  const std::uint8_t* letters = s.letters();
  BackoffPath path;
  for (std::uint32_t j = 0; j < count; ++j) {
    const Hyp h = here[j];
    const auto from = static_cast<std::int32_t>(i * kBeam + j);
    // The backoff path of this history, shared by every graphone tried after it.
    const std::size_t levels = backoff_path(h.state, path);
    for (std::size_t len = 1; len <= 2 && i + len <= n; ++len) {
      Beam& to = s.beam(i + len);
      Hyp* to_slots = s.slots(i + len);
      const std::uint32_t chunk = letters[i] * 28u + (len == 2 ? letters[i + 1] : 0u);
      const std::uint32_t lo = chunk_begin[chunk], hi = chunk_begin[chunk + 1];
      if (lo != hi)
        expand_chunk(h, from, path, levels, lo, hi, to, to_slots);
      else if (len == 1)
        to.offer(to_slots, {h.state, h.cost + kSkipCost, from, kSkip});
    }
  }
}

// Each graphone of the chunk is scored at the longest history on the path that has it as a
// child: walk down the path, taking at each history its children in [lo, hi) not taken
// before. Backing off only adds cost, so the walk stops once the beam is out of reach.
void LetterToSound::Model::expand_chunk(const Hyp& h, std::int32_t from, const BackoffPath& path,
                                        std::size_t levels, std::uint32_t lo, std::uint32_t hi,
                                        Beam& to, Hyp* to_slots) const {
  std::uint64_t open = hi - lo == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << (hi - lo)) - 1;
  for (std::size_t l = 0; l < levels && open != 0; ++l) {
    const std::uint32_t base = h.cost + path[l].backoff;
    if (base >= to.bound()) break;
    const std::uint32_t at = path[l].node;
    if (at == 0) {
      for (; open != 0; open &= open - 1) {
        const auto g =
            static_cast<std::uint16_t>(lo + static_cast<std::uint32_t>(std::countr_zero(open)));
        const std::uint32_t c = root_child[g];
        // A graphone that is not even a unigram (the trie lacks it) gets the maximum cost.
        const std::uint32_t cost = base + (c != 0 ? node(c).cost : layout::kMaxCost);
        if (cost < to.bound()) to.offer(to_slots, {c != 0 ? state_after(c) : 0, cost, from, g});
      }
      break;
    }
    const Node p = node(at);
    const std::uint32_t end = p.child_begin + p.child_count;
    for (std::uint32_t c = lower_child(p, lo); c < end; ++c) {
      const Node x = node(c);
      if (x.token >= hi) break;
      if (x.token < lo) continue;  // only in a damaged file: lower_child found no run
      const std::uint64_t bit = std::uint64_t{1} << (x.token - lo);
      if ((open & bit) == 0) continue;
      open &= ~bit;
      const std::uint32_t cost = base + x.cost;
      if (cost < to.bound())
        to.offer(to_slots, {x.child_count != 0 ? c : x.link, cost, from, x.token});
    }
  }
}

std::uint32_t LetterToSound::Model::end_cost(std::uint32_t state) const {
  std::uint32_t cost = 0;
  // At most order + 1 levels (backoff_path); a damaged file's longer path is cut.
  std::uint32_t at = state;
  for (std::uint32_t level = 0; at != 0 && level < layout::kMaxOrder; ++level, at = node(at).link) {
    if (const std::uint32_t c = child(at, static_cast<std::uint16_t>(layout::kEndToken)))
      return cost + node(c).cost;
    cost += node(at).backoff;
  }
  const std::uint32_t c = child(0, static_cast<std::uint16_t>(layout::kEndToken));
  return cost + (c != 0 ? node(c).cost : layout::kMaxCost);
}

std::int32_t LetterToSound::Model::best_final(Scratch& s, std::size_t n) const {
  std::int32_t best = -1;
  std::uint32_t best_cost = UINT32_MAX;
  const Hyp* last = s.slots(n);
  for (std::uint32_t j = 0; j < s.beam(n).size(); ++j) {
    const std::uint32_t cost = last[j].cost + end_cost(last[j].state);
    if (cost < best_cost) {
      best = static_cast<std::int32_t>(n * kBeam + j);
      best_cost = cost;
    }
  }
  return best;
}

std::vector<Phoneme> LetterToSound::Model::trace_back(Scratch& s, std::int32_t best) const {
  std::vector<Phoneme> out;
  for (std::int32_t h = best; h >= 0 && s.hyp(h).parent >= 0; h = s.hyp(h).parent) {
    const std::uint16_t g = s.hyp(h).graphone;
    if (g == kSkip) continue;
    const std::uint8_t* x = graphone(g);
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
