#pragma once
/// \file json_strict.hpp
/// JSON parsing for face files without exceptions escaping: syntax errors and fields that occur
/// twice in one object (which nlohmann::json would silently merge) are reported as FaceErrors.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "face/face_error.hpp"

namespace talkface::platform::face::detail {

/// Parses `text`; on a syntax error returns nullopt and appends one JsonSyntax error. Each
/// duplicated field appends a DuplicateField error (the document is still returned).
std::optional<nlohmann::json> parse_json_strict(std::string_view text, const std::string& file,
                                                const std::string& key,
                                                std::vector<FaceError>& errors);

/// The JSON type name of a value, for messages ("number", "string", ...).
std::string json_type_name(const nlohmann::json& v);

/// Reads a number from a JSON value that must be numeric and finite.
std::optional<double> json_number(const nlohmann::json& v);

}  // namespace talkface::platform::face::detail
