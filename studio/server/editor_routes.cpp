#include "studio/server/editor_routes.h"

#include <fcntl.h>
#include <httplib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/compile/diagram_view.h"
#include "engine/core/ids.h"
#include "engine/json/canonical.h"
#include "engine/load/loader.h"
#include "sim/catalog.h"
#include "sim/file_check.h"
#include "studio/server/project_dir.h"
#include "studio/server/sha256.h"
#include "studio/server/templates.h"

namespace formica::studio {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using Request = httplib::Request;
using Response = httplib::Response;

constexpr std::string_view kDiagramSuffix = ".diagram.json";

void reply(Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void fail(Response& res, int status, const std::string& what) {
  reply(res, status, {{"error", what}});
}

std::optional<std::string> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool editable_name(std::string_view path) {
  return path.ends_with(kDiagramSuffix) || path.ends_with(".scenario.json") ||
         path.ends_with(".cases.json");
}

// A request's JSON object, with its string members read where asked.
class Body {
 public:
  // False after a 400: the body is not a JSON object.
  bool parse(const Request& req, Response& res) {
    j_ = nlohmann::json::parse(req.body.empty() ? "{}" : req.body, nullptr, false);
    if (j_.is_discarded() || !j_.is_object()) {
      fail(res, 400, "the request's body must be a JSON object");
      return false;
    }
    return true;
  }
  bool has(const char* key) const { return j_.contains(key) && !j_[key].is_null(); }
  // False after a 400: the member is missing (when required) or not a string.
  bool string(const char* key, std::string& out, Response& res, bool required = true) const {
    if (!has(key) && !required) return true;
    if (!has(key) || !j_[key].is_string()) {
      fail(res, 400, std::string("\"") + key + "\" must be a string");
      return false;
    }
    out = j_[key].get<std::string>();
    return true;
  }
  bool flag(const char* key) const { return has(key) && j_[key].is_boolean() && bool(j_[key]); }
  const nlohmann::json& json() const { return j_; }

 private:
  nlohmann::json j_;
};

// Writes a temporary file in the same folder, flushes it to the disk and renames it over
// `path`: a crash leaves the old file or the new one. An existing file keeps its mode.
bool write_atomically(const fs::path& path, std::string_view text, std::string& error) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  struct stat old {};
  mode_t mode = ::stat(path.c_str(), &old) == 0 ? (old.st_mode & 07777) : 0644;
  std::string tmp = (path.parent_path() / ("." + path.filename().string() + ".XXXXXX")).string();
  int fd = ::mkstemp(tmp.data());
  if (fd < 0) {
    error = "cannot write in " + path.parent_path().string();
    return false;
  }
  bool ok = ::fchmod(fd, mode) == 0;
  for (size_t done = 0; ok && done < text.size();) {
    ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    ok = n > 0;
    done += ok ? size_t(n) : 0;
  }
  ok = ok && ::fsync(fd) == 0;
  ok = ::close(fd) == 0 && ok;
  ok = ok && ::rename(tmp.c_str(), path.c_str()) == 0;
  if (!ok) {
    ::unlink(tmp.c_str());
    error = "cannot write " + path.string();
  }
  return ok;
}

// The type a block in the diagram `from` writes to use the diagram `file`: its name when it
// lies beside, else its path from there; "" when find_sub_diagram_file would not find it.
std::string sub_diagram_type(const fs::path& file, const fs::path& from) {
  std::string name = file.filename().string();
  std::string stem = name.substr(0, name.size() - kDiagramSuffix.size());
  std::string type = file.parent_path() == from.parent_path() && is_valid_id(stem)
                         ? stem
                         : file.lexically_relative(from.parent_path()).generic_string();
  std::string back = find_sub_diagram_file(type, from.string());
  std::error_code ec;
  return !back.empty() && fs::equivalent(back, file, ec) ? type : "";
}

json decls_json(const std::vector<DeclSpec>& decls, bool with_default) {
  json list = json::array();
  for (const auto& d : decls) {
    json j = {{"name", d.name}, {"type", d.type.short_str()}};
    if (with_default) {
      j["default"] = d.value.is_nothing() ? json(nullptr) : value_to_json(d.value);
      j["unit"] = d.unit;
    }
    j["doc"] = d.doc;
    list.push_back(std::move(j));
  }
  return list;
}

// A view's "file", and its blocks' "diagram_file" and nested views', from absolute paths to
// project-relative ones.
void relative_files(json& view, const ProjectDir& project) {
  auto relative = [&](json& value) {
    std::error_code ec;
    if (value.is_string() && fs::path(value.get<std::string>()).is_absolute()) {
      value = project.relative(fs::weakly_canonical(value.get<std::string>(), ec));
    }
  };
  if (view.contains("file")) relative(view["file"]);
  if (!view.contains("blocks")) return;
  for (auto& block : view["blocks"]) {
    if (block.contains("diagram_file")) relative(block["diagram_file"]);
    if (block.contains("diagram") && block["diagram"].is_object()) {
      relative_files(block["diagram"], project);
    }
  }
}

json diagnostics_json(const Diagnostics& diags, const ProjectDir& project) {
  json items = json::array();
  for (const auto& d : diags.items()) {
    json item = sim::diagnostic_json(d);
    std::error_code ec;
    if (fs::path(d.loc.file).is_absolute()) {
      item["file"] = project.relative(fs::weakly_canonical(d.loc.file, ec));
    }
    items.push_back(std::move(item));
  }
  return items;
}

class EditorRoutes {
 public:
  explicit EditorRoutes(ProjectDir& project) : project_(project) {}

  void catalog(const Request& req, Response& res) const;
  json diagram_blocks(const fs::path& from) const;
  void check(const Request& req, Response& res) const;
  void format(const Request& req, Response& res) const;
  void save(const Request& req, Response& res);
  void create(const Request& req, Response& res);
  void assignable(const Request& req, Response& res) const;
  void templates(Response& res) const;

 private:
  // The canonical text of a body's "text" (merged with its "base"), or nullopt after a 422.
  std::optional<std::string> canonical(const Body& body, const std::string& rel,
                                       Response& res) const;
  // The project file `rel` names, or nullopt after a 403.
  std::optional<fs::path> resolve(const std::string& rel, Response& res) const {
    auto path = project_.resolve(rel);
    if (!path) fail(res, 403, "'" + rel + "' is not inside the project folder");
    return path;
  }

  ProjectDir& project_;
  std::mutex write_mutex_;  // a save's stamp check and its write are one step
};

void EditorRoutes::catalog(const Request& req, Response& res) const {
  static const json blocks = sim::blocks_json();  // the library does not change while serving
  std::string rel = req.get_param_value("for");
  fs::path from = project_.root() / "_";  // a file at the root
  if (!rel.empty()) {
    auto path = resolve(rel, res);
    if (!path) return;
    from = *path;
  }
  json catalog = blocks;
  catalog["diagrams"] = diagram_blocks(from);
  reply(res, 200, catalog);
}

// Every diagram of the project with inputs or outputs, but `from` itself (a diagram cannot
// use itself), that loads without errors.
json EditorRoutes::diagram_blocks(const fs::path& from) const {
  json list = json::array();
  for (const fs::path& file : project_.files(kDiagramSuffix)) {
    if (file == from) continue;
    Diagnostics diags;
    auto spec = load_diagram_file(file.string(), diags);
    if (!spec || diags.has_errors() || (spec->inputs.empty() && spec->outputs.empty())) continue;
    std::string type = sub_diagram_type(file, from);
    if (type.empty()) continue;
    list.push_back({{"type", type},
                    {"file", project_.relative(file)},
                    {"name", spec->name},
                    {"doc", spec->doc},
                    {"params", decls_json(spec->params, true)},
                    {"inputs", decls_json(spec->inputs, false)},
                    {"outputs", decls_json(spec->outputs, false)}});
  }
  return list;
}

void EditorRoutes::check(const Request& req, Response& res) const {
  Body body;
  std::string rel, text;
  if (!body.parse(req, res) || !body.string("path", rel, res) || !body.string("text", text, res)) {
    return;
  }
  auto path = resolve(rel, res);
  if (!path) return;
  auto start = std::chrono::steady_clock::now();
  sim::TextCheck checked = sim::check_text(text, path->string());
  json view = nullptr;
  if (checked.diagram) {
    view = diagram_view_json(*checked.diagram, standard_library(), checked.schedule.get());
    relative_files(view, project_);
  }
  json diagnostics = diagnostics_json(checked.diags, project_);
  std::chrono::duration<double, std::milli> ms = std::chrono::steady_clock::now() - start;
  reply(res, 200,
        {{"ok", !checked.diags.has_errors()},
         {"ms", ms.count()},
         {"diagnostics", std::move(diagnostics)},
         {"view", std::move(view)}});
}

std::optional<std::string> EditorRoutes::canonical(const Body& body, const std::string& rel,
                                                   Response& res) const {
  std::string text, base;
  if (!body.string("text", text, res) || !body.string("base", base, res, false)) {
    return std::nullopt;
  }
  Diagnostics diags;
  auto out =
      body.has("base") ? canonical_text(text, base, rel, diags) : canonical_text(text, rel, diags);
  if (!out) {
    reply(res, 422,
          {{"error", "the text has no canonical form (not JSON, or no known \"format\")"},
           {"diagnostics", diagnostics_json(diags, project_)}});
  }
  return out;
}

void EditorRoutes::format(const Request& req, Response& res) const {
  Body body;
  std::string rel;
  if (!body.parse(req, res) || !body.string("path", rel, res, false)) return;
  if (!rel.empty() && !resolve(rel, res)) return;
  if (auto text = canonical(body, rel, res)) reply(res, 200, {{"text", *text}});
}

void EditorRoutes::save(const Request& req, Response& res) {
  Body body;
  std::string rel, expect;
  if (!body.parse(req, res) || !body.string("path", rel, res) ||
      !body.string("expect_stamp", expect, res, false)) {
    return;
  }
  auto path = resolve(rel, res);
  if (!path) return;
  if (!editable_name(rel)) {
    return fail(res, 403,
                "the editor writes only *.diagram.json, *.scenario.json and *.cases.json");
  }
  auto text = canonical(body, rel, res);
  if (!text) return;
  std::lock_guard lock(write_mutex_);
  std::error_code ec;
  if (fs::exists(*path, ec)) {
    auto bytes = fs::is_regular_file(*path, ec) ? read_bytes(*path) : std::nullopt;
    if (!bytes) return fail(res, 400, "'" + rel + "' is not a readable file");
    std::string stamp = file_stamp(*bytes);
    if (stamp != expect && !body.flag("force")) {
      return reply(
          res, 409,
          {{"error", "'" + rel + "' changed on disk since it was opened"}, {"stamp", stamp}});
    }
    if (*bytes == *text) return reply(res, 200, {{"stamp", stamp}, {"changed", false}});
  }
  std::string error;
  if (!write_atomically(*path, *text, error)) return fail(res, 500, error);
  reply(res, 200, {{"stamp", file_stamp(*text)}, {"changed", true}});
}

void EditorRoutes::create(const Request& req, Response& res) {
  Body body;
  std::string rel, name, kind = "empty";
  if (!body.parse(req, res) || !body.string("path", rel, res) ||
      !body.string("template", kind, res, false) || !body.string("name", name, res, false)) {
    return;
  }
  auto path = resolve(rel, res);
  if (!path) return;
  if (!rel.ends_with(kDiagramSuffix)) return fail(res, 403, "a new diagram is a *.diagram.json");
  const DiagramTemplate* t = find_diagram_template(kind);
  if (!t) return fail(res, 400, "unknown template '" + kind + "' (empty, subdiagram or robot)");
  if (name.empty()) {
    name = path->filename().string();
    name.resize(name.size() - kDiagramSuffix.size());
  }
  std::string text = template_text(*t, name);
  std::lock_guard lock(write_mutex_);
  std::error_code ec;
  if (fs::exists(*path, ec)) return fail(res, 409, "'" + rel + "' exists already");
  std::string error;
  if (!write_atomically(*path, text, error)) return fail(res, 500, error);
  reply(res, 201,
        {{"path", project_.relative(*path)}, {"stamp", file_stamp(text)}, {"text", text}});
}

json assignable_result(const std::optional<Type>& from, const std::string& from_text,
                       const std::string& to_text) {
  auto to = sim::parse_catalog_type(to_text);
  if (!from || !to) {
    return {{"ok", false}, {"reason", "unknown type '" + (from ? to_text : from_text) + "'"}};
  }
  if (formica::assignable(*from, *to)) return {{"ok", true}};
  return {{"ok", false},
          {"code", kTypeMismatchCode},
          {"reason", type_mismatch_reason(*from, *to)},
          {"hint", type_mismatch_hint(*from, *to, /*suggest_cast=*/true)}};
}

void EditorRoutes::assignable(const Request& req, Response& res) const {
  Body body;
  std::string from_text;
  if (!body.parse(req, res) || !body.string("from", from_text, res)) return;
  const nlohmann::json& to = body.json().contains("to") ? body.json()["to"] : nlohmann::json();
  if (!to.is_array()) return fail(res, 400, "\"to\" must be an array of type names");
  auto from = sim::parse_catalog_type(from_text);
  json results = json::array();
  for (const auto& t : to) {
    if (!t.is_string()) return fail(res, 400, "\"to\" must be an array of type names");
    results.push_back(assignable_result(from, from_text, t.get<std::string>()));
  }
  reply(res, 200, {{"results", std::move(results)}});
}

void EditorRoutes::templates(Response& res) const {
  json list = json::array();
  for (const auto& t : diagram_templates()) {
    list.push_back({{"name", t.name},
                    {"title", t.title},
                    {"doc", t.doc},
                    {"text", template_text(t, "untitled")}});
  }
  reply(res, 200, list);
}

}  // namespace

std::string file_stamp(std::string_view bytes) {
  return sha256_hex(bytes);
}

void add_editor_routes(httplib::Server& server, ProjectDir& project) {
  // Owned by the handlers: it lives as long as the server's routes.
  auto r = std::make_shared<EditorRoutes>(project);
  server.Get("/api/catalog", [r](const Request& req, Response& res) { r->catalog(req, res); });
  server.Post("/api/check", [r](const Request& req, Response& res) { r->check(req, res); });
  server.Post("/api/format", [r](const Request& req, Response& res) { r->format(req, res); });
  server.Put("/api/file", [r](const Request& req, Response& res) { r->save(req, res); });
  server.Post("/api/file/new", [r](const Request& req, Response& res) { r->create(req, res); });
  server.Post("/api/assignable",
              [r](const Request& req, Response& res) { r->assignable(req, res); });
  server.Get("/api/templates", [r](const Request&, Response& res) { r->templates(res); });
}

}  // namespace formica::studio
