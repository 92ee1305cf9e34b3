// Run-time values. Scalars (bool, int, number) live inline and never allocate; strings,
// lists and records share immutable heap nodes, so copying a value is cheap.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/types.h"

namespace formica {

class Value;
using ValueList = std::vector<Value>;

struct RecordValue {
  Type type;  // a record type; fields[i] belongs to type.fields()[i]
  std::vector<Value> fields;
};

class Value {
 public:
  Value() = default;  // "nothing": the value of a pure trigger
  Value(bool b) : v_(b) {}                    // NOLINT(google-explicit-constructor)
  Value(int i) : v_(static_cast<int64_t>(i)) {}  // NOLINT
  Value(int64_t i) : v_(i) {}                 // NOLINT
  Value(double d) : v_(d) {}                  // NOLINT
  Value(const char* s) : v_(std::make_shared<const std::string>(s)) {}  // NOLINT
  Value(std::string s) : v_(std::make_shared<const std::string>(std::move(s))) {}  // NOLINT
  static Value list(ValueList items) { return Value(std::make_shared<const ValueList>(std::move(items))); }
  static Value record(Type type, std::vector<Value> fields) {
    return Value(std::make_shared<const RecordValue>(RecordValue{std::move(type), std::move(fields)}));
  }
  static Value vec2(double x, double z) { return record(Type::vec2(), {x, z}); }
  static Value pose(double x, double z, double heading) {
    return record(Type::pose(), {x, z, heading});
  }

  bool is_nothing() const { return v_.index() == 0; }
  bool is_bool() const { return v_.index() == 1; }
  bool is_int() const { return v_.index() == 2; }
  bool is_number() const { return v_.index() == 3; }
  bool is_numeric() const { return is_int() || is_number(); }
  bool is_string() const { return v_.index() == 4; }
  bool is_list() const { return v_.index() == 5; }
  bool is_record() const { return v_.index() == 6; }

  bool as_bool() const { return std::get<bool>(v_); }
  int64_t as_int() const { return std::get<int64_t>(v_); }
  /// A number, widening an int.
  double as_number() const {
    if (const double* d = std::get_if<double>(&v_)) return *d;
    return static_cast<double>(std::get<int64_t>(v_));
  }
  const std::string& as_string() const { return *std::get<4>(v_); }
  const ValueList& as_list() const { return *std::get<5>(v_); }
  const RecordValue& as_record() const { return *std::get<6>(v_); }
  /// Field i of a record value.
  const Value& field(size_t i) const { return as_record().fields[i]; }

  /// The type of this value (records carry theirs; an empty list is list<any>).
  Type type() const;
  /// Human-readable: 1.5, 3, true, "text", [1, 2], {x: 1, z: 2}
  std::string str() const;

  bool operator==(const Value& other) const;
  bool operator!=(const Value& other) const { return !(*this == other); }

 private:
  using Storage = std::variant<std::monostate, bool, int64_t, double, std::shared_ptr<const std::string>,
                               std::shared_ptr<const ValueList>, std::shared_ptr<const RecordValue>>;
  explicit Value(std::shared_ptr<const ValueList> l) : v_(std::move(l)) {}
  explicit Value(std::shared_ptr<const RecordValue> r) : v_(std::move(r)) {}
  Storage v_;
};

/// Converts a value to a port's type where the language allows it (int -> number).
Value widen(const Value& v, const Type& to);

}  // namespace formica
