#pragma once
// Shared by the face tests: the generated default face, and scratch copies of it to break.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace talkface::test {

namespace fs = std::filesystem;

inline fs::path default_face_dir() { return fs::path(TALKFACE_BUILD_ASSETS_DIR) / "faces" / "default"; }

/// A fresh copy of the default face in its own temporary folder, removed at the end.
class FaceCopy {
 public:
  explicit FaceCopy(const std::string& tag) {
    dir_ = fs::temp_directory_path() / ("talkface_face_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::copy(default_face_dir(), dir_, fs::copy_options::recursive);
  }
  ~FaceCopy() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }
  nlohmann::ordered_json manifest() const {
    std::ifstream in(dir_ / "face.json");
    return nlohmann::ordered_json::parse(in);
  }
  void write_manifest(const nlohmann::ordered_json& j) const { write_text("face.json", j.dump(2)); }
  std::string read_text(const std::string& name) const {
    std::ifstream in(dir_ / name, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void write_text(const std::string& name, const std::string& text) const {
    std::ofstream out(dir_ / name, std::ios::binary | std::ios::trunc);
    out << text;
  }

 private:
  fs::path dir_;
};

}  // namespace talkface::test
