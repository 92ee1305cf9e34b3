#include "engine/core/types.h"

#include <cctype>

namespace formica {

Type::Node::~Node() {
  delete element;
}

Type Type::list(const Type& element) {
  Type t(Kind::List);
  auto node = std::make_shared<Node>();
  node->element = new Type(element);
  t.node_ = std::move(node);
  return t;
}

Type Type::record(std::string name, const std::vector<std::pair<std::string, Type>>& fields) {
  Type t(Kind::Record);
  auto node = std::make_shared<Node>();
  node->name = std::move(name);
  for (const auto& [field_name, field_type] : fields) {
    node->fields.push_back({field_name, std::make_shared<const Type>(field_type)});
  }
  t.node_ = std::move(node);
  return t;
}

const Type& Type::vec2() {
  static const Type t = record("vec2", {{"x", number()}, {"z", number()}});
  return t;
}

const Type& Type::pose() {
  static const Type t = record("pose", {{"x", number()}, {"z", number()}, {"heading", number()}});
  return t;
}

const Type& Type::fault() {
  static const Type t =
      record("fault", {{"block", string()}, {"code", string()}, {"message", string()}});
  return t;
}

const Type& Type::element() const {
  static const Type any_type;
  return kind_ == Kind::List ? *node_->element : any_type;
}

const std::string& Type::record_name() const {
  static const std::string empty;
  return kind_ == Kind::Record ? node_->name : empty;
}

const std::vector<Field>& Type::fields() const {
  static const std::vector<Field> none;
  return kind_ == Kind::Record ? node_->fields : none;
}

int Type::field_index(std::string_view name) const {
  const auto& fs = fields();
  for (size_t i = 0; i < fs.size(); ++i) {
    if (fs[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string Type::str() const {
  switch (kind_) {
    case Kind::Any:
      return "any";
    case Kind::Bool:
      return "bool";
    case Kind::Int:
      return "int";
    case Kind::Number:
      return "number";
    case Kind::String:
      return "string";
    case Kind::List:
      return "list<" + element().str() + ">";
    case Kind::Record: {
      std::string s = node_->name + "{";
      for (size_t i = 0; i < node_->fields.size(); ++i) {
        if (i) s += ", ";
        s += node_->fields[i].name + ": " + node_->fields[i].type->str();
      }
      return s + "}";
    }
  }
  return "?";
}

std::string Type::short_str() const {
  if (kind_ == Kind::Record && !node_->name.empty()) return node_->name;
  if (kind_ == Kind::List) return "list<" + element().short_str() + ">";
  return str();
}

bool Type::operator==(const Type& other) const {
  if (kind_ != other.kind_) return false;
  if (kind_ == Kind::List) return element() == other.element();
  if (kind_ == Kind::Record) {
    if (node_ == other.node_) return true;
    const auto& a = fields();
    const auto& b = other.fields();
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (a[i].name != b[i].name || *a[i].type != *b[i].type) return false;
    }
  }
  return true;
}

bool assignable(const Type& from, const Type& to) {
  if (to.is_any() || from.is_any()) return true;
  if (from.kind() == Kind::Int && to.kind() == Kind::Number) return true;
  if (from.kind() != to.kind()) return false;
  if (from.kind() == Kind::List) return assignable(from.element(), to.element());
  if (from.kind() == Kind::Record) {
    const auto& a = from.fields();
    const auto& b = to.fields();
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (a[i].name != b[i].name || !assignable(*a[i].type, *b[i].type)) return false;
    }
  }
  return true;
}

std::optional<Type> common_type(const Type& a, const Type& b) {
  if (a == b) return a;
  if (a.is_numeric() && b.is_numeric()) return Type::number();
  if (a.is_any()) return b;
  if (b.is_any()) return a;
  return std::nullopt;
}

namespace {

struct TypeParser {
  std::string_view s;
  size_t i = 0;

  void skip() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool eat(char c) {
    skip();
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return false;
  }
  std::string ident() {
    skip();
    size_t start = i;
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
    return std::string(s.substr(start, i - start));
  }
  std::optional<Type> type() {
    if (eat('{')) return record_body("");
    std::string name = ident();
    // A named record with its fields, as str() writes one: "pose{x: number, ...}".
    if (!name.empty() && name != "list" && eat('{')) return record_body(name);
    if (name == "any") return Type::any();
    if (name == "bool") return Type::boolean();
    if (name == "int") return Type::integer();
    if (name == "number") return Type::number();
    if (name == "string") return Type::string();
    if (name == "vec2") return Type::vec2();
    if (name == "pose") return Type::pose();
    if (name == "fault") return Type::fault();
    if (name == "list") {
      if (!eat('<')) return std::nullopt;
      auto element = type();
      if (!element || !eat('>')) return std::nullopt;
      return Type::list(*element);
    }
    return std::nullopt;
  }
  std::optional<Type> record_body(const std::string& name) {
    std::vector<std::pair<std::string, Type>> fields;
    if (eat('}')) return Type::record(name, fields);
    do {
      std::string field = ident();
      if (field.empty() || !eat(':')) return std::nullopt;
      auto t = type();
      if (!t) return std::nullopt;
      for (const auto& f : fields) {
        if (f.first == field) return std::nullopt;
      }
      fields.emplace_back(field, *t);
    } while (eat(','));
    if (!eat('}')) return std::nullopt;
    return Type::record(name, fields);
  }
};

}  // namespace

std::optional<Type> Type::parse(std::string_view text) {
  TypeParser p{text};
  auto t = p.type();
  p.skip();
  if (!t || p.i != text.size()) return std::nullopt;
  return t;
}

}  // namespace formica
