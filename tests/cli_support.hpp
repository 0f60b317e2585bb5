#pragma once
// What the tests that run the talkface binary share: a scratch folder that is swept away after
// them, a file's bytes, shell quoting, and a command's exit status. Test-only code.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

namespace talkface::test {

/// Removes the scratch folders of a test binary when it exits, if every test in it passed; a
/// failing binary keeps them, and says where, so that what it wrote can be looked at. (CTest runs
/// each test case as its own process: without this every run left its renders and videos
/// behind, 7 GB of them in /tmp after a few days' runs.)
class ScratchSweeper {
 public:
  static ScratchSweeper& get() {
    // Ask for gtest's singleton first, so that it is built before this one and so outlives it.
    (void)::testing::UnitTest::GetInstance();
    static ScratchSweeper sweeper;
    return sweeper;
  }
  void add(const std::filesystem::path& p) {
    for (const auto& q : dirs_)
      if (q == p) return;
    dirs_.push_back(p);
  }
  ~ScratchSweeper() {
    const bool passed = ::testing::UnitTest::GetInstance()->Passed();
    for (const auto& p : dirs_) {
      if (!passed) {
        std::fprintf(stderr, "test scratch kept for inspection: %s\n", p.c_str());
        continue;
      }
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
    }
  }
  ScratchSweeper(const ScratchSweeper&) = delete;
  ScratchSweeper& operator=(const ScratchSweeper&) = delete;

 private:
  ScratchSweeper() = default;
  std::vector<std::filesystem::path> dirs_;
};

/// $TMPDIR/talkface_NAME_PID, created (the PID keeps parallel test binaries apart), and removed
/// when the binary exits with every test passed (ScratchSweeper).
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("talkface_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  ScratchSweeper::get().add(p);
  return p;
}

/// The whole file, or "" when it cannot be read.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// `s` as one word for /bin/sh, whatever it holds.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs `binary args` with standard output into `out` and standard error into `err` (files,
/// "/dev/null", or the same file for both); its exit status, or -1 if it did not exit.
inline int run_binary(const std::string& binary, const std::string& args, const std::string& out,
                      const std::string& err) {
  const std::string cmd = quote(binary) + " " + args + " > " + quote(out) +
                          (err == out ? std::string(" 2>&1") : " 2> " + quote(err));
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace talkface::test
