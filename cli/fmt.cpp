// `formica fmt`: rewrites files in their canonical form (docs/diagram-format.md), through the
// one formatter (engine/json/canonical.h), or with --check only says which would change.
#include <filesystem>
#include <istream>
#include <iterator>
#include <ostream>

#include "cli/commands.h"
#include "engine/json/canonical.h"
#include "engine/json/json_source.h"
#include "sim/run_files.h"

namespace formica::cli {

namespace {

namespace fs = std::filesystem;

enum class Outcome { Unchanged, Changed, Failed };

struct Tally {
  size_t changed = 0;
  size_t unchanged = 0;
  size_t failed = 0;
};

// The file rewritten in place: a temporary file beside it renamed over it, so that an
// interrupted fmt leaves the old file or the new one. A symbolic link keeps pointing at its
// file, and the file keeps its permissions.
bool rewrite(const std::string& path, const std::string& text, std::ostream& err) {
  std::error_code ec;
  const fs::path target = fs::is_symlink(path, ec) ? fs::canonical(path, ec) : fs::path(path);
  const fs::perms perms = fs::status(target, ec).permissions();
  std::string error;
  if (!sim::write_file_atomically(target.string(), text, error)) {
    err << path << ": error: " << error << "\n";
    return false;
  }
  fs::permissions(target, perms, ec);
  return true;
}

Outcome format_one(const std::string& path, const FmtOptions& options, std::istream& in,
                   std::ostream& out, std::ostream& err) {
  const bool piped = path == "-";
  const std::string name = piped ? "<stdin>" : path;
  Diagnostics diags;
  std::optional<std::string> text;
  if (piped) {
    text = std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } else {
    text = read_json_text(path, diags);
  }
  std::optional<std::string> canonical = text ? canonical_text(*text, name, diags) : std::nullopt;
  if (!canonical) {
    err << format_diagnostics(diags);
    return Outcome::Failed;
  }
  const bool changes = *canonical != *text;
  if (options.check) {
    if (changes) out << "would reformat " << name << "\n";
  } else if (piped || options.to_stdout) {
    out << *canonical;
  } else if (changes) {
    if (!rewrite(path, *canonical, err)) return Outcome::Failed;
    out << "reformatted " << name << "\n";
  }
  return changes ? Outcome::Changed : Outcome::Unchanged;
}

std::string files(size_t n) {
  return std::to_string(n) + (n == 1 ? " file" : " files");
}

}  // namespace

int fmt(const FmtOptions& options, std::istream& in, std::ostream& out, std::ostream& err) {
  Tally tally;
  bool printed_text = options.to_stdout && !options.check;
  for (const std::string& path : options.files) {
    printed_text = printed_text || (path == "-" && !options.check);
    switch (format_one(path, options, in, out, err)) {
      case Outcome::Changed:
        ++tally.changed;
        break;
      case Outcome::Unchanged:
        ++tally.unchanged;
        break;
      case Outcome::Failed:
        ++tally.failed;
        break;
    }
  }
  // The summary would mix into the formatted text on stdout.
  if (!printed_text) {
    out << files(options.files.size()) << ": " << tally.changed
        << (options.check ? " would be reformatted, " : " reformatted, ") << tally.unchanged
        << " already canonical";
    if (tally.failed > 0) out << ", " << tally.failed << " with errors";
    out << "\n";
  }
  if (tally.failed > 0) return kExitFailed;
  return options.check && tally.changed > 0 ? kExitFailed : kExitOk;
}

}  // namespace formica::cli
