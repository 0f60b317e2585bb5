// check_output_file / check_output_folder: what can be written passes and leaves the folder as
// it was (no probe left, an existing file's bytes kept); what cannot fails with the path and
// the reason. The refusals are ones that hold for root too (CI runs as root): a missing folder,
// a file where a folder should be, a folder where a file should be, /proc refusing new files.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include "io/output_check.hpp"

namespace {

namespace fs = std::filesystem;
using talkface::platform::check_output_file;
using talkface::platform::check_output_folder;

class OutputCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("talkface_output_check_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "folder");
    std::ofstream(dir_ / "file") << "keep me";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& rel) const { return (dir_ / rel).string(); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) names.push_back(e.path().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

struct Case {
  const char* name;
  bool folder;       ///< check_output_folder, else check_output_file
  const char* path;  ///< "@" stands for the test's scratch folder
  const char* error;  ///< "" when it passes, else the message ("@" as above); "…: " a prefix
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class OutputCheckCases : public OutputCheck, public ::testing::WithParamInterface<Case> {};

std::string expand(std::string s, const std::string& dir) {
  for (std::size_t p; (p = s.find('@')) != std::string::npos;) s.replace(p, 1, dir);
  return s;
}

TEST_P(OutputCheckCases, PassOrSayWhy) {
  const Case& c = GetParam();
  const auto before = listing();
  const std::string path = expand(c.path, dir_.string());
  const auto st = c.folder ? check_output_folder(path) : check_output_file(path);
  if (*c.error == '\0') {
    EXPECT_TRUE(st.ok()) << st.error().message;
  } else {
    ASSERT_FALSE(st.ok()) << path << " passed";
    const std::string want = expand(c.error, dir_.string()), got = st.error().message;
    if (want.ends_with(": "))  // the reason is the OS's, which varies: the prefix and a reason
      EXPECT_TRUE(got.rfind(want, 0) == 0 && got.size() > want.size()) << got;
    else
      EXPECT_EQ(got, want);
  }
  EXPECT_EQ(listing(), before) << "the check left something behind or took something away";
  std::ifstream in(dir_ / "file");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "keep me");
}

INSTANTIATE_TEST_SUITE_P(
    Paths, OutputCheckCases,
    ::testing::Values(
        Case{"new_file", false, "@/out.y4m", ""},
        Case{"existing_file_kept", false, "@/file", ""},
        Case{"dev_null", false, "/dev/null", ""},
        Case{"file_in_missing_folder", false, "@/no/such/x.y4m",
             "@/no/such/x.y4m: cannot create: folder @/no/such does not exist"},
        Case{"file_is_a_folder", false, "@/folder", "@/folder: cannot write: it is a folder"},
        Case{"file_under_a_file", false, "@/file/x.y4m", "@/file/x.y4m: cannot create: Not a directory"},
        Case{"file_in_proc", false, "/proc/talkface-x.y4m", "/proc/talkface-x.y4m: cannot create in /proc: "},
        Case{"empty_file_path", false, "", "an output file's path is empty"},
        Case{"existing_folder", true, "@/folder", ""},
        Case{"new_nested_folder", true, "@/a/b/c/", ""},
        Case{"folder_is_a_file", true, "@/file", "@/file: cannot write into: it is not a folder"},
        Case{"folder_under_a_file", true, "@/file/frames", "@/file/frames: cannot create: Not a directory"},
        Case{"folder_in_proc", true, "/proc/talkface-frames/a",
             "/proc/talkface-frames/a: cannot create in /proc: "}),
    [](const auto& p) { return std::string(p.param.name); });

}  // namespace
