#include "engine/json/json_reader.h"

namespace formica {

const char* json_kind_name(const JsonNode& value) {
  switch (value.type()) {
    case JsonNode::value_t::object:
      return "an object";
    case JsonNode::value_t::array:
      return "a list";
    case JsonNode::value_t::string:
      return "a string";
    case JsonNode::value_t::boolean:
      return "a boolean";
    case JsonNode::value_t::null:
      return "null";
    default:
      return "a number";
  }
}

bool JsonReader::is(const JsonNode& value, JsonKind kind) {
  switch (kind) {
    case JsonKind::Object:
      return value.is_object();
    case JsonKind::List:
      return value.is_array();
    case JsonKind::String:
      return value.is_string();
    case JsonKind::Number:
      return value.is_number();
    case JsonKind::Boolean:
      return value.type() == JsonNode::value_t::boolean;
  }
  return false;
}

void JsonReader::wrong_kind(const JsonNode& value, JsonKind kind, const std::string& pointer,
                            const char* what) {
  const char* wanted = kind == JsonKind::Object   ? "an object"
                       : kind == JsonKind::List   ? "a list"
                       : kind == JsonKind::String ? "a string"
                       : kind == JsonKind::Number ? "a number"
                                                  : "true or false";
  std::string message = std::string(what) + " must be " + wanted;
  if (wording_ == Wording::Full) message += std::string(", not ") + json_kind_name(value);
  diags_.add("E008", at(pointer), std::move(message));
}

void JsonReader::unknown_key(std::string_view key, const std::string& pointer,
                             const std::vector<std::string>& allowed, const char* what) {
  diags_.add("E009", key_at(pointer + "/" + json_pointer_escape(key)),
             "unknown key '" + std::string(key) + "' in " + what,
             [&] { return did_you_mean(key, allowed); });
}

}  // namespace formica
