// The canonical text of diagram, scenario and case files (docs/diagram-format.md, "Canonical
// form"): the one formatter that `formica fmt`, the studio's editor and the VPL importer call,
// so that two writers of the same values write the same bytes.
//
// Only whitespace and the order of some objects' keys change: every number and string keeps
// its exact source text (0 stays 0, 0.0 stays 0.0, "\u00e9" stays "\u00e9"). The layout of a
// file is data, a table of rules keyed by its "format" (canonical_forms()), so that the
// engine knows the layout of scenarios without knowing scenarios.
//
//   Diagnostics diags;
//   if (auto text = canonical_text(read_whole_file(path), path, diags)) save(path, *text);
//   else std::cerr << format_diagnostics(diags);  // E001 at line:column, E003, ...
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/diagnostics.h"

namespace formica {

/// How a container at a path is written.
enum class CanonicalLayout : uint8_t {
  Inline,            // on one line, as everything inside an inline container is
  Expanded,          // one member or element a line
  ExpandedIfNested,  // expanded when a member or element is an object or array, else inline
};

/// One rule: the path it applies to, "" for the file itself and "*" for any key or index
/// ("/blocks/*" is every block), how a container there is written and, for an object, which
/// keys come first (in this order) and last; the others keep the order written, in between.
struct CanonicalRule {
  std::string path;
  CanonicalLayout layout = CanonicalLayout::Inline;
  std::vector<std::string> first = {};
  std::vector<std::string> last = {};
};

/// The canonical form of one file format: a container no rule names is inline, an object no
/// rule names keeps its keys as written.
struct CanonicalForm {
  std::string format;  // "formica-diagram/1"
  std::vector<CanonicalRule> rules;

  /// The rule for a path of keys and indices (as text), or nullptr.
  const CanonicalRule* rule(const std::vector<std::string>& path) const;
};

/// formica-diagram/1, formica-scenario/1 and formica-cases/1, in that order.
const std::vector<CanonicalForm>& canonical_forms();
/// The form of a format string, or nullptr when there is none.
const CanonicalForm* canonical_form(std::string_view format);

/// The canonical text of a file, by its "format". On failure adds diagnostics and returns
/// nullopt: what the JSON reader reports for text that is not JSON (E001 at the line:column
/// where it stops, E002, E004, E005, E006), or E003 for a file without a format that has a
/// canonical form. file is used only in the diagnostics.
std::optional<std::string> canonical_text(std::string_view text, const std::string& file,
                                          Diagnostics& diags);
/// The same, merged with `base` (the text as it was opened, before a client decoded and
/// re-encoded it): every scalar and key of `text` whose decoded value equals the base's at
/// the same path (object members by key, array elements by index) keeps the base's exact
/// source text, so that "\u00e9" and 0.0 survive a round trip through JSON.parse and
/// JSON.stringify. Everything else is text's own. A base that is not JSON is ignored.
std::optional<std::string> canonical_text(std::string_view text, std::string_view base,
                                          const std::string& file, Diagnostics& diags);
/// The same with the form given, whatever the file says its format is.
std::optional<std::string> canonical_text(std::string_view text, const CanonicalForm& form,
                                          const std::string& file, Diagnostics& diags);
/// The same, with the first problem as "line:column: message" in error.
std::optional<std::string> canonical_text(std::string_view text, std::string& error);

}  // namespace formica
