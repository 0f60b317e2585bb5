#include "face/json_strict.hpp"

#include <cmath>
#include <set>

namespace talkface::platform::face {

std::string_view face_issue_name(FaceIssue issue) {
  switch (issue) {
    case FaceIssue::FileUnreadable: return "file-unreadable";
    case FaceIssue::JsonSyntax: return "json-syntax";
    case FaceIssue::DuplicateField: return "duplicate-field";
    case FaceIssue::SchemaVersion: return "schema-version";
    case FaceIssue::FieldMissing: return "field-missing";
    case FaceIssue::FieldType: return "field-type";
    case FaceIssue::KeyMissing: return "key-missing";
    case FaceIssue::KeyUnknown: return "key-unknown";
    case FaceIssue::ImageMissing: return "image-missing";
    case FaceIssue::ImageCorrupt: return "image-corrupt";
    case FaceIssue::ImageSizeMismatch: return "image-size-mismatch";
    case FaceIssue::PointOutside: return "point-outside";
    case FaceIssue::LabelMissing: return "label-missing";
    case FaceIssue::LabelDuplicate: return "label-duplicate";
    case FaceIssue::LabelUnknown: return "label-unknown";
    case FaceIssue::PointOrder: return "point-order";
    case FaceIssue::ShapeType: return "shape-type";
    case FaceIssue::FoldOver: return "fold-over";
    case FaceIssue::WarpInvalid: return "warp-invalid";
  }
  return "unknown";
}

std::string FaceError::text() const {
  std::string s;
  auto add = [&s](const std::string& part) {
    if (part.empty()) return;
    if (!s.empty()) s += ": ";
    s += part;
  };
  add(file);
  if (!key.empty()) add("key " + key);
  add(field);
  add(reason);
  return s;
}

std::string join_face_errors(const std::vector<FaceError>& errors) {
  std::string s;
  for (const auto& e : errors) {
    if (!s.empty()) s += '\n';
    s += "error: " + e.text();
  }
  return s;
}

namespace detail {

std::optional<nlohmann::json> parse_json_strict(std::string_view text, const std::string& file,
                                                const std::string& key,
                                                std::vector<FaceError>& errors) {
  // The parser callback sees every object key in order; a stack of frames, one per open
  // object or array, finds the duplicates and knows the dotted path that leads to them.
  struct Frame {
    std::set<std::string> keys;
    std::string last_key;
    bool is_array = false;
  };
  std::vector<Frame> open;
  std::vector<std::string> duplicates;
  auto path_to = [&open](const std::string& leaf) {
    std::string p;
    for (std::size_t i = 0; i + 1 < open.size(); ++i) {
      if (!p.empty()) p += '.';
      p += open[i].is_array ? std::string("[]") : open[i].last_key;
    }
    if (!p.empty()) p += '.';
    return p + leaf;
  };
  auto callback = [&](int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start: open.push_back({}); break;
      case E::array_start: open.push_back({{}, {}, true}); break;
      case E::object_end:
      case E::array_end:
        if (!open.empty()) open.pop_back();
        break;
      case E::key:
        if (!open.empty() && parsed.is_string()) {
          const auto& name = parsed.get_ref<const std::string&>();
          open.back().last_key = name;
          if (!open.back().keys.insert(name).second) duplicates.push_back(path_to(name));
        }
        break;
      case E::value: break;
    }
    return true;
  };
  nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), callback,
                                             /*allow_exceptions=*/false, /*ignore_comments=*/false);
  if (doc.is_discarded()) {
    // Without exceptions nlohmann gives no position; find the first offending byte with a
    // SAX pass that records it.
    struct Locator : nlohmann::json_sax<nlohmann::json> {
      std::size_t pos = 0;
      std::string what;
      bool null() override { return true; }
      bool boolean(bool) override { return true; }
      bool number_integer(number_integer_t) override { return true; }
      bool number_unsigned(number_unsigned_t) override { return true; }
      bool number_float(number_float_t, const string_t&) override { return true; }
      bool string(string_t&) override { return true; }
      bool binary(binary_t&) override { return true; }
      bool start_object(std::size_t) override { return true; }
      bool key(string_t&) override { return true; }
      bool end_object() override { return true; }
      bool start_array(std::size_t) override { return true; }
      bool end_array() override { return true; }
      bool parse_error(std::size_t p, const std::string&,
                       const nlohmann::detail::exception& ex) override {
        pos = p;
        what = ex.what();
        return false;
      }
    } locator;
    nlohmann::json::sax_parse(text.begin(), text.end(), &locator,
                              nlohmann::json::input_format_t::json,
                              /*strict=*/true);
    std::string reason = "invalid JSON";
    if (!locator.what.empty()) {
      // nlohmann's message is "[json.exception.parse_error.101] parse error at line 3, column 5:
      // ..."
      auto at = locator.what.find("parse error");
      reason += ": " + (at == std::string::npos ? locator.what : locator.what.substr(at));
    }
    errors.push_back({FaceIssue::JsonSyntax, file, key, "", reason});
    return std::nullopt;
  }
  for (const auto& d : duplicates)
    errors.push_back(
        {FaceIssue::DuplicateField, file, key, d, "field given more than once in one object"});
  return doc;
}

std::string json_type_name(const nlohmann::json& v) { return v.type_name(); }

std::optional<double> json_number(const nlohmann::json& v) {
  if (!v.is_number()) return std::nullopt;
  const double d = v.get<double>();
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

}  // namespace detail
}  // namespace talkface::platform::face
