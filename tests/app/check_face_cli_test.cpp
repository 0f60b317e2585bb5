// `talkface check-face` end to end on copies of the default face: a sound face passes and gets
// its contact sheet; one whose only fault is a fold still gets its sheet (it shows which points
// to move), with exit 6 and the fold named; one with a structural fault gets none.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using talkface::test::slurp;

std::string bin() {
  const char* env = std::getenv("TALKFACE_TEST_BIN");
  return env && *env ? env : TALKFACE_BIN;
}
fs::path face_dir() { return fs::path(TALKFACE_BUILD_ASSETS_DIR) / "faces/default"; }
fs::path scratch() { return talkface::test::scratch_dir("check_face_test"); }

struct Checked {
  int exit_code = -1;
  std::string log;
  fs::path sheet;
};

// A copy of the default face with one point of one key moved, checked with a contact sheet.
Checked check(const std::string& name, const std::string& key, const std::string& point, double dx,
              double dy) {
  const fs::path dir = scratch() / name;
  fs::remove_all(dir);
  fs::copy(face_dir(), dir, fs::copy_options::recursive);
  if (!key.empty()) {
    nlohmann::json face = nlohmann::json::parse(slurp(dir / "face.json"));
    auto& p = face["keys"][key]["points"][point];
    p[0] = p[0].get<double>() + dx;
    p[1] = p[1].get<double>() + dy;
    std::ofstream(dir / "face.json") << face.dump(1);
  }
  Checked c;
  c.sheet = scratch() / (name + ".png");
  const fs::path log = scratch() / (name + ".log");
  c.exit_code = talkface::test::run_binary(
      bin(), "check-face '" + dir.string() + "' --contact-sheet '" + c.sheet.string() + "'",
      log.string(), log.string());
  c.log = slurp(log);
  return c;
}

TEST(CheckFace, ASoundFacePassesWithItsSheet) {
  const Checked c = check("sound", "", "", 0, 0);
  EXPECT_EQ(c.exit_code, 0) << c.log;
  EXPECT_TRUE(fs::exists(c.sheet)) << c.log;
  EXPECT_NE(c.log.find("fold-overs: 0 of 702"), std::string::npos) << c.log;
}

TEST(CheckFace, AFaceThatFoldsStillGetsItsSheet) {
  // AA's lower lip's left side 21 px right, under the middle of the lip: the transitions to the
  // rounded mouths fold (AA->W, UW, OW; it folds from 20 to 22 px, beyond which the warp's
  // repair holds it; since the generated jaw carries its skin, AA's top of the upper lip moved
  // up no longer folds anywhere).
  const Checked c = check("folding", "AA", "lower_lip_left", 21, 0);
  EXPECT_EQ(c.exit_code, 6) << c.log;
  EXPECT_NE(c.log.find("transition AA->UW: "), std::string::npos) << c.log;
  EXPECT_NE(c.log.find("mesh triangles fold over"), std::string::npos) << c.log;
  EXPECT_TRUE(fs::exists(c.sheet)) << c.log;
  EXPECT_GT(fs::file_size(c.sheet), 10000u);
  EXPECT_NE(c.log.find("of the face above that fails"), std::string::npos) << c.log;
}

TEST(CheckFace, AFaceWithAPointOutOfOrderGetsNoSheet) {
  // AA's nose tip below the top of its upper lip: no mesh to draw.
  const Checked c = check("disordered", "AA", "nose_tip", 0, 45);
  EXPECT_EQ(c.exit_code, 6) << c.log;
  EXPECT_NE(c.log.find("nose_tip (460.7, 349.7) must be above upper_lip_top"), std::string::npos)
      << c.log;
  EXPECT_FALSE(fs::exists(c.sheet)) << c.log;
}

}  // namespace
