// Types of ports, parameters and expressions: bool, int, number, string, list<T>,
// records with named fields, and `any` for pass-through blocks.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace formica {

enum class Kind : unsigned char { Any, Bool, Int, Number, String, List, Record };

class Type;

struct Field {
  std::string name;
  std::shared_ptr<const Type> type;
};

/// A value type. Scalars carry no allocation; lists and records share an immutable node.
/// Records compare structurally (field names and types, in order); the name is for people.
class Type {
 public:
  Type() = default;  // any
  static Type any() { return Type(Kind::Any); }
  static Type boolean() { return Type(Kind::Bool); }
  static Type integer() { return Type(Kind::Int); }
  static Type number() { return Type(Kind::Number); }
  static Type string() { return Type(Kind::String); }
  static Type list(const Type& element);
  /// `record("pose", {{"x", number}, {"z", number}, {"heading", number}})`
  static Type record(std::string name, const std::vector<std::pair<std::string, Type>>& fields);

  /// Well-known records shared by blocks and the world.
  static const Type& vec2();   // vec2 {x, z}
  static const Type& pose();   // pose {x, z, heading}
  static const Type& fault();  // fault {block, code, message}

  Kind kind() const { return kind_; }
  bool is_any() const { return kind_ == Kind::Any; }
  bool is_numeric() const { return kind_ == Kind::Int || kind_ == Kind::Number; }
  const Type& element() const;  // list only
  const std::string& record_name() const;
  const std::vector<Field>& fields() const;  // record only
  /// Index of a record field, or -1.
  int field_index(std::string_view name) const;

  std::string str() const;        // "list<number>", "pose{x: number, z: number, heading: number}"
  std::string short_str() const;  // "pose" for named records

  bool operator==(const Type& other) const;
  bool operator!=(const Type& other) const { return !(*this == other); }

  /// Parses "number", "list<int>", "pose", "{a: number, b: pose}": all str() writes.
  static std::optional<Type> parse(std::string_view text);

 private:
  explicit Type(Kind k) : kind_(k) {}
  struct Node {
    Type* element = nullptr;
    std::string name;
    std::vector<Field> fields;
    ~Node();
  };
  Kind kind_ = Kind::Any;
  std::shared_ptr<const Node> node_;
};

/// May a value of type `from` flow into a port of type `to`? int widens to number,
/// anything flows into `any`, records and lists need equal shapes (elements widen).
bool assignable(const Type& from, const Type& to);

/// The type both of two types widen to (int+number -> number), if any.
std::optional<Type> common_type(const Type& a, const Type& b);

}  // namespace formica
