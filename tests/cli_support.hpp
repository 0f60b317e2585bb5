#pragma once
// What the tests that run the talkface binary share: a scratch folder, a file's bytes, shell
// quoting, and a command's exit status. Test-only code.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace talkface::test {

/// $TMPDIR/talkface_NAME_PID, created (the PID keeps parallel test binaries apart).
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("talkface_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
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
