// Errors are values: every problem found in a file is collected as a Diagnostic with a
// stable code, a position and a hint, and all of them are reported, never only the first.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace formica {

enum class Severity { Error, Warning, Note };

/// Where something is in a source file. line and column count from 1; 0 means unknown.
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;
  std::string pointer;  // JSON pointer, e.g. "/blocks/3/params/L"
};

class JsonIndex;  // engine/json/json_source.h

/// Where a value of a parsed file is, kept until a diagnostic needs it: a handle into the
/// file's position index, so that copying one copies no text, and file:line:column and the
/// JSON pointer are worked out only by loc(). Made by JsonDocument::ref(); an empty one
/// (default) is an unknown location, as SourceLoc{} is.
///   SourceRef type = doc.ref("/blocks/3").member("type");
///   if (unknown) diags.add("E010", type, "unknown block type 'math.ad'");
class SourceRef {
 public:
  SourceRef() = default;
  /// A location known already (one given on the command line, or made in code).
  static SourceRef fixed(SourceLoc loc);

  SourceLoc loc() const;
  operator SourceLoc() const { return loc(); }  // NOLINT: a SourceRef is where a SourceLoc is

  /// An element of the array, a member of the object here; the value must exist.
  SourceRef element(size_t index) const;
  SourceRef member(std::string_view key) const;
  /// Where this member's key is written rather than its value (JsonDocument::key_loc).
  SourceRef key() const;

 private:
  friend struct JsonDocument;
  SourceRef(std::shared_ptr<const JsonIndex> index, uint32_t node, bool key)
      : index_(std::move(index)), node_(node), key_(key) {}

  std::shared_ptr<const JsonIndex> index_;
  std::shared_ptr<const SourceLoc> fixed_;
  uint32_t node_ = 0;
  bool key_ = false;
};

struct Diagnostic {
  Severity severity = Severity::Error;
  std::string code;  // stable, e.g. "E012"; listed in docs/diagnostics.md
  SourceLoc loc;
  std::string block;  // block path, e.g. "formation/follower/target"
  std::string message;
  std::string hint;
  /// In an expression's diagnostic: the column (1-based, in code points) inside the
  /// expression's text where the problem is; 0 when unknown or not an expression.
  int expr_column = 0;
};

/// One entry of the table of every diagnostic code (engine/core/diagnostic_codes.cpp).
struct DiagnosticCode {
  std::string_view code;
  Severity severity;
  std::string_view title;
  std::string_view explanation;
};
const std::vector<DiagnosticCode>& diagnostic_codes();
const DiagnosticCode* find_diagnostic_code(std::string_view code);

class Diagnostics {
 public:
  /// Adds a diagnostic; its severity comes from the code table.
  Diagnostic& add(std::string_view code, SourceLoc loc, std::string message, std::string hint = {},
                  std::string block = {});
  void append(const Diagnostics& other);

  bool has_errors() const { return errors_ > 0; }
  size_t error_count() const { return errors_; }
  size_t warning_count() const;
  const std::vector<Diagnostic>& items() const { return items_; }
  bool contains(std::string_view code) const;
  void clear() {
    items_.clear();
    errors_ = 0;
  }

  /// Stops collecting more than this many (a huge broken file must not flood the terminal).
  static constexpr size_t kMaxItems = 500;

 private:
  std::vector<Diagnostic> items_;
  size_t errors_ = 0;
  bool truncated_ = false;
};

/// "error", "warning" or "note", as diagnostics print it.
std::string_view severity_name(Severity s);

/// "file:3:9: error[E012]: message\n  hint: ...\n"
std::string format_diagnostic(const Diagnostic& d);
std::string format_diagnostics(const Diagnostics& ds);

/// The closest candidate by edit distance, if it is close enough to be a likely typo.
std::string closest_name(std::string_view name, const std::vector<std::string>& candidates);
/// "a, b, c": the first `limit` names, then ", ..." when there are more.
std::string name_list(const std::vector<std::string>& names, size_t limit = 20);
/// "did you mean 'x'?" or, failing that, "expected one of: a, b, c".
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates,
                         std::string_view what = "one of");

}  // namespace formica
