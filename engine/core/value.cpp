#include "engine/core/value.h"

#include <cmath>
#include <cstdio>

namespace formica {

Type Value::type() const {
  switch (tag_) {
    case Tag::Bool:
      return Type::boolean();
    case Tag::Int:
      return Type::integer();
    case Tag::Number:
      return Type::number();
    case Tag::String:
      return Type::string();
    case Tag::List: {
      const auto& items = as_list();
      return Type::list(items.empty() ? Type::any() : items.front().type());
    }
    case Tag::Record:
      return as_record().type;
    default:
      return Type::any();
  }
}

ValueList& Value::mutable_list() {
  FORMICA_ASSERT(tag_ == Tag::List, "Value::mutable_list on a value that is not a list");
  // use_count() == 1: no other Value holds the list, and none can get it but through this
  // one. Value::list made it non-const, so changing it through the cast is defined.
  if (heap_.use_count() != 1) heap_ = std::make_shared<ValueList>(as_list());
  return *const_cast<ValueList*>(static_cast<const ValueList*>(heap_.get()));
}

namespace {

std::string number_str(double d) {
  if (std::isnan(d)) return "nan";
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  char buf[32];
  // %.17g round-trips a double; shorter forms are tried first for readability.
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  return buf;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string Value::str() const {
  switch (tag_) {
    case Tag::Nothing:
      return "nothing";
    case Tag::Bool:
      return as_bool() ? "true" : "false";
    case Tag::Int:
      return std::to_string(as_int());
    case Tag::Number:
      return number_str(d_);
    case Tag::String:
      return quote(as_string());
    case Tag::List: {
      std::string s = "[";
      const auto& items = as_list();
      for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i].str();
      return s + "]";
    }
    case Tag::Record: {
      const auto& r = as_record();
      std::string s = "{";
      const auto& fs = r.type.fields();
      for (size_t i = 0; i < r.fields.size(); ++i) {
        s += (i ? ", " : "") + (i < fs.size() ? fs[i].name : std::to_string(i)) + ": " +
             r.fields[i].str();
      }
      return s + "}";
    }
  }
  return "?";
}

bool Value::operator==(const Value& other) const {
  if (is_numeric() && other.is_numeric()) {
    if (is_int() && other.is_int()) return as_int() == other.as_int();
    return as_number() == other.as_number();
  }
  if (tag_ != other.tag_) return false;
  switch (tag_) {
    case Tag::Nothing:
      return true;
    case Tag::Bool:
      return as_bool() == other.as_bool();
    case Tag::String:
      return as_string() == other.as_string();
    case Tag::List:
      return as_list() == other.as_list();
    case Tag::Record:
      return as_record().fields == other.as_record().fields;
    default:
      return false;
  }
}

bool Value::finite_slow() const {
  switch (tag_) {
    case Tag::List:
      for (const auto& v : as_list()) {
        if (!v.finite()) return false;
      }
      return true;
    case Tag::Record:
      for (const auto& v : as_record().fields) {
        if (!v.finite()) return false;
      }
      return true;
    default:
      return true;
  }
}

Value widen(const Value& v, const Type& to) {
  if (to.kind() == Kind::Number && v.is_int()) return Value(v.as_number());
  if (to.kind() == Kind::List && v.is_list() && to.element().kind() == Kind::Number) {
    ValueList items;
    items.reserve(v.as_list().size());
    for (const auto& item : v.as_list()) items.push_back(widen(item, to.element()));
    return Value::list(std::move(items));
  }
  if (to.kind() == Kind::Record && v.is_record()) {
    const auto& r = v.as_record();
    std::vector<Value> fields;
    fields.reserve(r.fields.size());
    const auto& fs = to.fields();
    for (size_t i = 0; i < r.fields.size(); ++i) {
      fields.push_back(i < fs.size() ? widen(r.fields[i], *fs[i].type) : r.fields[i]);
    }
    return Value::record(to, std::move(fields));
  }
  return v;
}

Value zero_value(const Type& t) {
  switch (t.kind()) {
    case Kind::Any:
      return Value();
    case Kind::Bool:
      return Value(false);
    case Kind::Int:
      return Value(int64_t{0});
    case Kind::Number:
      return Value(0.0);
    case Kind::String:
      return Value(std::string());
    case Kind::List:
      return Value::list({});
    case Kind::Record: {
      std::vector<Value> fields;
      fields.reserve(t.fields().size());
      for (const auto& f : t.fields()) fields.push_back(zero_value(*f.type));
      return Value::record(t, std::move(fields));
    }
  }
  return Value();
}

}  // namespace formica
