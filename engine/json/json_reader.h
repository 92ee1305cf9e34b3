// Reading the typed members of a parsed JSON file, with a diagnostic for each that is wrong:
// E008 a value of the wrong kind, E009 an unknown key. The diagram loader and the scenario
// loader both read through it, so that the same mistake is reported the same way.
//
//   JsonReader r(doc, diags);
//   const auto [id, type] = r.check_keys(block, "/blocks/3", {"id", "type"}, "a block");
//   std::string name = r.string(id, "/blocks/3", "id");
//
// Where a pointer (of the value read) is asked for, pass a string or a function that makes
// one: a pointer is used only by a diagnostic, and a function makes it only then.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/json/json_source.h"

namespace formica {

/// The kinds of value a member can be required to have.
enum class JsonKind : uint8_t { Object, List, String, Number, Boolean };

/// "an object", "a list", "a string", "a boolean", "null" or "a number": what a value is,
/// as messages say it.
const char* json_kind_name(const JsonNode& value);

class JsonReader {
 public:
  /// Whether a message about a value of the wrong kind also says what it is: "'doc' must be
  /// a string, not a number" (Full, diagrams) or "'doc' must be a string" (Short, scenarios).
  enum class Wording : uint8_t { Full, Short };

  JsonReader(const JsonDocument& doc, Diagnostics& diags, Wording wording = Wording::Full)
      : doc_(doc), diags_(diags), wording_(wording) {}

  const JsonDocument& doc() const { return doc_; }
  Diagnostics& diags() { return diags_; }
  /// Where the value (at) or the key (key_at) at a pointer is written.
  SourceLoc at(const std::string& pointer) const { return doc_.loc(pointer); }
  SourceLoc key_at(const std::string& pointer) const { return doc_.key_loc(pointer); }

  /// Whether value is of the kind; E008 "<what> must be <kind>" when it is not.
  template <class Pointer>
  bool expect(const JsonNode& value, JsonKind kind, const Pointer& pointer, const char* what) {
    if (is(value, kind)) return true;
    wrong_kind(value, kind, text(pointer), what);
    return false;
  }

  /// Reports every key of obj that allowed does not name (E009, with the closest as a hint),
  /// and returns the members it does name, in the order of allowed (nullopt for those obj
  /// does not have): one pass over the members instead of a lookup per key.
  template <size_t N, class Pointer>
  std::array<std::optional<JsonNode>, N> check_keys(const JsonNode& obj, const Pointer& pointer,
                                                    const std::string_view (&allowed)[N],
                                                    const char* what) {
    std::array<std::optional<JsonNode>, N> found;
    for (size_t i = 0; i < obj.size(); ++i) {
      const JsonNode member = obj[i];
      const auto known = std::find(std::begin(allowed), std::end(allowed), member.key());
      if (known != std::end(allowed)) {
        found[static_cast<size_t>(known - std::begin(allowed))] = member;
      } else {
        unknown_key(member.key(), text(pointer), {std::begin(allowed), std::end(allowed)}, what);
      }
    }
    return found;
  }

  /// The member `key` of the object at pointer, given as field (the member, or nullopt when
  /// the object has none): a string, else fallback (after E008 when it is something else).
  template <class Pointer>
  std::string string(const std::optional<JsonNode>& field, const Pointer& pointer, const char* key,
                     std::string fallback = {}) {
    if (!field) return fallback;
    if (!member_is(*field, JsonKind::String, pointer, key)) return fallback;
    return std::string(field->string());
  }
  template <class Pointer>
  std::optional<double> number(const std::optional<JsonNode>& field, const Pointer& pointer,
                               const char* key) {
    if (!field || !member_is(*field, JsonKind::Number, pointer, key)) return std::nullopt;
    return field->number();
  }
  template <class Pointer>
  std::optional<bool> boolean(const std::optional<JsonNode>& field, const Pointer& pointer,
                              const char* key) {
    if (!field || !member_is(*field, JsonKind::Boolean, pointer, key)) return std::nullopt;
    return field->boolean();
  }

  /// The same, given the object rather than the member.
  template <class Pointer>
  std::string string(const JsonNode& obj, const Pointer& pointer, const char* key,
                     std::string fallback = {}) {
    return string(obj.find(key), pointer, key, std::move(fallback));
  }
  template <class Pointer>
  std::optional<double> number(const JsonNode& obj, const Pointer& pointer, const char* key) {
    return number(obj.find(key), pointer, key);
  }
  template <class Pointer>
  std::optional<bool> boolean(const JsonNode& obj, const Pointer& pointer, const char* key) {
    return boolean(obj.find(key), pointer, key);
  }

  static bool is(const JsonNode& value, JsonKind kind);

 private:
  template <class Pointer>
  static std::string text(const Pointer& pointer) {
    if constexpr (std::is_invocable_v<const Pointer&>) {
      return pointer();
    } else {
      return std::string(pointer);
    }
  }
  template <class Pointer>
  bool member_is(const JsonNode& value, JsonKind kind, const Pointer& pointer, const char* key) {
    if (is(value, kind)) return true;
    wrong_kind(value, kind, text(pointer) + "/" + key, ("'" + std::string(key) + "'").c_str());
    return false;
  }
  void wrong_kind(const JsonNode& value, JsonKind kind, const std::string& pointer,
                  const char* what);
  void unknown_key(std::string_view key, const std::string& pointer,
                   const std::vector<std::string>& allowed, const char* what);

  const JsonDocument& doc_;
  Diagnostics& diags_;
  Wording wording_;
};

}  // namespace formica
