#include "model_writer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "talkface/core/text/lts_model_format.hpp"

namespace talkface::lts_train {
namespace {

namespace layout = core::lts_format;
using Node = layout::NodeRecord;

void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// The trie's nodes with their links: a history links to its suffix (the n-gram without its
// oldest graphone), a leaf to the longest suffix that has children, the decoder state after it.
std::vector<Node> link_nodes(const NgramTrie& trie) {
  const auto n = static_cast<std::uint32_t>(trie.token.size());
  std::vector<Node> nodes(n);
  std::vector<std::uint32_t> parent(n, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t b = trie.child_begin[i], e = trie.child_begin[i + 1];
    nodes[i] = {b, 0, trie.token[i], trie.cost[i], trie.backoff[i],
                static_cast<std::uint16_t>(e - b)};
    for (std::uint32_t c = b; c < e; ++c) parent[c] = i;
  }
  auto child = [&](std::uint32_t p, std::uint16_t tok) -> std::uint32_t {
    const auto first = trie.token.begin() + nodes[p].child_begin;
    const auto last = first + nodes[p].child_count;
    const auto it = std::lower_bound(first, last, tok);
    return it != last && *it == tok ? static_cast<std::uint32_t>(it - trie.token.begin()) : 0;
  };
  // Breadth first: a suffix (one graphone shorter) comes before its node, its link final.
  for (std::uint32_t c = 1; c < n; ++c) {
    if (parent[c] == 0) continue;
    const std::uint32_t s = child(nodes[parent[c]].link, nodes[c].token);
    if (s == 0)
      throw std::logic_error("lts model: trie lacks the backoff n-gram of node " +
                             std::to_string(c));
    nodes[c].link = s;
  }
  for (std::uint32_t c = 1; c < n; ++c)
    if (nodes[c].child_count == 0) {
      const Node& s = nodes[nodes[c].link];
      if (s.child_count == 0) nodes[c].link = s.link;
    }
  return nodes;
}

}  // namespace

std::vector<std::uint8_t> write_model(int order, double cost_scale,
                                      const std::vector<std::array<std::uint8_t, 4>>& graphones,
                                      const NgramTrie& trie) {
  const auto g_count = static_cast<std::uint32_t>(graphones.size() + 2);
  const auto n_count = static_cast<std::uint32_t>(trie.token.size());
  std::vector<std::uint8_t> b(layout::kMagic, layout::kMagic + 8);
  put32(b, layout::kVersion);
  put32(b, static_cast<std::uint32_t>(order));
  put32(b, g_count);
  put32(b, n_count);
  put32(b, static_cast<std::uint32_t>(cost_scale));
  put32(b, 0);
  for (int i = 0; i < 8; ++i) b.push_back(0);  // ids 0 and 1 carry no letters or phones
  for (const auto& g : graphones) b.insert(b.end(), g.begin(), g.end());
  b.resize(layout::nodes_offset(g_count), 0);
  const std::vector<Node> nodes = link_nodes(trie);
  const std::size_t at = b.size();
  b.resize(at + sizeof(Node) * nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {  // little-endian host: the file's layout
    std::memcpy(b.data() + at + sizeof(Node) * i, &nodes[i], sizeof(Node));
  }
  put32(b, layout::checksum(b.data(), b.size()));
  return b;
}

}  // namespace talkface::lts_train
