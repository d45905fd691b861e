// One JSON document from text, with mvfit's error codes: Errc::format (empty
// input, syntax error), truncated (the text ends early), nonfinite (a number
// overflows a double). `source` names the input in messages.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mvfit::io {

nlohmann::json parse_json_document(const std::string& text, const std::string& source);

}  // namespace mvfit::io
