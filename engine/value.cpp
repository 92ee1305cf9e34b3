#include "engine/value.h"

#include <cmath>
#include <cstdio>

namespace formica {

Type Value::type() const {
  switch (v_.index()) {
    case 1: return Type::boolean();
    case 2: return Type::integer();
    case 3: return Type::number();
    case 4: return Type::string();
    case 5: {
      const auto& items = as_list();
      return Type::list(items.empty() ? Type::any() : items.front().type());
    }
    case 6: return as_record().type;
    default: return Type::any();
  }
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
  switch (v_.index()) {
    case 0: return "nothing";
    case 1: return as_bool() ? "true" : "false";
    case 2: return std::to_string(as_int());
    case 3: return number_str(std::get<double>(v_));
    case 4: return quote(as_string());
    case 5: {
      std::string s = "[";
      const auto& items = as_list();
      for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i].str();
      return s + "]";
    }
    case 6: {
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
  if (v_.index() != other.v_.index()) return false;
  switch (v_.index()) {
    case 0: return true;
    case 1: return as_bool() == other.as_bool();
    case 4: return as_string() == other.as_string();
    case 5: return as_list() == other.as_list();
    case 6: return as_record().fields == other.as_record().fields;
  }
  return false;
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

}  // namespace formica
