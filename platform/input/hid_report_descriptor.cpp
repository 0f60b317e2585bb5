#include "input/hid_report_descriptor.hpp"

#include <algorithm>
#include <cstdio>

namespace talkface::platform::input {
namespace {

// Item tags (HID 1.11 section 6.2.2.4-6.2.2.8), by type.
enum MainTag : std::uint8_t {
  kInput = 0x8,
  kOutput = 0x9,
  kCollection = 0xA,
  kFeature = 0xB,
  kEndCollection = 0xC
};
enum GlobalTag : std::uint8_t {
  kUsagePage = 0x0,
  kLogicalMin = 0x1,
  kLogicalMax = 0x2,
  kReportSize = 0x7,
  kReportId = 0x8,
  kReportCount = 0x9,
  kPush = 0xA,
  kPop = 0xB,
};
enum LocalTag : std::uint8_t { kUsage = 0x0, kUsageMin = 0x1, kUsageMax = 0x2 };
constexpr std::uint8_t kCollectionApplication = 0x01;
constexpr std::uint32_t kMaxUsagesPerField = 0x10000;

struct Globals {
  std::uint16_t usage_page = 0;
  std::int32_t logical_min = 0;
  std::int32_t logical_max = 0;
  std::uint32_t report_size = 0;
  std::uint8_t report_id = 0;
  std::uint32_t report_count = 0;
};

// A local usage before concatenation: 1- and 2-byte usages take the usage page in force at the
// main item, 4-byte ("extended") usages carry their own page.
struct LocalUsage {
  std::uint32_t value;
  bool extended;
};

struct Locals {
  std::vector<LocalUsage> usages;
  bool has_min = false, has_max = false;
  LocalUsage min{0, false}, max{0, false};
  void clear() { *this = Locals{}; }
};

std::uint32_t full_usage(LocalUsage u, std::uint16_t page) {
  return u.extended ? u.value : (std::uint32_t{page} << 16) | (u.value & 0xFFFF);
}

core::Error item_error(std::size_t at, const char* what) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "report descriptor: byte %zu: %s", at, what);
  return core::Error{buf};
}

}  // namespace

core::Result<HidReportDescriptor> parse_report_descriptor(std::span<const std::uint8_t> bytes) {
  HidReportDescriptor out;
  Globals g;
  std::vector<Globals> global_stack;
  Locals locals;
  // The collection stack: for each open collection, the index of the innermost application
  // collection at or above it (so that nested logical/physical collections inherit it).
  std::vector<int> collections;

  std::size_t i = 0;
  while (i < bytes.size()) {
    const std::size_t at = i;
    const std::uint8_t prefix = bytes[i++];
    if (prefix == 0xFE) {  // long item: size, tag, data; no long items are defined, skip them
      if (i + 2 > bytes.size()) return item_error(at, "truncated long item");
      const std::size_t size = bytes[i];
      i += 2;
      if (i + size > bytes.size()) return item_error(at, "truncated long item");
      i += size;
      continue;
    }
    const std::size_t size = (prefix & 3) == 3 ? 4 : (prefix & 3);
    const std::uint8_t type = (prefix >> 2) & 3;
    const std::uint8_t tag = prefix >> 4;
    if (i + size > bytes.size()) return item_error(at, "truncated item");
    std::uint32_t u = 0;
    for (std::size_t k = 0; k < size; ++k) u |= std::uint32_t{bytes[i + k]} << (8 * k);
    i += size;
    std::int32_t s = static_cast<std::int32_t>(u);  // sign-extended from the item's size
    if (size == 1) s = static_cast<std::int8_t>(u);
    if (size == 2) s = static_cast<std::int16_t>(u);

    if (type == 0) {  // main
      switch (tag) {
        case kInput: {
          if (g.report_size > 32) return item_error(at, "Input with Report Size over 32");
          if (g.report_count > 0xFFFF) return item_error(at, "Input with Report Count over 65535");
          HidField f;
          f.report_id = g.report_id;
          f.bit_offset = out.input_report_bits[g.report_id];
          f.bit_size = g.report_size;
          f.count = g.report_count;
          f.constant = (u & 1) != 0;
          f.variable = (u & 2) != 0;
          f.usage_page = g.usage_page;
          f.logical_min = g.logical_min;
          f.logical_max = g.logical_max;
          f.application = collections.empty() ? -1 : collections.back();
          for (const LocalUsage& lu : locals.usages)
            f.usages.push_back(full_usage(lu, g.usage_page));
          out.input_report_bits[g.report_id] += g.report_size * g.report_count;
          out.inputs.push_back(std::move(f));
          locals.clear();
          break;
        }
        case kOutput:
        case kFeature:
          locals.clear();  // output and feature reports have their own offsets; not needed here
          break;
        case kCollection: {
          int app = collections.empty() ? -1 : collections.back();
          if ((u & 0xFF) == kCollectionApplication) {
            HidApplication a;
            if (!locals.usages.empty()) {
              const std::uint32_t full = full_usage(locals.usages.front(), g.usage_page);
              a.usage_page = static_cast<std::uint16_t>(full >> 16);
              a.usage = static_cast<std::uint16_t>(full & 0xFFFF);
            }
            out.collections.push_back(a);
            app = static_cast<int>(out.collections.size()) - 1;
          }
          collections.push_back(app);
          locals.clear();
          break;
        }
        case kEndCollection:
          if (collections.empty()) return item_error(at, "End Collection without Collection");
          collections.pop_back();
          locals.clear();
          break;
        default: return item_error(at, "unknown main item");
      }
    } else if (type == 1) {  // global
      switch (tag) {
        case kUsagePage: g.usage_page = static_cast<std::uint16_t>(u); break;
        case kLogicalMin: g.logical_min = s; break;
        // Logical Maximum is read unsigned when Logical Minimum is not negative, as the kernel
        // does: 0x26 0xFF 0x00 and 0x25 0xFF both occur in the wild and both mean 255.
        case kLogicalMax:
          g.logical_max = g.logical_min >= 0 ? static_cast<std::int32_t>(u) : s;
          break;
        case kReportSize: g.report_size = u; break;
        case kReportId:
          if (u == 0 || u > 255) return item_error(at, "Report ID must be 1..255");
          g.report_id = static_cast<std::uint8_t>(u);
          out.uses_report_ids = true;
          break;
        case kReportCount: g.report_count = u; break;
        case kPush: global_stack.push_back(g); break;
        case kPop:
          if (global_stack.empty()) return item_error(at, "Pop without Push");
          g = global_stack.back();
          global_stack.pop_back();
          break;
        default: break;  // physical range, units: irrelevant to keys
      }
    } else if (type == 2) {  // local
      const LocalUsage lu{u, size == 4};
      if (tag == kUsage) {
        locals.usages.push_back(lu);
      } else if (tag == kUsageMin) {
        locals.min = lu;
        locals.has_min = true;
      } else if (tag == kUsageMax) {
        locals.max = lu;
        locals.has_max = true;
      }
      if (locals.has_min && locals.has_max) {  // expand the range once both ends are known
        const std::uint32_t lo = locals.min.value & 0xFFFF, hi = locals.max.value & 0xFFFF;
        const bool ext = locals.min.extended;
        const std::uint32_t page_bits = ext ? (locals.min.value & 0xFFFF0000u) : 0;
        if (hi >= lo && hi - lo < kMaxUsagesPerField) {
          for (std::uint32_t v = lo; v <= hi; ++v) locals.usages.push_back({page_bits | v, ext});
        }
        locals.has_min = locals.has_max = false;
      }
    }
    // type 3 is reserved; skipped like unknown globals.
  }
  if (!collections.empty()) return item_error(bytes.size(), "Collection not closed");
  return out;
}

std::vector<KeyboardReportFormat> find_keyboards(const HidReportDescriptor& d) {
  std::vector<KeyboardReportFormat> formats;
  auto format_for = [&](std::uint8_t id) -> KeyboardReportFormat& {
    for (auto& f : formats)
      if (f.report_id == id) return f;
    KeyboardReportFormat f;
    f.report_id = id;
    f.payload_bytes = (d.input_report_bits[id] + 7) / 8;
    formats.push_back(std::move(f));
    return formats.back();
  };
  for (const HidField& f : d.inputs) {
    if (f.constant || f.usages.empty() || f.application < 0) continue;
    const HidApplication& app = d.collections[static_cast<std::size_t>(f.application)];
    if (app.usage_page != kUsagePageGenericDesktop || app.usage != kUsageKeyboard) continue;
    if (f.variable) {
      if (f.bit_size != 1) continue;  // keys are on/off; multi-bit values are no keys
      for (std::uint32_t slot = 0; slot < f.count; ++slot) {
        const std::uint32_t usage = f.usages[std::min<std::size_t>(slot, f.usages.size() - 1)];
        if ((usage >> 16) != kUsagePageKeyboard || (usage & 0xFFFF) > 0xFF) continue;
        format_for(f.report_id)
            .bits.push_back({f.bit_offset + slot, static_cast<std::uint8_t>(usage & 0xFFFF)});
      }
    } else {
      const bool has_keys = std::any_of(f.usages.begin(), f.usages.end(), [](std::uint32_t u) {
        return (u >> 16) == kUsagePageKeyboard;
      });
      if (!has_keys || f.bit_size == 0) continue;
      format_for(f.report_id)
          .arrays.push_back({f.bit_offset, f.bit_size, f.count, f.logical_min, f.usages});
    }
  }
  return formats;
}

std::string describe_collections(const HidReportDescriptor& d) {
  std::string s;
  for (const HidApplication& a : d.collections) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%susage page 0x%02x usage 0x%02x", s.empty() ? "" : ", ",
                  a.usage_page, a.usage);
    s += buf;
  }
  return s.empty() ? "no application collection" : s;
}

}  // namespace talkface::platform::input
