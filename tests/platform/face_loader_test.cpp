// The face loader: the default face and a LabelMe-labelled copy load; every malformed case of
// the table gives its own kind of error, naming the file, the key and the field; random damage
// never crashes it.
#include "face/face_loader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <functional>
#include <random>
#include <set>

#include "face/image_io.hpp"
#include "face/labelme.hpp"
#include "face_test_util.hpp"
#include "talkface/core/viseme.hpp"

namespace talkface {
namespace {

namespace pf = platform::face;
using pf::FaceIssue;
using test::FaceCopy;

pf::FaceLoadOptions structural_only() {
  pf::FaceLoadOptions o;
  o.check_fold_overs = false;
  return o;
}

TEST(FaceLoader, LoadsTheDefaultFaceWithNoFoldOversOverAll702Transitions) {
  const auto report = pf::load_face_report(test::default_face_dir().string());
  for (const auto& e : report.errors) ADD_FAILURE() << e.text();
  ASSERT_TRUE(report.face);
  const auto& face = *report.face;
  ASSERT_EQ(face.keys.size(), 27u);
  EXPECT_GE(face.width(), 512);
  EXPECT_GE(face.height(), 512);
  for (int v = 0; v < core::kVisemeCount; ++v) EXPECT_EQ(face.keys[std::size_t(v)].name, core::viseme_name(core::Viseme(v)));
  EXPECT_EQ(face.keys.back().name, "blink");
  EXPECT_EQ(report.transitions_checked, 27 * 26);
  EXPECT_EQ(report.fold_overs, 0);
}

TEST(FaceLoader, LoadsACopyLabelledInLabelMeFilesWithTheSamePoints) {
  const auto original = pf::load_face(test::default_face_dir().string(), structural_only());
  ASSERT_TRUE(original) << original.error().message;
  FaceCopy copy("labelme");
  auto m = copy.manifest();
  int i = 0;
  for (auto& [name, key] : m["keys"].items()) {
    const auto& k = original.value().keys[std::size_t(original.value().find_key(name))];
    const std::string image = key["image"];
    // Half name their LabelMe file, half rely on LabelMe's own naming beside the image.
    const std::string lm = (i % 2 == 0) ? name + "-labels.json" : image.substr(0, image.size() - 4) + ".json";
    copy.write_text(lm, pf::write_labelme(k.points, image, k.image.width, k.image.height));
    key.erase("points");
    if (i % 2 == 0) key["labelme"] = lm;
    ++i;
  }
  copy.write_manifest(m);
  const auto loaded = pf::load_face(copy.dir().string(), structural_only());
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_EQ(loaded.value().keys.size(), original.value().keys.size());
  for (std::size_t k = 0; k < loaded.value().keys.size(); ++k)
    for (int p = 0; p < core::kFeaturePointCount; ++p) {
      EXPECT_NEAR(loaded.value().keys[k].points[std::size_t(p)].x, original.value().keys[k].points[std::size_t(p)].x, 1e-3);
      EXPECT_NEAR(loaded.value().keys[k].points[std::size_t(p)].y, original.value().keys[k].points[std::size_t(p)].y, 1e-3);
    }
}

TEST(FaceLoader, ReadsJpegKeys) {
  FaceCopy copy("jpeg");
  auto img = pf::read_image((copy.dir() / "AA.png").string());
  ASSERT_TRUE(img) << img.error().message;
  ASSERT_TRUE(pf::write_jpeg((copy.dir() / "AA.jpg").string(), img.value()).ok());
  auto m = copy.manifest();
  m["keys"]["AA"]["image"] = "AA.jpg";
  copy.write_manifest(m);
  const auto loaded = pf::load_face(copy.dir().string(), structural_only());
  ASSERT_TRUE(loaded) << loaded.error().message;
  const auto& k = loaded.value().keys[std::size_t(loaded.value().find_key("AA"))];
  // JPEG is lossy; the decoded image is close to the PNG it came from.
  double err = 0;
  for (std::size_t b = 0; b < k.image.pixels.size(); ++b) err += std::abs(int(k.image.pixels[b]) - int(img.value().pixels[b]));
  EXPECT_LT(err / double(k.image.pixels.size()), 3.0);
}

// ---- malformed faces -------------------------------------------------------------------------

using Json = nlohmann::ordered_json;

std::string truncated(const std::string& s, double fraction) { return s.substr(0, std::size_t(double(s.size()) * fraction)); }

std::string write_labelme_for(const FaceCopy& c, const std::string& key) {
  auto m = c.manifest();
  core::FeaturePoints pts{};
  for (auto& [label, xy] : m["keys"][key]["points"].items())
    pts[std::size_t(*core::parse_feature_point(label))] = {xy[0].get<float>(), xy[1].get<float>()};
  m["keys"][key].erase("points");
  m["keys"][key]["labelme"] = key + ".json";
  c.write_manifest(m);
  const auto img = pf::read_image((c.dir() / (key + ".png")).string()).value();  // made for its image
  return pf::write_labelme(pts, key + ".png", img.width, img.height);
}

struct MalformedCase {
  const char* name;
  std::function<void(const FaceCopy&)> damage;
  std::set<FaceIssue> issues;  ///< exactly these kinds of error
  const char* key;             ///< the key the first error names
  const char* needle;          ///< text the first error contains (file or field)
  bool fold_check = false;
};

void edit(const FaceCopy& c, const std::function<void(Json&)>& f) {
  auto m = c.manifest();
  f(m);
  c.write_manifest(m);
}

const std::vector<MalformedCase>& malformed_cases() {
  static const std::vector<MalformedCase> cases = {
      {"image_missing", [](const FaceCopy& c) { test::fs::remove(c.dir() / "AA.png"); }, {FaceIssue::ImageMissing}, "AA", "AA.png"},
      {"image_truncated", [](const FaceCopy& c) { c.write_text("AE.png", truncated(c.read_text("AE.png"), 0.5)); },
       {FaceIssue::ImageCorrupt}, "AE", "AE.png"},
      {"image_corrupt_data",
       [](const FaceCopy& c) {
         std::string s = c.read_text("AH.png");
         for (std::size_t i = s.size() / 3; i < s.size() / 3 + 64; ++i) s[i] = char(s[i] ^ 0x5a);
         c.write_text("AH.png", s);
       },
       {FaceIssue::ImageCorrupt}, "AH", "AH.png"},
      {"image_not_an_image", [](const FaceCopy& c) { c.write_text("AO.png", "hello, I am text"); }, {FaceIssue::ImageCorrupt}, "AO", "not a PNG or JPEG"},
      {"jpeg_truncated",
       [](const FaceCopy& c) {
         auto img = pf::read_image((c.dir() / "AW.png").string());
         (void)pf::write_jpeg((c.dir() / "AW.jpg").string(), img.value());
         c.write_text("AW.jpg", truncated(c.read_text("AW.jpg"), 0.6));
         edit(c, [](Json& m) { m["keys"]["AW"]["image"] = "AW.jpg"; });
       },
       {FaceIssue::ImageCorrupt}, "AW", "AW.jpg"},
      {"image_size_differs",
       [](const FaceCopy& c) {
         auto img = pf::read_image((c.dir() / "AY.png").string()).value();
         core::ImageRgba8 small(img.width - 12, img.height);
         for (int y = 0; y < small.height; ++y) std::copy_n(img.at(0, y), std::size_t(small.width) * 4, small.at(0, y));
         (void)pf::write_png((c.dir() / "AY.png").string(), small);
       },
       {FaceIssue::ImageSizeMismatch}, "AY", "900x512"},  // the 912x512 default face, 12 px narrower
      {"point_outside", [](const FaceCopy& c) { edit(c, [](Json& m) { m["keys"]["CH"]["points"]["chin"] = {1000.0, 20.0}; }); },
       {FaceIssue::PointOutside}, "CH", "keys.CH.points.chin"},
      {"label_missing", [](const FaceCopy& c) { edit(c, [](Json& m) { m["keys"]["EH"]["points"].erase("nose_tip"); }); },
       {FaceIssue::LabelMissing}, "EH", "nose_tip"},
      {"label_unknown", [](const FaceCopy& c) { edit(c, [](Json& m) { m["keys"]["ER"]["points"]["nose"] = {256.0, 300.0}; }); },
       {FaceIssue::LabelUnknown}, "ER", "keys.ER.points.nose"},
      {"label_duplicate_inline",
       [](const FaceCopy& c) {
         std::string s = c.read_text("face.json");
         const auto at = s.find("\"points\"", s.find("\"EY\""));
         s.insert(s.find('{', at) + 1, "\"chin\": [256.0, 420.0],");
         c.write_text("face.json", s);
       },
       {FaceIssue::LabelDuplicate}, "EY", "keys.EY.points.chin"},
      {"label_duplicate_labelme",
       [](const FaceCopy& c) {
         auto doc = Json::parse(write_labelme_for(c, "F"));
         doc["shapes"].push_back(doc["shapes"][3]);
         c.write_text("F.json", doc.dump(1));
       },
       {FaceIssue::LabelDuplicate}, "F", "F.json"},
      {"labelme_shape_not_a_point",
       [](const FaceCopy& c) {
         auto doc = Json::parse(write_labelme_for(c, "HH"));
         doc["shapes"][0]["shape_type"] = "polygon";
         c.write_text("HH.json", doc.dump(1));
       },
       {FaceIssue::ShapeType, FaceIssue::LabelMissing}, "HH", "shapes[0]"},
      {"labelme_size_differs",
       [](const FaceCopy& c) {
         auto doc = Json::parse(write_labelme_for(c, "IH"));
         doc["imageWidth"] = 640;
         c.write_text("IH.json", doc.dump(1));
       },
       {FaceIssue::ImageSizeMismatch}, "IH", "IH.json"},
      {"labelme_file_missing", [](const FaceCopy& c) { (void)write_labelme_for(c, "IY"); }, {FaceIssue::FileUnreadable}, "IY", "IY.json"},
      {"labelme_syntax", [](const FaceCopy& c) { c.write_text("K.json", truncated(write_labelme_for(c, "K"), 0.5)); },
       {FaceIssue::JsonSyntax}, "K", "K.json"},
      {"points_absent", [](const FaceCopy& c) { edit(c, [](Json& m) { m["keys"]["NG"].erase("points"); }); },
       {FaceIssue::FieldMissing}, "NG", "keys.NG.points"},
      {"key_missing", [](const FaceCopy& c) { edit(c, [](Json& m) { m["keys"].erase("OW"); }); }, {FaceIssue::KeyMissing}, "OW", "keys.OW"},
      {"key_unknown", [](const FaceCopy& c) { edit(c, [](Json& m) { m["keys"]["ZZ"] = m["keys"]["OY"]; }); }, {FaceIssue::KeyUnknown}, "ZZ", "keys.ZZ"},
      {"schema_version_unknown", [](const FaceCopy& c) { edit(c, [](Json& m) { m["schema_version"] = 2; }); },
       {FaceIssue::SchemaVersion}, "", "schema_version"},
      {"schema_version_absent", [](const FaceCopy& c) { edit(c, [](Json& m) { m.erase("schema_version"); }); },
       {FaceIssue::SchemaVersion}, "", "schema_version"},
      {"manifest_syntax", [](const FaceCopy& c) { c.write_text("face.json", truncated(c.read_text("face.json"), 0.7)); },
       {FaceIssue::JsonSyntax}, "", "face.json"},
      {"manifest_missing", [](const FaceCopy& c) { test::fs::remove(c.dir() / "face.json"); }, {FaceIssue::FileUnreadable}, "", "face.json"},
      {"grid_invalid", [](const FaceCopy& c) { edit(c, [](Json& m) { m["grid"]["mouth_cols"] = 0; }); }, {FaceIssue::FieldType}, "", "grid.mouth_cols"},
      {"points_swapped",
       [](const FaceCopy& c) {
         // Lips crossed: the corners swapped, so the mouth would turn inside out between keys.
         edit(c, [](Json& m) {
           auto& p = m["keys"]["UW"]["points"];
           std::swap(p["mouth_left"], p["mouth_right"]);
           std::swap(p["lower_lip_left"], p["lower_lip_right"]);
         });
       },
       {FaceIssue::PointOrder}, "UW", "keys.UW.points.mouth_left"},
      {"points_fold_over",
       [](const FaceCopy& c) {
         // In order, but the right cheek labelled beside the nose: the face grid folds.
         edit(c, [](Json& m) {
           auto& p = m["keys"]["UW"]["points"];
           p["cheek_right"][0] = p["nose_tip"][0].get<double>() + 8.0;
         });
       },
       {FaceIssue::FoldOver}, "", "transition", true},
  };
  return cases;
}

class MalformedFace : public testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedFace, GivesItsOwnSpecificError) {
  const MalformedCase& mc = GetParam();
  FaceCopy copy(mc.name);
  mc.damage(copy);
  pf::FaceLoadOptions options;
  options.check_fold_overs = mc.fold_check;
  const auto report = pf::load_face_report(copy.dir().string(), options);
  EXPECT_FALSE(report.face);
  ASSERT_FALSE(report.errors.empty());
  std::set<FaceIssue> kinds;
  for (const auto& e : report.errors) kinds.insert(e.issue);
  EXPECT_EQ(kinds, mc.issues) << pf::join_face_errors(report.errors);
  const auto& first = report.errors.front();
  if (*mc.key != 0) {
    EXPECT_EQ(first.key, mc.key) << first.text();
  }
  EXPECT_NE(first.text().find(mc.needle), std::string::npos) << first.text();
  // load_face lists the same errors, one a line.
  const auto result = pf::load_face(copy.dir().string(), options);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message, pf::join_face_errors(report.errors));
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedFace, testing::ValuesIn(malformed_cases()),
                         [](const testing::TestParamInfo<MalformedCase>& i) { return std::string(i.param.name); });

TEST(FaceLoader, CollectsEveryErrorNotJustTheFirst) {
  FaceCopy copy("many");
  test::fs::remove(copy.dir() / "AA.png");
  edit(copy, [](Json& m) {
    m["keys"].erase("OW");
    m["keys"]["CH"]["points"]["chin"] = {1000.0, 20.0};
    m["keys"]["EH"]["points"].erase("nose_tip");
  });
  const auto report = pf::load_face_report(copy.dir().string(), structural_only());
  std::set<FaceIssue> kinds;
  for (const auto& e : report.errors) kinds.insert(e.issue);
  EXPECT_EQ(kinds, (std::set<FaceIssue>{FaceIssue::ImageMissing, FaceIssue::KeyMissing, FaceIssue::PointOutside,
                                        FaceIssue::LabelMissing}))
      << pf::join_face_errors(report.errors);
}

TEST(FaceLoader, RandomDamageNeverCrashes) {
  // Byte flips and cuts in the manifest, a LabelMe file and an image: every outcome is either a
  // face or errors, never a crash (run under the sanitizer preset too).
  std::mt19937 rng(20240611);
  FaceCopy copy("fuzz");
  const std::string lm = write_labelme_for(copy, "P");
  copy.write_text("P.json", lm);
  const std::string manifest = copy.read_text("face.json");
  const std::string png = copy.read_text("T.png");
  for (int round = 0; round < 60; ++round) {
    auto mangle = [&](std::string s) {
      const int edits = 1 + int(rng() % 6);
      for (int e = 0; e < edits && !s.empty(); ++e) {
        const std::size_t at = rng() % s.size();
        switch (rng() % 3) {
          case 0: s[at] = char(rng() & 0xff); break;
          case 1: s.erase(at, 1 + rng() % 16); break;
          default: s.resize(at); break;
        }
      }
      return s;
    };
    copy.write_text("face.json", round % 3 == 0 ? mangle(manifest) : manifest);
    copy.write_text("P.json", round % 3 == 1 ? mangle(lm) : lm);
    copy.write_text("T.png", round % 3 == 2 ? mangle(png) : png);
    const auto report = pf::load_face_report(copy.dir().string(), structural_only());
    EXPECT_EQ(report.face.has_value(), report.errors.empty());
  }
}

}  // namespace
}  // namespace talkface
