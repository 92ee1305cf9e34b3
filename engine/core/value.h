// Run-time values. Scalars (bool, int, number) live inline and never allocate; strings,
// lists and records share immutable heap nodes, so copying a value is cheap.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/check.h"
#include "engine/core/types.h"

namespace formica {

class Value;
using ValueList = std::vector<Value>;

struct RecordValue {
  Type type;  // a record type; fields[i] belongs to type.fields()[i]
  std::vector<Value> fields;
};

class Value {
 public:
  Value() = default;                               // "nothing": the value of a pure trigger
  Value(bool b) : tag_(Tag::Bool) { b_ = b; }      // NOLINT(google-explicit-constructor)
  Value(int i) : tag_(Tag::Int) { i_ = i; }        // NOLINT
  Value(int64_t i) : tag_(Tag::Int) { i_ = i; }    // NOLINT
  Value(double d) : tag_(Tag::Number) { d_ = d; }  // NOLINT
  Value(const char* s) : Value(std::string(s)) {}  // NOLINT
  Value(std::string s)                             // NOLINT
      : tag_(Tag::String), heap_(std::make_shared<const std::string>(std::move(s))) {}
  static Value list(ValueList items) {
    Value v;
    v.tag_ = Tag::List;
    v.heap_ = std::make_shared<ValueList>(std::move(items));  // not const: see mutable_list
    return v;
  }
  static Value record(Type type, std::vector<Value> fields) {
    Value v;
    v.tag_ = Tag::Record;
    v.heap_ = std::make_shared<const RecordValue>(RecordValue{std::move(type), std::move(fields)});
    return v;
  }
  static Value vec2(double x, double z) { return record(Type::vec2(), {x, z}); }
  static Value pose(double x, double z, double heading) {
    return record(Type::pose(), {x, z, heading});
  }

  bool is_nothing() const { return tag_ == Tag::Nothing; }
  bool is_bool() const { return tag_ == Tag::Bool; }
  bool is_int() const { return tag_ == Tag::Int; }
  bool is_number() const { return tag_ == Tag::Number; }
  bool is_numeric() const { return tag_ == Tag::Int || tag_ == Tag::Number; }
  bool is_string() const { return tag_ == Tag::String; }
  bool is_list() const { return tag_ == Tag::List; }
  bool is_record() const { return tag_ == Tag::Record; }

  // Accessors assume the kind (the compiler typed every port); a wrong kind is a bug of
  // ours, never a user file's: FORMICA_ASSERT checks the kind in a FORMICA_CHECKED build
  // (test.sh runs the suite in one) and costs nothing elsewhere.
  bool as_bool() const {
    FORMICA_ASSERT(tag_ == Tag::Bool, "Value::as_bool on a value that is not a bool");
    return b_;
  }
  int64_t as_int() const {
    FORMICA_ASSERT(tag_ == Tag::Int, "Value::as_int on a value that is not an int");
    return i_;
  }
  /// A number, widening an int.
  double as_number() const {
    FORMICA_ASSERT(tag_ == Tag::Number || tag_ == Tag::Int,
                   "Value::as_number on a value that is not a number or an int");
    return tag_ == Tag::Number ? d_ : static_cast<double>(i_);
  }
  const std::string& as_string() const {
    FORMICA_ASSERT(tag_ == Tag::String, "Value::as_string on a value that is not a string");
    return *static_cast<const std::string*>(heap_.get());
  }
  const ValueList& as_list() const {
    FORMICA_ASSERT(tag_ == Tag::List, "Value::as_list on a value that is not a list");
    return *static_cast<const ValueList*>(heap_.get());
  }
  const RecordValue& as_record() const {
    FORMICA_ASSERT(tag_ == Tag::Record, "Value::as_record on a value that is not a record");
    return *static_cast<const RecordValue*>(heap_.get());
  }
  /// The items of a list, to change in place: this value's own when no other value shares
  /// them (a list an expression just made), else a copy it then owns. Values that share a
  /// list never see it change, so a list built by appending copies once, not per item.
  ValueList& mutable_list();
  /// Field i of a record value.
  const Value& field(size_t i) const {
    FORMICA_ASSERT(i < as_record().fields.size(), "Value::field past the record's fields");
    return as_record().fields[i];
  }

  /// Assigns a number in place: the hot path of arithmetic blocks (no heap, no dispatch).
  void set_number(double d) {
    if (heap_) heap_.reset();
    tag_ = Tag::Number;
    d_ = d;
  }

  /// set_number for a slot that only ever holds numbers (output 0 of a kernel block, see
  /// BlockInfo::on_number): no shared node to let go of, so two stores.
  void store_number(double d) {
    tag_ = Tag::Number;
    d_ = d;
  }

  /// The type of this value (records carry theirs; an empty list is list<any>).
  Type type() const;
  /// Human-readable: 1.5, 3, true, "text", [1, 2], {x: 1, z: 2}
  std::string str() const;
  /// Every number in it (fields and items too) is finite.
  bool finite() const {
    if (tag_ == Tag::Number) return std::isfinite(d_);
    return tag_ < Tag::List || finite_slow();
  }

  bool operator==(const Value& other) const;
  bool operator!=(const Value& other) const { return !(*this == other); }

 private:
  enum class Tag : unsigned char { Nothing, Bool, Int, Number, String, List, Record };
  bool finite_slow() const;
  Tag tag_ = Tag::Nothing;
  union {
    bool b_;
    int64_t i_;
    double d_ = 0;
  };
  std::shared_ptr<const void> heap_;  // string, list or record; immutable and shared
};

/// Converts a value to a port's type where the language allows it (int -> number).
Value widen(const Value& v, const Type& to);

/// The zero of a type: false, 0, 0.0, "", an empty list, a record of the zeros of its
/// fields; nothing for `any`, which has no zero. What a flow.latest field holds before its
/// input's first message.
Value zero_value(const Type& t);

}  // namespace formica
