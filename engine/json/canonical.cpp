#include "engine/json/canonical.h"

#include <algorithm>
#include <stdexcept>

#include "engine/json/json_source.h"

namespace formica {

namespace {

using Layout = CanonicalLayout;

std::vector<CanonicalRule> diagram_rules() {
  return {
      {"",
       Layout::Expanded,
       {"format", "name", "doc", "params", "inputs", "outputs", "variables", "blocks", "wires"},
       {"view"}},
      {"/params", Layout::Expanded},
      {"/inputs", Layout::Expanded},
      {"/outputs", Layout::Expanded},
      {"/variables", Layout::Expanded},
      {"/blocks", Layout::Expanded},
      {"/blocks/*", Layout::Inline, {"id", "type", "params", "doc"}},
      {"/wires", Layout::Expanded},
      {"/wires/*", Layout::Inline, {"from", "to", "doc"}},
      {"/view", Layout::Expanded},
  };
}

std::vector<CanonicalRule> scenario_rules() {
  return {
      {"",
       Layout::Expanded,
       {"format", "name", "doc", "duration", "seed", "control_period", "world", "robots",
        "operator", "events", "expect"}},
      {"/world", Layout::Expanded},
      {"/world/obstacles", Layout::Expanded},
      {"/robots", Layout::Expanded},
      {"/operator", Layout::Expanded},
      {"/operator/timeline", Layout::Expanded},
      {"/events", Layout::Expanded},
      {"/expect", Layout::Expanded},
      // A kind of expectation that lists entries (reach) gets one a line without a new rule.
      {"/expect/*", Layout::ExpandedIfNested},
  };
}

std::vector<CanonicalRule> cases_rules() {
  std::vector<CanonicalRule> rules = {
      {"", Layout::Expanded, {"format", "name", "doc", "diagram", "params", "cases"}},
      {"/params", Layout::Expanded},
      {"/cases", Layout::Expanded},
      {"/cases/*", Layout::Expanded},
      {"/cases/*/steps", Layout::Expanded},
  };
  // An inline diagram is laid out as a diagram file is.
  for (CanonicalRule rule : diagram_rules()) {
    rule.path = "/diagram" + rule.path;
    rules.push_back(std::move(rule));
  }
  return rules;
}

// A tutorial's changes file (docs/tutorials.md): one change a line.
std::vector<CanonicalRule> changes_rules() {
  return {
      {"", Layout::Expanded, {"format", "name", "doc", "scenario", "changes"}},
      {"/changes", Layout::Expanded},
  };
}

// Whether a pattern ("/blocks/*") names the path ({"blocks", "3"}).
bool matches(std::string_view pattern, const std::vector<std::string>& path) {
  for (const std::string& segment : path) {
    if (pattern.empty() || pattern.front() != '/') return false;
    pattern.remove_prefix(1);
    const std::string_view part = pattern.substr(0, pattern.find('/'));
    if (part != "*" && part != segment) return false;
    pattern.remove_prefix(part.size());
  }
  return pattern.empty();
}

// The file as written: every scalar's and key's exact source text, containers with their
// children in file order. Built from text that the JSON reader accepted, alongside the
// reader's tree (which gives each key unescaped, to compare with the rules' names).
struct Tree {
  enum class Kind : uint8_t { Scalar, Array, Object };
  struct Node {
    Kind kind = Kind::Scalar;
    std::string_view text;     // a scalar's source text
    std::string_view raw_key;  // an object member's key as written, quotes included
    std::string_view key;      // the same, unescaped
    std::vector<uint32_t> children;
    std::optional<JsonNode> value;  // the reader's node: a scalar's decoded value
  };
  std::vector<Node> nodes;  // node 0 is the root
};

class TreeBuilder {
 public:
  explicit TreeBuilder(std::string_view text) : s_(text) {
    if (s_.starts_with("\xEF\xBB\xBF")) i_ = 3;  // a byte order mark is not content
  }

  Tree build(const JsonNode& root) {
    value(root);
    return std::move(tree_);
  }

 private:
  uint32_t value(const JsonNode& j) {
    skip_space();
    const auto n = static_cast<uint32_t>(tree_.nodes.size());
    tree_.nodes.emplace_back();
    tree_.nodes[n].value = j;
    const char c = i_ < s_.size() ? s_[i_] : '\0';
    if ((c == '{') != j.is_object() || (c == '[') != j.is_array()) disagree();
    if (c == '{' || c == '[') {
      tree_.nodes[n].kind = c == '{' ? Tree::Kind::Object : Tree::Kind::Array;
      ++i_;
      for (size_t k = 0; k < j.size(); ++k) {
        const uint32_t child = element(j, k);  // first: it grows nodes, moving node n
        tree_.nodes[n].children.push_back(child);
      }
      skip_space();
      ++i_;  // the closing bracket
    } else {
      tree_.nodes[n].text = c == '"' ? string() : bare();
    }
    return n;
  }

  uint32_t element(const JsonNode& container, size_t k) {
    skip_space();
    if (k > 0) {
      if (s_[i_] != ',') disagree();
      ++i_;
      skip_space();
    }
    std::string_view raw_key;
    if (container.is_object()) {
      raw_key = string();
      skip_space();
      if (s_[i_] != ':') disagree();
      ++i_;
    }
    const JsonNode child = container[k];
    const uint32_t n = value(child);
    if (container.is_object()) {
      tree_.nodes[n].raw_key = raw_key;
      tree_.nodes[n].key = child.key();
    }
    return n;
  }

  std::string_view string() {
    const size_t begin = i_;
    if (s_[i_] != '"') disagree();
    for (++i_; i_ < s_.size() && s_[i_] != '"'; ++i_) {
      if (s_[i_] == '\\') ++i_;
    }
    ++i_;
    return s_.substr(begin, i_ - begin);
  }

  // A number, true, false or null.
  std::string_view bare() {
    const size_t begin = i_;
    while (i_ < s_.size() &&
           std::string_view(",]} \t\r\n").find(s_[i_]) == std::string_view::npos) {
      ++i_;
    }
    if (i_ == begin) disagree();
    return s_.substr(begin, i_ - begin);
  }

  void skip_space() {
    while (i_ < s_.size() && std::string_view(" \t\r\n").find(s_[i_]) != std::string_view::npos) {
      ++i_;
    }
  }

  // The reader accepted what this scanner cannot follow: a bug here, not in the file.
  [[noreturn]] void disagree() const {
    throw std::logic_error("canonical_text: the JSON reader and the formatter disagree at byte " +
                           std::to_string(i_));
  }

  std::string_view s_;
  size_t i_ = 0;
  Tree tree_;
};

// Whether two scalars decode to the same value: strings to the same text, numbers to the
// same double (0 and 0.0), true, false and null to themselves.
bool same_scalar(const JsonNode& a, const JsonNode& b) {
  if (a.is_number() && b.is_number()) return a.number() == b.number();
  if (a.type() != b.type()) return false;
  if (a.is_string()) return a.string() == b.string();
  return a.type() != JsonNode::value_t::boolean || a.boolean() == b.boolean();
}

// Gives `tree`'s scalars and keys the base's source text wherever the base has the same
// decoded value at the same path (object members by key, array elements by index).
void keep_base_text(Tree& tree, uint32_t n, const Tree& base, uint32_t b) {
  Tree::Node& node = tree.nodes[n];
  const Tree::Node& from = base.nodes[b];
  if (node.kind != from.kind) return;
  if (node.kind == Tree::Kind::Scalar) {
    if (same_scalar(*node.value, *from.value)) node.text = from.text;
    return;
  }
  const std::vector<uint32_t> children = node.children;  // tree.nodes is not resized here
  for (size_t k = 0; k < children.size(); ++k) {
    if (node.kind == Tree::Kind::Array) {
      if (k < from.children.size()) keep_base_text(tree, children[k], base, from.children[k]);
      continue;
    }
    Tree::Node& child = tree.nodes[children[k]];
    for (uint32_t c : from.children) {
      if (base.nodes[c].key != child.key) continue;
      child.raw_key = base.nodes[c].raw_key;
      keep_base_text(tree, children[k], base, c);
      break;
    }
  }
}

class Writer {
 public:
  Writer(const Tree& tree, const CanonicalForm& form) : tree_(tree), form_(form) {}

  std::string write() {
    value(0, 0, false);
    out_ += '\n';
    return std::move(out_);
  }

 private:
  void value(uint32_t n, int depth, bool in_line) {
    const Tree::Node& node = tree_.nodes[n];
    if (node.kind == Tree::Kind::Scalar) {
      out_ += node.text;
      return;
    }
    const bool object = node.kind == Tree::Kind::Object;
    const CanonicalRule* rule = form_.rule(path_);
    const std::vector<uint32_t> children = object ? ordered(node, rule) : node.children;
    if (children.empty()) {
      out_ += object ? "{}" : "[]";
      return;
    }
    const bool expand = !in_line && rule && expands(*rule, node);
    out_ += object ? '{' : '[';
    for (size_t k = 0; k < children.size(); ++k) {
      out_ += k == 0 ? "" : ",";
      if (expand) out_ += "\n" + std::string(2 * (depth + 1), ' ');
      if (!expand && k > 0) out_ += ' ';
      const Tree::Node& child = tree_.nodes[children[k]];
      if (object) {
        out_ += child.raw_key;
        out_ += ": ";
      }
      path_.push_back(object ? std::string(child.key) : std::to_string(k));
      value(children[k], depth + 1, !expand);
      path_.pop_back();
    }
    if (expand) out_ += "\n" + std::string(2 * depth, ' ');
    out_ += object ? '}' : ']';
  }

  bool expands(const CanonicalRule& rule, const Tree::Node& node) const {
    if (rule.layout != Layout::ExpandedIfNested) return rule.layout == Layout::Expanded;
    return std::any_of(node.children.begin(), node.children.end(),
                       [&](uint32_t c) { return tree_.nodes[c].kind != Tree::Kind::Scalar; });
  }

  // An object's members: the rule's first keys in its order, the others as written, then
  // its last keys.
  std::vector<uint32_t> ordered(const Tree::Node& node, const CanonicalRule* rule) const {
    if (!rule || (rule->first.empty() && rule->last.empty())) return node.children;
    auto take = [&](const std::vector<std::string>& keys, std::vector<uint32_t>& into) {
      for (const std::string& key : keys) {
        for (uint32_t c : node.children) {
          if (tree_.nodes[c].key == key) into.push_back(c);
        }
      }
    };
    std::vector<uint32_t> head;
    std::vector<uint32_t> tail;
    take(rule->first, head);
    take(rule->last, tail);
    for (uint32_t c : node.children) {
      if (std::find(head.begin(), head.end(), c) == head.end() &&
          std::find(tail.begin(), tail.end(), c) == tail.end()) {
        head.push_back(c);
      }
    }
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  }

  const Tree& tree_;
  const CanonicalForm& form_;
  std::vector<std::string> path_;
  std::string out_;
};

std::string form_names() {
  std::string names;
  for (const CanonicalForm& f : canonical_forms()) names += (names.empty() ? "" : ", ") + f.format;
  return names;
}

// The form the file names, or nullptr after E003.
const CanonicalForm* form_of(const JsonDocument& doc, Diagnostics& diags) {
  const JsonNode root = doc.node();
  const auto format = root.is_object() ? root.find("format") : std::nullopt;
  if (!format || !format->is_string()) {
    diags.add("E003", doc.loc(format ? "/format" : ""),
              "no \"format\" naming a canonical form: cannot format this file",
              "start it with \"format\": one of " + form_names());
    return nullptr;
  }
  const CanonicalForm* form = canonical_form(format->string());
  if (!form) {
    diags.add("E003", doc.loc("/format"),
              "no canonical form for format '" + std::string(format->string()) + "'",
              "formica fmt formats " + form_names());
  }
  return form;
}

}  // namespace

const CanonicalRule* CanonicalForm::rule(const std::vector<std::string>& path) const {
  for (const CanonicalRule& r : rules) {
    if (matches(r.path, path)) return &r;
  }
  return nullptr;
}

const std::vector<CanonicalForm>& canonical_forms() {
  static const std::vector<CanonicalForm> forms = {
      {"formica-diagram/1", diagram_rules()},
      {"formica-scenario/1", scenario_rules()},
      {"formica-cases/1", cases_rules()},
      {"formica-changes/1", changes_rules()},
  };
  return forms;
}

const CanonicalForm* canonical_form(std::string_view format) {
  for (const CanonicalForm& f : canonical_forms()) {
    if (f.format == format) return &f;
  }
  return nullptr;
}

std::optional<std::string> canonical_text(std::string_view text, std::string_view base,
                                          const std::string& file, Diagnostics& diags) {
  auto doc = parse_json(text, file, diags, {}, JsonTree::Skip);
  if (!doc) return std::nullopt;
  const CanonicalForm* form = form_of(*doc, diags);
  if (!form) return std::nullopt;
  Tree tree = TreeBuilder(text).build(doc->node());
  Diagnostics ignored;  // a base that is not JSON gives nothing to keep
  if (auto base_doc = parse_json(base, file, ignored, {}, JsonTree::Skip)) {
    const Tree base_tree = TreeBuilder(base).build(base_doc->node());
    keep_base_text(tree, 0, base_tree, 0);
  }
  return Writer(tree, *form).write();
}

std::optional<std::string> canonical_text(std::string_view text, const std::string& file,
                                          Diagnostics& diags) {
  auto doc = parse_json(text, file, diags, {}, JsonTree::Skip);
  if (!doc) return std::nullopt;
  const CanonicalForm* form = form_of(*doc, diags);
  if (!form) return std::nullopt;
  return Writer(TreeBuilder(text).build(doc->node()), *form).write();
}

std::optional<std::string> canonical_text(std::string_view text, const CanonicalForm& form,
                                          const std::string& file, Diagnostics& diags) {
  auto doc = parse_json(text, file, diags, {}, JsonTree::Skip);
  if (!doc) return std::nullopt;
  return Writer(TreeBuilder(text).build(doc->node()), form).write();
}

std::optional<std::string> canonical_text(std::string_view text, std::string& error) {
  Diagnostics diags;
  auto canonical = canonical_text(text, "", diags);
  if (!canonical && !diags.items().empty()) {
    const Diagnostic& d = diags.items().front();
    error = std::to_string(d.loc.line) + ":" + std::to_string(d.loc.column) + ": " + d.message;
  }
  return canonical;
}

}  // namespace formica
