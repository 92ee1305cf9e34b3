#include "engine/core/diagnostics.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <stdexcept>

namespace formica {

const DiagnosticCode* find_diagnostic_code(std::string_view code) {
  // Looked up once per diagnostic: a file of 100,000 bad items asks as many times.
  static const std::map<std::string_view, const DiagnosticCode*> by_code = [] {
    std::map<std::string_view, const DiagnosticCode*> m;
    for (const auto& c : diagnostic_codes()) m.emplace(c.code, &c);
    return m;
  }();
  auto it = by_code.find(code);
  return it == by_code.end() ? nullptr : it->second;
}

Diagnostic* Diagnostics::begin(std::string_view code) {
  const DiagnosticCode* entry = find_diagnostic_code(code);
  if (!entry) throw std::logic_error("unregistered diagnostic code " + std::string(code));
  if (entry->severity == Severity::Error) ++errors_;
  if (entry->severity == Severity::Warning) ++warnings_;
  if (items_.size() >= kMaxItems) {
    note_truncated();
    return nullptr;
  }
  Diagnostic& d = items_.emplace_back();
  d.severity = entry->severity;
  d.code = std::string(code);
  return &d;
}

Diagnostic& Diagnostics::dropped() {
  thread_local Diagnostic sink;  // per thread: files are checked on several at once
  sink = Diagnostic{};
  return sink;
}

void Diagnostics::note_truncated() {
  if (truncated_) return;
  truncated_ = true;
  items_.push_back(Diagnostic{
      Severity::Note, "N001", {}, {}, "too many diagnostics; the rest are not shown", {}, 0});
}

Diagnostic& Diagnostics::add(std::string_view code, SourceLoc loc, std::string message,
                             std::string hint, std::string block) {
  return add(
      code, loc, std::move(message), [&] { return std::move(hint); }, std::move(block));
}

void Diagnostics::append(const Diagnostics& other) {
  size_t kept_errors = 0;
  size_t kept_warnings = 0;
  for (const auto& d : other.items_) {
    if (d.code == "N001") continue;
    kept_errors += d.severity == Severity::Error;
    kept_warnings += d.severity == Severity::Warning;
    add(d.code, d.loc, d.message, d.hint, d.block).expr_column = d.expr_column;
  }
  // What other only counted is counted here too, and not shown here either.
  errors_ += other.errors_ - kept_errors;
  warnings_ += other.warnings_ - kept_warnings;
  if (other.truncated_) note_truncated();
}

bool Diagnostics::contains(std::string_view code) const {
  return std::any_of(items_.begin(), items_.end(),
                     [&](const Diagnostic& d) { return d.code == code; });
}

std::string_view severity_name(Severity s) {
  return s == Severity::Error ? "error" : s == Severity::Warning ? "warning" : "note";
}

std::string format_diagnostic(const Diagnostic& d) {
  std::string s;
  if (!d.loc.file.empty()) {
    s += d.loc.file;
    if (d.loc.line > 0) s += ":" + std::to_string(d.loc.line) + ":" + std::to_string(d.loc.column);
    s += ": ";
  }
  s += severity_name(d.severity);
  s += "[" + d.code + "]: " + d.message + "\n";
  if (!d.block.empty()) s += "  block: " + d.block + "\n";
  if (!d.loc.pointer.empty()) s += "  at: " + d.loc.pointer + "\n";
  if (!d.hint.empty()) s += "  hint: " + d.hint + "\n";
  return s;
}

std::string format_diagnostics(const Diagnostics& ds) {
  std::string s;
  for (const auto& d : ds.items()) s += format_diagnostic(d);
  return s;
}

namespace {

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of two
// neighbouring letters each count one ("cuont" is one edit from "count"). Case is ignored.
// Three rows of the table, each as long as the shorter word: a megabyte-long name costs
// its length in time per candidate, not its length squared in memory.
size_t edit_distance(std::string_view a, std::string_view b) {
  if (a.size() < b.size()) std::swap(a, b);
  auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) ==
           std::tolower(static_cast<unsigned char>(y));
  };
  std::vector<size_t> before(b.size() + 1), prev(b.size() + 1), row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t cost = same(a[i - 1], b[j - 1]) ? 0 : 1;
      row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1])) {
        row[j] = std::min(row[j], before[j - 2] + 1);
      }
    }
    std::swap(before, prev);
    std::swap(prev, row);
  }
  return prev[b.size()];
}

std::atomic<uint64_t> name_searches{0};

}  // namespace

uint64_t name_search_count() {
  return name_searches.load(std::memory_order_relaxed);
}

std::string closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  name_searches.fetch_add(1, std::memory_order_relaxed);
  const std::string* best = nullptr;
  size_t best_distance = SIZE_MAX;
  for (const auto& c : candidates) {
    // The distance is at least the difference in length: such a candidate cannot beat the
    // best so far (ties keep the earlier one), so it needs no table.
    const size_t gap = c.size() > name.size() ? c.size() - name.size() : name.size() - c.size();
    if (gap >= best_distance) continue;
    size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = &c;
    }
  }
  if (!best) return {};
  // A typo is a small fraction of the word: one edit in three letters at most.
  size_t limit = std::max<size_t>(1, std::max(name.size(), best->size()) / 3);
  return best_distance <= limit ? *best : std::string();
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates,
                         std::string_view what) {
  std::string best = closest_name(name, candidates);
  if (!best.empty()) return "did you mean '" + best + "'?";
  if (candidates.empty()) return {};
  return "expected " + std::string(what) + ": " + name_list(candidates);
}

std::string name_list(const std::vector<std::string>& names, size_t limit) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < limit; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > limit) s += ", ...";
  return s;
}

}  // namespace formica
