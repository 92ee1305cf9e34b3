#include "engine/load/loader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <unordered_set>

#include "engine/core/format_version.h"
#include "engine/json/json_reader.h"

namespace formica {

using json = nlohmann::ordered_json;

bool parse_endpoint(std::string_view text, Endpoint& out) {
  out.fields.clear();
  const size_t dot = text.find('.');
  if (dot == std::string_view::npos) {
    out.block.assign(text);
    out.port.clear();
    return false;
  }
  const std::string_view block = text.substr(0, dot);
  size_t end = text.find('.', dot + 1);
  const std::string_view port = text.substr(dot + 1, end - (dot + 1));
  out.block.assign(block);
  out.port.assign(port);
  bool ok = is_valid_id(block) && is_valid_id(port);
  // The fields, if any: most ends have none, and cost no allocation.
  while (end != std::string_view::npos) {
    const size_t begin = end + 1;
    end = text.find('.', begin);
    const std::string_view field = text.substr(begin, end - begin);
    ok = ok && is_valid_id(field);
    out.fields.emplace_back(field);
  }
  return ok;
}

std::string endpoint_text(const Endpoint& e) {
  std::string text = e.block + "." + e.port;
  for (const auto& f : e.fields) text += "." + f;
  return text;
}

std::optional<Value> value_from_json(const json& j) {
  switch (j.type()) {
    case json::value_t::boolean:
      return Value(j.get<bool>());
    case json::value_t::number_integer:
      return Value(j.get<int64_t>());
    case json::value_t::number_unsigned: {
      auto u = j.get<uint64_t>();
      if (u > static_cast<uint64_t>(INT64_MAX)) return Value(static_cast<double>(u));
      return Value(static_cast<int64_t>(u));
    }
    case json::value_t::number_float:
      return Value(j.get<double>());
    case json::value_t::string:
      return Value(j.get<std::string>());
    case json::value_t::array: {
      ValueList items;
      bool any_number = false;
      for (const auto& e : j) {
        auto v = value_from_json(e);
        if (!v) return std::nullopt;
        any_number |= v->is_number();
        items.push_back(std::move(*v));
      }
      if (any_number) {
        for (auto& v : items) {
          if (v.is_int()) v = Value(v.as_number());
        }
      }
      return Value::list(std::move(items));
    }
    case json::value_t::object: {
      std::vector<std::pair<std::string, Type>> fields;
      std::vector<Value> values;
      for (const auto& [k, e] : j.items()) {
        auto v = value_from_json(e);
        if (!v) return std::nullopt;
        fields.emplace_back(k, v->type());
        values.push_back(std::move(*v));
      }
      return Value::record(Type::record("", fields), std::move(values));
    }
    default:
      return std::nullopt;
  }
}

json value_to_json(const Value& v) {
  if (v.is_bool()) return v.as_bool();
  if (v.is_int()) return v.as_int();
  if (v.is_number()) return v.as_number();
  if (v.is_string()) return v.as_string();
  if (v.is_list()) {
    json a = json::array();
    for (const auto& e : v.as_list()) a.push_back(value_to_json(e));
    return a;
  }
  if (v.is_record()) {
    json o = json::object();
    const auto& r = v.as_record();
    const auto& fs = r.type.fields();
    for (size_t i = 0; i < r.fields.size(); ++i) o[fs[i].name] = value_to_json(r.fields[i]);
    return o;
  }
  return nullptr;
}

namespace {

// Reads a diagram from the document's index, not its nlohmann tree (a diagram file has
// none). Pointers are made by functions: they appear only in diagnostics, so only a
// diagnostic builds one.
struct DiagramReader {
  const JsonDocument& doc;
  Diagnostics& diags;
  JsonReader r;
  std::string base;  // the diagram's pointer in its document: "" for a diagram file

  DiagramReader(const JsonDocument& d, Diagnostics& ds, std::string_view base_pointer)
      : doc(d), diags(ds), r(d, ds), base(base_pointer) {}

  std::optional<Type> type_field(const JsonNode& obj, const std::string& pointer,
                                 const char* missing_code) {
    auto field = obj.find("type");
    if (!field) {
      diags.add(missing_code, r.at(pointer), "declaration without a 'type'",
                "write e.g. \"type\": \"number\"");
      return std::nullopt;
    }
    if (!field->is_string()) {
      diags.add("E008", r.at(pointer + "/type"), "'type' must be a string");
      return std::nullopt;
    }
    const std::string name(field->string());
    auto t = Type::parse(name);
    if (!t) {
      diags.add("E037", r.at(pointer + "/type"), "unknown type '" + name + "'", [&] {
        std::string hint =
            "types are bool, int, number, string, list<T>, vec2, pose, or {field: type, ...}";
        std::string best =
            closest_name(name, {"any", "bool", "int", "number", "string", "vec2", "pose"});
        return best.empty() ? hint : "did you mean '" + best + "'? " + hint;
      });
    }
    return t;
  }

  // The default of a parameter or the initial value of a variable, into d.value.
  void declared_value(const JsonNode& decl, const std::string& pointer, const char* value_key,
                      const char* bad_code, bool value_required, DeclSpec& d) {
    auto v = decl.find(value_key);
    if (!v) {
      if (value_required) {
        diags.add(bad_code, r.at(pointer),
                  std::string("'") + d.name + "' needs " + (value_key[0] == 'i' ? "an" : "a") +
                      " '" + value_key + "' value",
                  std::string("add \"") + value_key + "\": <" + d.type.short_str() + ">");
      }
      return;
    }
    auto value = value_from_json(v->to_json());
    if (!value || !assignable(value->type(), d.type)) {
      diags.add(bad_code, r.at(pointer + "/" + value_key),
                std::string("'") + value_key + "' of '" + d.name + "' is " +
                    (value ? value->type().short_str() : "null") + ", not " + d.type.short_str());
    } else {
      d.value = widen(*value, d.type);
    }
  }

  // params, inputs, outputs, variables: objects of name -> declaration, each with the keys
  // of its table (value_key, when there is one, among them).
  template <size_t N>
  std::vector<DeclSpec> declarations(const JsonNode& root, const char* section,
                                     const std::string_view (&keys)[N], const char* value_key,
                                     const char* bad_code, bool value_required) {
    std::vector<DeclSpec> out;
    auto found = root.find(section);
    if (!found) return out;
    std::string at_section = std::string("/") + section;
    if (!r.expect(*found, JsonKind::Object, at_section, section)) return out;
    for (size_t i = 0; i < found->size(); ++i) {
      const JsonNode decl = (*found)[i];
      const std::string name(decl.key());
      std::string pointer = at_section + "/" + json_pointer_escape(name);
      if (!is_valid_id(name)) {
        diags.add("E013", r.key_at(pointer), "invalid name '" + name + "'",
                  "names are letters, digits and underscores");
        continue;
      }
      if (!r.expect(decl, JsonKind::Object, pointer, "a declaration")) continue;
      r.check_keys(decl, pointer, keys, "a declaration");
      DeclSpec d;
      d.name = name;
      // Not a ref: pointer leaves out the diagram's base pointer (see diagram_from_json), so
      // inside a case file it names no value, and key_at() gives its nearest ancestor.
      d.loc = SourceRef::fixed(r.key_at(pointer));
      d.doc = r.string(decl, pointer, "doc");
      d.unit = r.string(decl, pointer, "unit");
      // An invalid declaration is still declared, as type any without a value, so that its
      // uses are not reported again as undeclared (the compiler skips what has no value).
      auto t = type_field(decl, pointer, bad_code);
      d.type = t ? *t : Type::any();
      if (t && value_key) declared_value(decl, pointer, value_key, bad_code, value_required, d);
      out.push_back(std::move(d));
    }
    return out;
  }

  void format(const JsonNode& root, DiagramSpec& spec) {
    auto format = root.find("format");
    if (!format) {
      diags.add("E003", doc.loc(base), "the diagram has no \"format\"",
                std::string("start the file with \"format\": \"") + kDiagramFormat + "\"");
    } else if (!format->is_string()) {
      diags.add("E003", doc.loc(base + "/format"), "unsupported format " + format->to_json().dump(),
                std::string("this version of Formica reads \"") + kDiagramFormat + "\"");
    } else if (format->string() != kDiagramFormat) {
      FormatProblem why = format_problem(format->string(), kDiagramFormat);
      diags.add("E003", doc.loc(base + "/format"), why.message, why.hint);
    } else {
      spec.format = kDiagramFormat;
    }
  }

  // A block's "params": literals, "$name" references, "$$text" for the text "$text".
  template <class Pointer>
  void block_params(const JsonNode& params, const Pointer& pointer, BlockSpec& block) {
    if (!r.expect(
            params, JsonKind::Object, [&] { return pointer() + "/params"; }, "'params'")) {
      return;
    }
    for (size_t k = 0; k < params.size(); ++k) {
      const JsonNode value = params[k];
      const std::string_view text = value.string();
      ParamSpec p;
      p.name = value.key();
      p.loc = value.ref();
      if (value.is_string() && text.size() > 1 && text[0] == '$' && text[1] != '$') {
        p.reference = text.substr(1);
      } else if (value.is_string() && text.starts_with("$$")) {
        p.literal = Value(std::string(text.substr(1)));  // "$$x" is the text "$x"
      } else {
        auto v = value_from_json(value.to_json());
        if (!v) {
          diags.add("E031", p.loc, "parameter '" + p.name + "' of block '" + block.id + "' is null",
                    "give a value or leave it out", block.id);
          continue;
        }
        p.literal = std::move(*v);
      }
      block.params.push_back(std::move(p));
    }
  }

  // Block i, or nullopt when it is not kept (reported). seen: the ids so far, as views of
  // the document.
  std::optional<BlockSpec> block(const JsonNode& b, size_t i,
                                 std::unordered_set<std::string_view>& seen) {
    const auto pointer = [&] { return base + "/blocks/" + std::to_string(i); };
    if (!r.expect(b, JsonKind::Object, pointer, "a block")) return std::nullopt;
    const auto [id, type, block_doc, params] = r.check_keys(b, pointer, kBlockKeys, "a block");
    BlockSpec block;
    block.loc = b.ref();
    block.id = r.string(id, pointer, "id");
    block.type = r.string(type, pointer, "type");
    block.doc = r.string(block_doc, pointer, "doc");
    block.type_loc = type ? type->ref() : block.loc;
    if (!id) {
      diags.add("E011", block.loc, "block " + std::to_string(i) + " has no \"id\"",
                "give it a short readable id, e.g. \"id\": \"target\"");
      return std::nullopt;
    }
    // Positions cost a lookup each: make them only for the diagnostic that needs one.
    auto id_loc = [&] { return doc.loc(pointer() + "/id"); };
    if (!is_valid_id(block.id) || block.id == kInputsId || block.id == kOutputsId) {
      diags.add("E013", id_loc(), "invalid block id '" + block.id + "'",
                "ids are letters, digits and underscores; 'inputs' and 'outputs' are reserved",
                block.id);
      return std::nullopt;
    }
    if (!seen.insert(id->string()).second) {
      diags.add("E012", id_loc(), "duplicate block id '" + block.id + "'",
                "each block in a diagram needs its own id", block.id);
      return std::nullopt;
    }
    // A block without a type is kept, typeless, so that its wires are not reported too.
    if (!type || (type->is_string() && block.type.empty())) {
      diags.add("E014", block.type_loc,
                "block '" + block.id + "' has " + (type ? "an empty" : "no") + " \"type\"",
                "e.g. \"type\": \"math.add\"", block.id);
    }
    if (params) block_params(*params, pointer, block);
    return block;
  }

  void blocks(const JsonNode& blocks, DiagramSpec& spec) {
    if (!r.expect(
            blocks, JsonKind::List, [&] { return base + "/blocks"; }, "'blocks'"))
      return;
    // Views of the ids in the document, which outlives the loop: no copy per block. Only
    // asked whether it holds an id, so its order does not matter.
    std::unordered_set<std::string_view> seen;
    seen.reserve(blocks.size());
    spec.blocks.reserve(blocks.size());
    for (size_t i = 0; i < blocks.size(); ++i) {
      if (auto b = block(blocks[i], i, seen)) spec.blocks.push_back(std::move(*b));
    }
  }

  static constexpr const char* kEndHint = "write wire ends as \"block.port\", e.g. \"tick.out\"";

  // Why `text`, parsed into `e`, is not an end of a wire's `end` side: {message, hint}. Only
  // a "from" end may name a field: a field is read out of the value a port carries.
  static std::pair<std::string, std::string> end_problem(std::string_view text, const Endpoint& e,
                                                         std::string_view end) {
    const std::string quoted = "'" + std::string(text) + "'";
    const auto bad_field = std::find_if(e.fields.begin(), e.fields.end(),
                                        [](const std::string& f) { return !is_valid_id(f); });
    if (!is_valid_id(e.block) || !is_valid_id(e.port) || e.fields.empty()) {
      return {quoted + " is not block.port", kEndHint};
    }
    if (end != "from") {
      return {quoted + " names a field of '" + e.block + "." + e.port +
                  "'; a wire ends at a whole port",
              "only a wire's \"from\" end may name a field of the record it carries; write \"" +
                  e.block + "." + e.port + "\""};
    }
    return {quoted + " has " +
                (bad_field->empty() ? std::string("an empty field name")
                                    : "an invalid field name '" + *bad_field + "'"),
            "a field name is letters, digits and underscores, not starting with a digit: "
            "\"block.port.field\", e.g. \"law.out.left\""};
  }

  // The "from" or "to" end of wire i (field, of wire w): false when it is malformed (E023).
  bool wire_end(const JsonNode& w, size_t i, const std::optional<JsonNode>& field, const char* end,
                Endpoint& e, SourceRef& loc) {
    loc = field ? field->ref() : w.ref();
    std::pair<std::string, std::string> problem;
    if (!field) {
      problem = {"is missing", kEndHint};
    } else if (!field->is_string()) {
      problem = {"must be a string", kEndHint};
    } else {
      const std::string_view text = field->string();
      const bool parsed = parse_endpoint(text, e);
      if (parsed && (e.fields.empty() || std::string_view(end) == "from")) return true;
      problem = end_problem(text, e, end);
    }
    diags.add("E023", loc,
              std::string("wire ") + std::to_string(i) + ": '" + end + "' " + problem.first,
              problem.second);
    return false;
  }

  void wires(const JsonNode& wires, DiagramSpec& spec) {
    if (!r.expect(
            wires, JsonKind::List, [&] { return base + "/wires"; }, "'wires'"))
      return;
    spec.wires.reserve(wires.size());
    for (size_t i = 0; i < wires.size(); ++i) {
      const JsonNode w = wires[i];
      const auto pointer = [&] { return base + "/wires/" + std::to_string(i); };
      if (!r.expect(w, JsonKind::Object, pointer, "a wire")) continue;
      const auto [from, to, wire_doc] = r.check_keys(w, pointer, kWireKeys, "a wire");
      WireSpec wire;
      // Both ends, so that both are reported when both are malformed.
      const bool from_ok = wire_end(w, i, from, "from", wire.from, wire.from_loc);
      const bool to_ok = wire_end(w, i, to, "to", wire.to, wire.to_loc);
      if (from_ok && to_ok) spec.wires.push_back(std::move(wire));
    }
  }

  // E016, E017: a list past its limit. Either refuses both lists: wires without their
  // blocks would each be reported.
  bool within_limits(const std::optional<JsonNode>& blocks, const std::optional<JsonNode>& wires) {
    bool ok = true;
    if (blocks && blocks->is_array() && blocks->size() > kMaxBlocksPerFile) {
      diags.add("E016", blocks->ref(),
                "the diagram has " + std::to_string(blocks->size()) + " blocks; the limit is " +
                    std::to_string(kMaxBlocksPerFile),
                "split it into sub-diagrams");
      ok = false;
    }
    if (wires && wires->is_array() && wires->size() > kMaxWiresPerFile) {
      diags.add("E017", wires->ref(),
                "the diagram has " + std::to_string(wires->size()) + " wires; the limit is " +
                    std::to_string(kMaxWiresPerFile),
                "split it into sub-diagrams");
      ok = false;
    }
    return ok;
  }

  void view(const JsonNode& view, DiagramSpec& spec) {
    if (!r.expect(
            view, JsonKind::Object, [&] { return base + "/view"; }, "'view'"))
      return;
    for (size_t i = 0; i < view.size(); ++i) {
      const JsonNode pos = view[i];
      const std::string id(pos.key());
      if (pos.is_array() && pos.size() == 2 && pos[0].is_number() && pos[1].is_number()) {
        spec.view[id] = {pos[0].number(), pos[1].number()};
      } else {
        diags.add("E008", doc.loc(base + "/view/" + json_pointer_escape(id)),
                  "view position of '" + id + "' must be [x, y]");
      }
    }
  }
};

}  // namespace

std::optional<DiagramSpec> diagram_from_json(const JsonDocument& doc, std::string_view base_pointer,
                                             Diagnostics& diags) {
  const JsonNode root = doc.node(base_pointer);
  DiagramReader d(doc, diags, base_pointer);
  if (!root.is_object()) {
    diags.add("E008", doc.loc(d.base),
              std::string("a diagram must be a JSON object, not ") + json_kind_name(root));
    return std::nullopt;
  }
  DiagramSpec spec;
  spec.file = doc.file;
  spec.loc = root.ref();
  d.r.check_keys(root, d.base, kDiagramKeys, "a diagram");
  d.format(root, spec);
  spec.name = d.r.string(root, d.base, "name");
  spec.doc = d.r.string(root, d.base, "doc");
  spec.params = d.declarations(root, "params", kParamDeclKeys, "default", "E035", true);
  spec.inputs = d.declarations(root, "inputs", kPortDeclKeys, nullptr, "E061", false);
  spec.outputs = d.declarations(root, "outputs", kPortDeclKeys, nullptr, "E061", false);
  spec.variables = d.declarations(root, "variables", kVariableDeclKeys, "initial", "E071", true);
  auto blocks = root.find("blocks");
  auto wires = root.find("wires");
  if (d.within_limits(blocks, wires)) {
    if (blocks) d.blocks(*blocks, spec);
    if (wires) d.wires(*wires, spec);
  }
  if (auto view = root.find("view")) d.view(*view, spec);
  return spec;
}

std::optional<DiagramSpec> load_diagram_text(std::string_view text, const std::string& file,
                                             Diagnostics& diags) {
  auto doc = parse_json(text, file, diags, {}, JsonTree::Skip);
  if (!doc) return std::nullopt;
  return diagram_from_json(*doc, "", diags);
}

std::optional<DiagramSpec> load_diagram_file(const std::string& path, Diagnostics& diags) {
  // The loader reads the index, so a diagram file needs no nlohmann tree.
  auto doc = read_json_file(path, diags, {}, JsonTree::Skip);
  if (!doc) return std::nullopt;
  return diagram_from_json(*doc, "", diags);
}

const BlockSpec* DiagramSpec::find_block(std::string_view id) const {
  for (const auto& b : blocks) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

const DeclSpec* DiagramSpec::find_param(std::string_view n) const {
  for (const auto& p : params) {
    if (p.name == n) return &p;
  }
  return nullptr;
}

}  // namespace formica
