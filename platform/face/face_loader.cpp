#include "face/face_loader.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "face/image_io.hpp"
#include "face/json_strict.hpp"
#include "face/labelme.hpp"
#include "face/point_check.hpp"
#include "io/file_io.hpp"
#include "talkface/core/viseme.hpp"
#include "talkface/core/warp/fold_check.hpp"

namespace talkface::platform::face {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// One key while loading: what was read, and whether it is whole.
struct KeyDraft {
  std::string name;
  std::string image_file;  ///< relative to the face folder, for messages
  core::ImageRgba8 image;
  bool image_ok = false;
  std::vector<LabelledPoint> points;
  std::string points_file;  ///< where the points came from (face.json or a LabelMe file)
  int labelme_width = 0;    ///< sizes a LabelMe file claims, 0 when absent
  int labelme_height = 0;
};

class Loader {
 public:
  Loader(fs::path dir, FaceLoadReport& report) : dir_(std::move(dir)), report_(report) {}

  void error(FaceIssue issue, std::string file, std::string key, std::string field,
             std::string reason) {
    report_.errors.push_back(
        {issue, std::move(file), std::move(key), std::move(field), std::move(reason)});
  }

  std::optional<core::FaceModel> run(const fs::path& manifest) {
    auto text = read_text_file(manifest.string());
    if (!text) {
      error(FaceIssue::FileUnreadable, manifest.string(), "", "",
            "cannot read the manifest (" + text.error().message + ")");
      return std::nullopt;
    }
    return run_text(text.value(), manifest.filename().string());
  }

  /// The manifest already read: `mfile` names it in messages; images and LabelMe files are
  /// still read from the face folder.
  std::optional<core::FaceModel> run_text(std::string_view text, const std::string& mfile) {
    auto doc = detail::parse_json_strict(text, mfile, "", report_.errors);
    if (!doc) return std::nullopt;
    // A label given twice inline is a JSON field given twice; name it as the label problem.
    for (auto& e : report_.errors) {
      if (e.issue != FaceIssue::DuplicateField || e.field.rfind("keys.", 0) != 0) continue;
      const auto dot = e.field.find('.', 5);
      if (dot == std::string::npos || e.field.compare(dot, 8, ".points.") != 0) continue;
      e.issue = FaceIssue::LabelDuplicate;
      e.key = e.field.substr(5, dot - 5);
      e.reason = "label \"" + e.field.substr(dot + 8) + "\" given twice";
    }
    if (!doc->is_object()) {
      error(FaceIssue::FieldType, mfile, "", "", "the manifest must be a JSON object");
      return std::nullopt;
    }
    // The version decides how everything else reads, so an unknown one stops here.
    auto ver = doc->find("schema_version");
    if (ver == doc->end()) {
      error(FaceIssue::SchemaVersion, mfile, "", "schema_version",
            "missing (this loader reads version 1)");
      return std::nullopt;
    }
    if (!ver->is_number_integer() || ver->get<long long>() != kFaceSchemaVersion) {
      error(FaceIssue::SchemaVersion, mfile, "", "schema_version",
            "unknown version " + ver->dump() + " (this loader reads version 1)");
      return std::nullopt;
    }
    core::FaceModel face;
    face.name = dir_.filename().string();
    if (auto n = doc->find("name"); n != doc->end()) {
      if (n->is_string() && !n->get<std::string>().empty())
        face.name = n->get<std::string>();
      else
        error(FaceIssue::FieldType, mfile, "", "name", "must be a non-empty string");
    }
    if (auto g = doc->find("grid"); g != doc->end()) read_grid(*g, mfile, face.grid);

    auto keys = doc->find("keys");
    if (keys == doc->end()) {
      error(FaceIssue::FieldMissing, mfile, "", "keys", "no \"keys\" object");
      return std::nullopt;
    }
    if (!keys->is_object()) {
      error(FaceIssue::FieldType, mfile, "", "keys",
            "must be an object of key name to key, not " + detail::json_type_name(*keys));
      return std::nullopt;
    }
    std::vector<KeyDraft> drafts;
    for (auto it = keys->begin(); it != keys->end(); ++it) {
      const std::string& name = it.key();
      if (!core::parse_viseme(name) && name != kBlinkKey) {
        error(FaceIssue::KeyUnknown, mfile, name, "keys." + name,
              "not a viseme name (CH, K, T, P, ..., CM) nor \"blink\"");
        continue;
      }
      drafts.push_back(read_key(name, it.value(), mfile));
    }
    for (int v = 0; v < core::kVisemeCount; ++v) {
      const std::string name(core::viseme_name(core::Viseme(v)));
      if (!keys->contains(name))
        error(FaceIssue::KeyMissing, mfile, name, "keys." + name, "the viseme key is missing");
    }
    check_sizes(drafts);
    for (auto& d : drafts) check_points(d, face.keys.emplace_back());
    if (!report_.errors.empty()) return std::nullopt;

    // Viseme order, then blink: key index i of the first 26 is viseme i.
    auto rank = [](const std::string& n) {
      auto v = core::parse_viseme(n);
      return v ? int(*v) : core::kVisemeCount;
    };
    for (std::size_t i = 0; i < drafts.size(); ++i) face.keys[i].image = std::move(drafts[i].image);
    std::stable_sort(face.keys.begin(), face.keys.end(),
                     [&](const core::FaceKey& a, const core::FaceKey& b) {
                       return rank(a.name) < rank(b.name);
                     });
    return face;
  }

 private:
  void read_grid(const json& g, const std::string& mfile, core::GridSettings& grid) {
    if (!g.is_object()) {
      error(FaceIssue::FieldType, mfile, "", "grid", "must be an object");
      return;
    }
    struct IntField {
      const char* name;
      int* target;
    };
    for (IntField f :
         {IntField{"face_cols", &grid.face_cols}, IntField{"face_rows", &grid.face_rows},
          IntField{"mouth_cols", &grid.mouth_cols}, IntField{"mouth_rows", &grid.mouth_rows}}) {
      auto it = g.find(f.name);
      if (it == g.end()) continue;
      if (!it->is_number_integer() || it->get<long long>() < 1 || it->get<long long>() > 64)
        error(FaceIssue::FieldType, mfile, "", std::string("grid.") + f.name,
              "must be an integer from 1 to 64");
      else
        *f.target = it->get<int>();
    }
    if (auto it = g.find("mouth_margin"); it != g.end()) {
      auto m = detail::json_number(*it);
      if (!m || *m < 0 || *m > 0.5)
        error(FaceIssue::FieldType, mfile, "", "grid.mouth_margin",
              "must be a number from 0 to 0.5 (fraction of the image height)");
      else
        grid.mouth_margin = float(*m);
    }
    for (auto it = g.begin(); it != g.end(); ++it)
      if (it.key() != "face_cols" && it.key() != "face_rows" && it.key() != "mouth_cols" &&
          it.key() != "mouth_rows" && it.key() != "mouth_margin")
        error(FaceIssue::FieldType, mfile, "", "grid." + it.key(), "unknown grid setting");
  }

  KeyDraft read_key(const std::string& name, const json& k, const std::string& mfile) {
    KeyDraft d;
    d.name = name;
    const std::string base = "keys." + name;
    if (!k.is_object()) {
      error(FaceIssue::FieldType, mfile, name, base,
            "a key must be an object with \"image\" and its points");
      return d;
    }
    auto img = k.find("image");
    if (img == k.end() || !img->is_string() || img->get<std::string>().empty()) {
      error(img == k.end() ? FaceIssue::FieldMissing : FaceIssue::FieldType, mfile, name,
            base + ".image",
            "needs the image file name (PNG or JPEG, relative to the face folder)");
    } else {
      d.image_file = img->get<std::string>();
      read_image_of(d);
    }
    auto pts = k.find("points");
    auto lm = k.find("labelme");
    if (pts != k.end() && lm != k.end()) {
      error(FaceIssue::FieldType, mfile, name, base,
            "give either \"points\" or \"labelme\", not both");
      return d;
    }
    if (pts != k.end()) {
      read_inline_points(d, *pts, mfile, base + ".points");
      return d;
    }
    std::string lm_file;
    if (lm != k.end()) {
      if (!lm->is_string() || lm->get<std::string>().empty()) {
        error(FaceIssue::FieldType, mfile, name, base + ".labelme",
              "must be a LabelMe JSON file name");
        return d;
      }
      lm_file = lm->get<std::string>();
    } else if (!d.image_file.empty()) {
      // LabelMe saves its file beside the image with the image's stem: AA.jpg -> AA.json.
      lm_file = fs::path(d.image_file).replace_extension(".json").string();
      if (!fs::exists(dir_ / lm_file)) {
        error(FaceIssue::FieldMissing, mfile, name, base + ".points",
              "no inline \"points\", no \"labelme\" file and no " + lm_file + " beside the image");
        return d;
      }
    } else {
      return d;
    }
    read_labelme_points(d, lm_file);
    return d;
  }

  void read_image_of(KeyDraft& d) {
    const fs::path path = dir_ / d.image_file;
    auto bytes = read_file(path.string());
    if (!bytes) {
      error(FaceIssue::ImageMissing, d.image_file, d.name, "keys." + d.name + ".image",
            "cannot read the image (" + bytes.error().message + ")");
      return;
    }
    auto image = decode_image(bytes.value(), d.image_file);
    if (!image) {
      // decode_image names the file first; keep only its reason here.
      std::string reason = image.error().message;
      if (reason.rfind(d.image_file + ": ", 0) == 0)
        reason = reason.substr(d.image_file.size() + 2);
      error(FaceIssue::ImageCorrupt, d.image_file, d.name, "keys." + d.name + ".image", reason);
      return;
    }
    d.image = std::move(image).value();
    d.image_ok = true;
  }

  void read_inline_points(KeyDraft& d, const json& pts, const std::string& mfile,
                          const std::string& field) {
    d.points_file = mfile;
    if (!pts.is_object()) {
      error(FaceIssue::FieldType, mfile, d.name, field, "must be an object of label to [x, y]");
      return;
    }
    for (auto it = pts.begin(); it != pts.end(); ++it) {
      const json& p = it.value();
      auto x = p.is_array() && p.size() == 2 ? detail::json_number(p[0]) : std::nullopt;
      auto y = p.is_array() && p.size() == 2 ? detail::json_number(p[1]) : std::nullopt;
      if (!x || !y) {
        error(FaceIssue::FieldType, mfile, d.name, field + "." + it.key(),
              "must be [x, y] with finite numbers (pixels)");
        continue;
      }
      d.points.push_back({it.key(), {float(*x), float(*y)}, field + "." + it.key()});
    }
  }

  void read_labelme_points(KeyDraft& d, const std::string& lm_file) {
    // points_file stays empty until the file is read, so that an unreadable file is one error,
    // not seventeen missing labels as well.
    auto text = read_text_file((dir_ / lm_file).string());
    if (!text) {
      error(FaceIssue::FileUnreadable, lm_file, d.name, "keys." + d.name + ".labelme",
            "cannot read the LabelMe file (" + text.error().message + ")");
      return;
    }
    auto doc = parse_labelme(text.value(), lm_file, d.name, report_.errors);
    if (!doc) return;
    d.points_file = lm_file;
    d.points = std::move(doc->points);
    d.labelme_width = doc->image_width;
    d.labelme_height = doc->image_height;
  }

  void check_sizes(const std::vector<KeyDraft>& drafts) {
    // The reference is CM (the rest pose every face has), else the first key that loaded.
    const KeyDraft* ref = nullptr;
    for (const auto& d : drafts)
      if (d.image_ok && (ref == nullptr || d.name == "CM")) {
        ref = &d;
        if (d.name == "CM") break;
      }
    for (const auto& d : drafts) {
      if (!d.image_ok) continue;
      if (&d != ref && (d.image.width != ref->image.width || d.image.height != ref->image.height))
        error(FaceIssue::ImageSizeMismatch, d.image_file, d.name, "keys." + d.name + ".image",
              "image is " + size_text(d.image.width, d.image.height) + ", key " + ref->name +
                  " is " + size_text(ref->image.width, ref->image.height) +
                  "; all keys must have one size");
      if ((d.labelme_width != 0 && d.labelme_width != d.image.width) ||
          (d.labelme_height != 0 && d.labelme_height != d.image.height))
        error(FaceIssue::ImageSizeMismatch, d.points_file, d.name, "imageWidth/imageHeight",
              "the LabelMe file was made for a " + size_text(d.labelme_width, d.labelme_height) +
                  " image, " + d.image_file + " is " + size_text(d.image.width, d.image.height));
    }
  }

  void check_points(const KeyDraft& d, core::FaceKey& key) {
    key.name = d.name;
    if (d.points_file.empty()) return;  // no point source: already reported
    const CheckedPoints c =
        face::check_points(d.points, d.points_file, d.name, d.image_ok ? d.image.width : 0,
                           d.image_ok ? d.image.height : 0, report_.errors);
    key.points = c.points;
  }

  fs::path dir_;
  FaceLoadReport& report_;
};

/// Every ordered transition through the warp engine's own check (fold_check.hpp), with the
/// settings the player will use. A transition folds when either of its two passes does.
void check_folds(const core::FaceModel& face, const FaceLoadOptions& options,
                 FaceLoadReport& report) {
  const std::string mfile = fs::path(report.manifest_path).filename().string();
  auto folds = core::check_fold_overs(face, options.warp);
  if (!folds) {
    report.errors.push_back({FaceIssue::WarpInvalid, mfile, "", "", folds.error().message});
    return;
  }
  const auto& f = folds.value();
  report.transitions_checked = f.pairs_checked;
  report.fold_overs = f.pairs_folded;
  int listed = 0;
  for (const auto& pair : f.folded) {
    if (listed++ == options.max_fold_errors_listed) break;
    const auto& a = face.keys[std::size_t(pair.key_a)].name;
    const auto& b = face.keys[std::size_t(pair.key_b)].name;
    report.errors.push_back({FaceIssue::FoldOver, mfile, a, "transition " + a + "->" + b,
                             std::to_string(pair.triangles) +
                                 " mesh triangles fold over; check the order of the points of " +
                                 a + " and " + b + " (left and right swapped? lips crossed?)"});
  }
  if (f.pairs_folded > options.max_fold_errors_listed)
    report.errors.push_back({FaceIssue::FoldOver, mfile, "", "",
                             "... and " +
                                 std::to_string(f.pairs_folded - options.max_fold_errors_listed) +
                                 " more folding transitions (" + std::to_string(f.pairs_folded) +
                                 " of " + std::to_string(f.pairs_checked) + ")"});
}

// What both entry points do with a parsed face: the fold check when asked, then the face is the
// report's only if no error was found.
void finish_report(std::optional<core::FaceModel> face, const FaceLoadOptions& options,
                   FaceLoadReport& report) {
  if (!face || !report.errors.empty()) return;
  if (options.check_fold_overs) {
    check_folds(*face, options, report);
    if (!report.errors.empty()) return;
  }
  report.face = std::move(*face);
}

}  // namespace

FaceLoadReport load_face_report(const std::string& dir, const FaceLoadOptions& options) {
  FaceLoadReport report;
  std::error_code ec;
  fs::path manifest = dir;
  if (fs::is_directory(manifest, ec)) manifest /= kManifestName;
  report.manifest_path = manifest.string();
  Loader loader(manifest.parent_path().empty() ? fs::path(".") : manifest.parent_path(), report);
  auto face = loader.run(manifest);
  finish_report(std::move(face), options, report);
  return report;
}

FaceLoadReport load_face_report_from_text(std::string_view manifest_text, const std::string& dir,
                                          const FaceLoadOptions& options) {
  FaceLoadReport report;
  const fs::path folder = dir.empty() ? fs::path(".") : fs::path(dir);
  report.manifest_path = (folder / kManifestName).string();
  Loader loader(folder, report);
  auto face = loader.run_text(manifest_text, kManifestName);
  finish_report(std::move(face), options, report);
  return report;
}

core::Result<core::FaceModel> load_face(const std::string& dir, const FaceLoadOptions& options) {
  FaceLoadReport report = load_face_report(dir, options);
  if (!report.face) return core::Error{join_face_errors(report.errors)};
  return std::move(*report.face);
}

std::string default_face_dir() {
  if (const char* env = std::getenv("TALKFACE_FACE_DIR"); env != nullptr && *env != 0) return env;
  std::error_code ec;
#ifdef TALKFACE_BUILD_FACE_DIR
  if (fs::exists(fs::path(TALKFACE_BUILD_FACE_DIR) / kManifestName, ec))
    return TALKFACE_BUILD_FACE_DIR;
#endif
  return TALKFACE_INSTALLED_FACE_DIR;
}

}  // namespace talkface::platform::face
