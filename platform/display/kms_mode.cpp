/// \file kms_mode.cpp
/// Mode request parsing and the mode choice rule. Pure: no libdrm, no I/O.

#include "display/kms_mode.hpp"

#include <cstdio>

namespace talkface::platform::display {

namespace {

constexpr int kMaxSide = 16384;  // DRM's own limit on a mode's size is lower; be generous
constexpr std::int64_t kMaxRefreshMhz = 1000 * 1000;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\n' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Reads a whole number of 1..max from the front of `s`; no sign, no leading '+'.
bool take_int(std::string_view& s, int max, int& out) {
  std::size_t i = 0;
  long long v = 0;
  while (i < s.size() && is_digit(s[i])) {
    v = v * 10 + (s[i] - '0');
    if (v > max) return false;
    ++i;
  }
  if (i == 0 || v < 1) return false;
  out = static_cast<int>(v);
  s.remove_prefix(i);
  return true;
}

// "60", "59.94", "59.940": millihertz; at most three decimals, since a finer request means
// nothing to a mode table.
bool take_refresh(std::string_view s, std::int64_t& mhz) {
  std::size_t i = 0;
  std::int64_t whole = 0;
  while (i < s.size() && is_digit(s[i])) {
    whole = whole * 10 + (s[i] - '0');
    if (whole > kMaxRefreshMhz / 1000) return false;
    ++i;
  }
  if (i == 0) return false;
  std::int64_t frac = 0;
  int decimals = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) {
      if (++decimals > 3) return false;
      frac = frac * 10 + (s[i] - '0');
      ++i;
    }
    if (decimals == 0) return false;
  }
  if (i != s.size()) return false;
  while (decimals < 3) {
    frac *= 10;
    ++decimals;
  }
  mhz = whole * 1000 + frac;
  return mhz > 0 && mhz <= kMaxRefreshMhz;
}

std::string format_refresh(std::int64_t mhz) {
  const std::int64_t centi = (mhz + 5) / 10;
  char buf[32];
  if (centi % 100 == 0)
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(centi / 100));
  else
    std::snprintf(buf, sizeof buf, "%lld.%02lld", static_cast<long long>(centi / 100),
                  static_cast<long long>(centi % 100));
  return buf;
}

bool usable(const ModeEntry& m) { return m.width > 0 && m.height > 0 && m.refresh_mhz > 0; }

// Whether `a` beats `b` for the "largest" rule: area, then refresh, then progressive.
bool larger(const ModeEntry& a, const ModeEntry& b) {
  const long long area_a = static_cast<long long>(a.width) * a.height;
  const long long area_b = static_cast<long long>(b.width) * b.height;
  if (area_a != area_b) return area_a > area_b;
  if (a.refresh_mhz != b.refresh_mhz) return a.refresh_mhz > b.refresh_mhz;
  return !a.interlaced && b.interlaced;
}

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

std::size_t first_preferred(std::span<const ModeEntry> modes) {
  for (std::size_t i = 0; i < modes.size(); ++i)
    if (usable(modes[i]) && modes[i].preferred) return i;
  return kNone;
}

std::size_t largest(std::span<const ModeEntry> modes) {
  std::size_t best = kNone;
  for (std::size_t i = 0; i < modes.size(); ++i)
    if (usable(modes[i]) && (best == kNone || larger(modes[i], modes[best]))) best = i;
  return best;
}

// The mode matching a Size request, or kNone.
std::size_t matching(std::span<const ModeEntry> modes, const ModeRequest& r) {
  std::size_t best = kNone;
  std::int64_t best_diff = 0;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const ModeEntry& m = modes[i];
    if (!usable(m) || m.width != r.width || m.height != r.height) continue;
    if (r.refresh_mhz > 0) {
      const std::int64_t diff = m.refresh_mhz > r.refresh_mhz ? m.refresh_mhz - r.refresh_mhz
                                                              : r.refresh_mhz - m.refresh_mhz;
      if (diff > kRefreshToleranceMhz) continue;
      // Nearest refresh; at equal distance progressive, then the earlier entry.
      if (best == kNone || diff < best_diff ||
          (diff == best_diff && !m.interlaced && modes[best].interlaced)) {
        best = i;
        best_diff = diff;
      }
    } else {
      // The preferred mode of that size, else the highest refresh, progressive first.
      if (best == kNone) {
        best = i;
        continue;
      }
      const ModeEntry& b = modes[best];
      if (b.preferred) continue;
      if (m.preferred || larger(m, b)) best = i;
    }
  }
  return best;
}

}  // namespace

core::Result<ModeRequest> parse_mode_request(std::string_view text) {
  const std::string_view s = trim(text);
  if (s.empty() || s == "auto" || s == "preferred") return ModeRequest{};
  if (s == "largest") return ModeRequest{ModeRequest::Kind::Largest, 0, 0, 0};
  auto bad = [&](const char* why) {
    return core::Error{"kms: bad mode request '" + std::string(text) + "': " + why +
                       " (expected WxH or WxH@Hz, e.g. 1280x720@60, or auto, preferred, largest)"};
  };
  ModeRequest r;
  r.kind = ModeRequest::Kind::Size;
  std::string_view rest = s;
  if (!take_int(rest, kMaxSide, r.width))
    return bad("width must be a whole number from 1 to 16384");
  if (rest.empty() || (rest.front() != 'x' && rest.front() != 'X'))
    return bad("missing 'x' after the width");
  rest.remove_prefix(1);
  if (!take_int(rest, kMaxSide, r.height))
    return bad("height must be a whole number from 1 to 16384");
  if (rest.empty()) return r;
  if (rest.front() != '@') return bad("unexpected text after the height");
  rest.remove_prefix(1);
  if (!take_refresh(rest, r.refresh_mhz))
    return bad("refresh must be a number of Hz above 0 and at most 1000, with at most 3 decimals");
  return r;
}

std::string format_mode_request(const ModeRequest& r) {
  switch (r.kind) {
    case ModeRequest::Kind::Automatic: return "auto";
    case ModeRequest::Kind::Largest: return "largest";
    case ModeRequest::Kind::Size: break;
  }
  std::string s = std::to_string(r.width) + "x" + std::to_string(r.height);
  if (r.refresh_mhz > 0) {
    s += '@';  // appended in two steps: GCC 12 warns falsely (-Wrestrict) on "@" + string
    s += format_refresh(r.refresh_mhz);
  }
  return s;
}

std::int64_t refresh_millihertz(const ModeTimings& t) {
  // As the kernel's drm_mode_vrefresh, in millihertz.
  std::uint64_t num = static_cast<std::uint64_t>(t.clock_khz) * 1000 * 1000;
  std::uint64_t den = static_cast<std::uint64_t>(t.htotal) * t.vtotal;
  if (t.interlace) num *= 2;
  if (t.doublescan) den *= 2;
  if (t.vscan > 1) den *= t.vscan;
  if (num == 0 || den == 0) return 0;
  return static_cast<std::int64_t>((num + den / 2) / den);
}

std::int64_t refresh_period_ns(std::int64_t refresh_mhz) {
  if (refresh_mhz <= 0) return 0;
  constexpr std::int64_t kNsMhz = 1000LL * 1000 * 1000 * 1000;  // 1 s in ns, times 1000 for mHz
  return (kNsMhz + refresh_mhz / 2) / refresh_mhz;
}

std::string format_mode(const ModeEntry& m) {
  return std::to_string(m.width) + "x" + std::to_string(m.height) + (m.interlaced ? "i" : "") +
         "@" + format_refresh(m.refresh_mhz);
}

const char* mode_rule_name(ModeRule r) {
  switch (r) {
    case ModeRule::Requested: return "requested";
    case ModeRule::Preferred: return "preferred";
    case ModeRule::Largest: return "largest";
  }
  return "?";
}

core::Result<ModeChoice> choose_mode(std::span<const ModeEntry> modes, const ModeRequest& request) {
  ModeChoice c;
  if (request.kind == ModeRequest::Kind::Size) {
    const std::size_t i = matching(modes, request);
    if (i != kNone) return ModeChoice{i, ModeRule::Requested, false};
    c.request_not_offered = true;
  }
  if (request.kind != ModeRequest::Kind::Largest) {
    const std::size_t i = first_preferred(modes);
    if (i != kNone) {
      c.index = i;
      c.rule = ModeRule::Preferred;
      return c;
    }
  }
  const std::size_t i = largest(modes);
  if (i == kNone) {
    return core::Error{"kms: no usable mode: the connector lists " + std::to_string(modes.size()) +
                       " mode(s), none with a size and a refresh rate"};
  }
  c.index = i;
  c.rule = ModeRule::Largest;
  return c;
}

}  // namespace talkface::platform::display
