// Errors are values: every problem found in a file is collected as a Diagnostic with a
// stable code, a position and a hint, and all of them are reported, never only the first.
#pragma once

#include <concepts>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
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

/// Where a diagnostic is (a SourceLoc, or a SourceRef that makes one), and a callable that
/// makes its hint: what Diagnostics::add takes to defer the work until it is needed.
template <class W>
concept Location = std::is_convertible_v<const W&, SourceLoc>;
template <class F>
concept MakesHint = std::is_invocable_r_v<std::string, F&>;

class Diagnostics {
 public:
  /// Adds a diagnostic; its severity comes from the code table.
  Diagnostic& add(std::string_view code, SourceLoc loc, std::string message, std::string hint = {},
                  std::string block = {});
  /// The same, with file:line:column and the pointer worked out only when it is kept. (A
  /// template only so that add(code, {}, ...) still means an unknown SourceLoc.)
  template <std::same_as<SourceRef> Ref>
  Diagnostic& add(std::string_view code, const Ref& loc, std::string message, std::string hint = {},
                  std::string block = {}) {
    return add(
        code, loc, std::move(message), [&] { return std::move(hint); }, std::move(block));
  }
  /// The same, with a deferred hint: make_hint() runs only when the diagnostic is kept (one
  /// of the first kMaxItems); past the cap a diagnostic is only counted. A hint that searches
  /// names (did_you_mean over the catalog or a diagram's ids) costs one search, and a file of
  /// 100,000 bad items with as many different names would make as many.
  ///   diags.add("E020", w.to_loc, "unknown block '" + id + "'",
  ///             [&] { return did_you_mean(id, block_ids(), "a block id"); });
  template <Location Where, MakesHint MakeHint>
  Diagnostic& add(std::string_view code, const Where& loc, std::string message,
                  MakeHint&& make_hint, std::string block = {}) {
    Diagnostic* d = begin(code);
    if (!d) return dropped();
    d->loc = loc;
    d->message = std::move(message);
    d->hint = make_hint();
    d->block = std::move(block);
    return *d;
  }
  /// Adds other's diagnostics, and counts those it only counted (past its cap) too.
  void append(const Diagnostics& other);

  bool has_errors() const { return errors_ > 0; }
  /// Every error and warning added, kept or not: exact however many there are.
  size_t error_count() const { return errors_; }
  size_t warning_count() const { return warnings_; }
  const std::vector<Diagnostic>& items() const { return items_; }
  bool contains(std::string_view code) const;
  void clear() {
    items_.clear();
    errors_ = 0;
    warnings_ = 0;
    truncated_ = false;
  }

  /// Stops collecting more than this many (a huge broken file must not flood the terminal).
  static constexpr size_t kMaxItems = 500;

 private:
  // Counts a diagnostic of `code` and returns its new item, or null past the cap (after
  // noting once, N001, that the rest are not shown).
  Diagnostic* begin(std::string_view code);
  static Diagnostic& dropped();  // where a diagnostic past the cap is written, per thread
  void note_truncated();

  std::vector<Diagnostic> items_;
  size_t errors_ = 0;
  size_t warnings_ = 0;
  bool truncated_ = false;
};

/// "error", "warning" or "note", as diagnostics print it.
std::string_view severity_name(Severity s);

/// "file:3:9: error[E012]: message\n  hint: ...\n"
std::string format_diagnostic(const Diagnostic& d);
std::string format_diagnostics(const Diagnostics& ds);

/// The closest candidate by edit distance, if it is close enough to be a likely typo.
std::string closest_name(std::string_view name, const std::vector<std::string>& candidates);
/// How many searches closest_name (and did_you_mean) has made in this process: tests count
/// them to prove that a huge broken file makes one per diagnostic kept, not one per item.
uint64_t name_search_count();
/// "a, b, c": the first `limit` names, then ", ..." when there are more.
std::string name_list(const std::vector<std::string>& names, size_t limit = 20);
/// "did you mean 'x'?" or, failing that, "expected one of: a, b, c".
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates,
                         std::string_view what = "one of");

}  // namespace formica
