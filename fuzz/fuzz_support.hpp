#pragma once
/// \file fuzz_support.hpp
/// Helpers shared by the libFuzzer targets: the input as text or bytes, and a check that aborts
/// (so libFuzzer reports a finding) when an invariant of a parser's result does not hold.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>

namespace talkface::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

inline std::span<const std::uint8_t> as_bytes(const std::uint8_t* data, std::size_t size) {
  return {data, size};
}

/// An invariant of the API failed: a finding, like a sanitizer report.
[[noreturn]] inline void invariant_failed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: invariant failed: %s\n", file, line, what);
  std::abort();
}

}  // namespace talkface::fuzz

#define TALKFACE_FUZZ_CHECK(cond) \
  ((cond) ? (void)0 : ::talkface::fuzz::invariant_failed(#cond, __FILE__, __LINE__))
