#include "makeface/face_folder.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <system_error>

#include "face/face_loader.hpp"
#include "face/labelme.hpp"
#include "io/output_file.hpp"
#include "video/png_writer.hpp"

namespace talkface::platform::makeface {
namespace {

namespace fs = std::filesystem;

core::Error fs_error(const std::string& path, const std::string& what, const std::error_code& ec) {
  return core::Error{path + ": " + what + ": " + ec.message()};
}

// Removes the temporary folder unless released: every early return below leaves nothing.
class TemporaryDir {
 public:
  explicit TemporaryDir(fs::path p) : path_(std::move(p)) {}
  ~TemporaryDir() {
    if (!path_.empty()) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  TemporaryDir(const TemporaryDir&) = delete;
  TemporaryDir& operator=(const TemporaryDir&) = delete;
  const fs::path& path() const { return path_; }
  void release() { path_.clear(); }

 private:
  fs::path path_;
};

}  // namespace

core::Status check_new_face_dir(const std::string& dir) {
  if (dir.empty()) return core::Error{"the output folder is empty"};
  const fs::path p(dir);
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) return core::Error{dir + ": exists and is not a folder"};
    if (!fs::is_empty(p, ec))
      return core::Error{dir +
                         ": exists and is not empty; make-face never replaces a face (it may "
                         "hold corrections made by hand): remove it or choose another --out"};
    return {};
  }
  const fs::path parent = fs::absolute(p, ec).parent_path();
  if (!fs::is_directory(parent, ec))
    return core::Error{dir + ": its parent folder " + parent.string() + " does not exist"};
  if (::access(parent.c_str(), W_OK) != 0)
    return core::Error{dir + ": cannot create in " + parent.string() + ": " + std::strerror(errno)};
  return {};
}

core::Status write_face_folder(const std::string& dir, const NewFace& face) {
  if (core::Status s = check_new_face_dir(dir); !s) return s;
  if (face.keys.empty()) return core::Error{dir + ": a face without keys"};
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(dir), ec).lexically_normal();
  const fs::path base = target.has_filename() ? target : target.parent_path();
  TemporaryDir tmp(base.parent_path() /
                   ("." + base.filename().string() + ".tmp-" + std::to_string(::getpid())));
  fs::remove_all(tmp.path(), ec);
  if (!fs::create_directory(tmp.path(), ec)) return fs_error(tmp.path(), "cannot create", ec);

  nlohmann::ordered_json manifest;
  manifest["schema_version"] = 1;
  manifest["name"] = face.name;
  if (!face.description.empty()) manifest["description"] = face.description;
  manifest["grid"] = {{"face_cols", face.grid.face_cols},
                      {"face_rows", face.grid.face_rows},
                      {"mouth_cols", face.grid.mouth_cols},
                      {"mouth_rows", face.grid.mouth_rows},
                      {"mouth_margin", face.grid.mouth_margin}};
  nlohmann::ordered_json keys = nlohmann::ordered_json::object();
  for (const NewKey& k : face.keys) {
    const std::string image = k.name + ".png";
    if (core::Status s = video::write_png((tmp.path() / image).string(), k.image); !s) return s;
    const std::string labels = face::write_labelme(k.points, image, k.image.width, k.image.height);
    if (core::Status s = write_output_file((tmp.path() / (k.name + ".json")).string(), labels); !s)
      return s;
    keys[k.name] = {{"image", image}, {"labelme", k.name + ".json"}};
  }
  manifest["keys"] = std::move(keys);
  const std::string json = manifest.dump(2) + "\n";
  if (core::Status s = write_output_file((tmp.path() / face::kManifestName).string(), json); !s)
    return s;
  if (!face.report.empty())
    if (core::Status s = write_output_file((tmp.path() / "make-face.txt").string(), face.report);
        !s)
      return s;

  // An empty DIR (checked above) is replaced by the finished folder; rename() takes an empty
  // directory as its target.
  fs::rename(tmp.path(), base, ec);
  if (ec) return fs_error(base.string(), "cannot rename " + tmp.path().string() + " to it", ec);
  tmp.release();
  return {};
}

}  // namespace talkface::platform::makeface
