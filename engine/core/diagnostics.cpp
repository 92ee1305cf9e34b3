#include "engine/core/diagnostics.h"

#include <algorithm>
#include <stdexcept>

namespace formica {

const DiagnosticCode* find_diagnostic_code(std::string_view code) {
  for (const auto& c : diagnostic_codes()) {
    if (c.code == code) return &c;
  }
  return nullptr;
}

Diagnostic& Diagnostics::add(std::string_view code, SourceLoc loc, std::string message,
                             std::string hint, std::string block) {
  const DiagnosticCode* entry = find_diagnostic_code(code);
  if (!entry) throw std::logic_error("unregistered diagnostic code " + std::string(code));
  Diagnostic d{entry->severity,  std::string(code),  std::move(loc),
               std::move(block), std::move(message), std::move(hint)};
  if (d.severity == Severity::Error) ++errors_;
  if (items_.size() >= kMaxItems) {
    thread_local Diagnostic sink;  // per thread: files are checked on several at once
    if (!truncated_) {
      truncated_ = true;
      items_.push_back(Diagnostic{
          Severity::Note, "N001", {}, {}, "too many diagnostics; the rest are not shown", {}, 0});
    }
    sink = std::move(d);
    return sink;
  }
  items_.push_back(std::move(d));
  return items_.back();
}

void Diagnostics::append(const Diagnostics& other) {
  for (const auto& d : other.items_) {
    if (d.code == "N001") continue;
    add(d.code, d.loc, d.message, d.hint, d.block).expr_column = d.expr_column;
  }
}

size_t Diagnostics::warning_count() const {
  return static_cast<size_t>(std::count_if(items_.begin(), items_.end(), [](const Diagnostic& d) {
    return d.severity == Severity::Warning;
  }));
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
size_t edit_distance(std::string_view a, std::string_view b) {
  auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) ==
           std::tolower(static_cast<unsigned char>(y));
  };
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t cost = same(a[i - 1], b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

std::string closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = SIZE_MAX;
  for (const auto& c : candidates) {
    size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // A typo is a small fraction of the word: one edit in three letters at most.
  size_t limit = std::max<size_t>(1, std::max(name.size(), best.size()) / 3);
  return best_distance <= limit ? best : std::string();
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
