// One JSON document from text, with mvfit's error codes: Errc::format (empty
// input, syntax error), truncated (the text ends early), nonfinite (a number
// overflows a double). `source` names the input in messages.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mvfit::io {

nlohmann::json parse_json_document(const std::string& text, const std::string& source);

// Errc::format if arrays / objects nest deeper than 100 levels (no mvfit file
// nests more than 5). nlohmann parses any depth, but dump() and copies recurse:
// 100 000 nested arrays overflowed the stack when an error message quoted them.
// parse_json_document checks it; readers calling nlohmann::json::parse directly
// call it first.
void check_json_nesting(const std::string& text, const std::string& source);

}  // namespace mvfit::io
