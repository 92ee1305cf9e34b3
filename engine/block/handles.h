// Named, typed handles to a block's ports and parameters. A block declares each one as a
// constant of its own struct and hands it to the descriptor, which checks at registration
// that the handle's index is the port's position and that its C++ type can carry the
// port's type. Fire and setup code then read and write through the handle:
//
//   struct LowPass {
//     static constexpr In<double> in{0};
//     static constexpr Out<double> out{0};
//     static constexpr Param<double> tau{0};
//     static BlockInfo info();  // .input(in, "in", ...).output(out, ...).param(tau, ...)
//   };
//   ... c.emit(out, filter(c[in], c[tau]));
//
// A handle is an index and a type tag, resolved at compile time: no name is looked up while
// a diagram runs, and using an output handle as an input, or a number as a string, does not
// build.
#pragma once

#include <concepts>
#include <cstdint>
#include <string>
#include <type_traits>

#include "engine/core/geometry.h"
#include "engine/core/types.h"
#include "engine/core/value.h"

namespace formica {

template <class T>
struct In {
  uint16_t index;
};
template <class T>
struct Out {
  uint16_t index;
};
template <class T>
struct Param {
  uint16_t index;
};

/// The inputs a block makes from its parameters in `on_ports` (Join's fields, Merge's
/// in1..inN). They follow the static inputs; item i is the i-th of them.
struct InputArray {};
/// The outputs a block makes in `on_ports` (If's cases and else, Switch's cases, the
/// operator's axes). They follow the static outputs, `error` included.
struct OutputArray {};

/// How a handle's C++ type reads from and writes to a Value, which declared types it may
/// stand for, and its name in descriptor errors. `Value` itself stands for any type: the block
/// reads the value as it is.
template <class T>
struct Slot;

template <>
struct Slot<double> {
  static constexpr const char* name = "double";
  static double read(const Value& v) { return v.as_number(); }
  static bool carries(const Type& t) { return t.kind() == Kind::Number; }
  static Type type() { return Type::number(); }
};
template <>
struct Slot<int64_t> {
  static constexpr const char* name = "int64_t";
  static int64_t read(const Value& v) { return v.as_int(); }
  static bool carries(const Type& t) { return t.kind() == Kind::Int; }
  static Type type() { return Type::integer(); }
};
template <>
struct Slot<bool> {
  static constexpr const char* name = "bool";
  static bool read(const Value& v) { return v.as_bool(); }
  static bool carries(const Type& t) { return t.kind() == Kind::Bool; }
  static Type type() { return Type::boolean(); }
};
template <>
struct Slot<std::string> {
  static constexpr const char* name = "std::string";
  static const std::string& read(const Value& v) { return v.as_string(); }
  static bool carries(const Type& t) { return t.kind() == Kind::String; }
  static Type type() { return Type::string(); }
};
template <>
struct Slot<ValueList> {
  static constexpr const char* name = "ValueList";
  static const ValueList& read(const Value& v) { return v.as_list(); }
  static bool carries(const Type& t) { return t.kind() == Kind::List; }
};
template <>
struct Slot<geometry::Vec2> {
  static constexpr const char* name = "Vec2";
  static geometry::Vec2 read(const Value& v) {
    const auto& f = v.as_record().fields;
    return {f[0].as_number(), f[1].as_number()};
  }
  static Value write(geometry::Vec2 p) { return Value::vec2(p.x, p.z); }
  static bool carries(const Type& t) { return t == Type::vec2(); }
  static Type type() { return Type::vec2(); }
};
template <>
struct Slot<geometry::Pose> {
  static constexpr const char* name = "Pose";
  static geometry::Pose read(const Value& v) {
    const auto& f = v.as_record().fields;
    return {f[0].as_number(), f[1].as_number(), f[2].as_number()};
  }
  static Value write(const geometry::Pose& p) { return Value::pose(p.x, p.z, p.heading); }
  static bool carries(const Type& t) { return t == Type::pose(); }
  static Type type() { return Type::pose(); }
};
template <>
struct Slot<Value> {
  static constexpr const char* name = "Value";
  static const Value& read(const Value& v) { return v; }
  static bool carries(const Type&) { return true; }
  static Type type() { return Type::any(); }
};

/// The C++ types a handle may have.
template <class T>
concept HandleType = requires(const Value& v, const Type& t) {
  Slot<T>::read(v);
  { Slot<T>::name } -> std::convertible_to<const char*>;
  { Slot<T>::carries(t) } -> std::same_as<bool>;
};

}  // namespace formica
