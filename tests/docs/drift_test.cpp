// The docs and the comments must name only what exists. Every Markdown file of the
// repository and the comments of every source file are scanned for four kinds of name:
//   - a test, written <Suite>.<Name> (in backticks in Markdown, anywhere in a comment),
//     with the forms gtest itself prints (<Prefix>/<Suite>.<Name>/<param>, <Suite>.*),
//     <Suite>.<Start>... for the tests whose names begin so, and, in backticks after a
//     full name, the shorthand `.<Name>` for another test of the same suite;
//   - a command, written `formica VERB`, checked against the CLI's add_subcommand calls;
//   - a repository path (engine/..., docs/..., tests/..., ./setup.sh, ...), which must
//     exist; tokens holding glob or placeholder characters are not paths and are skipped;
//   - a Markdown file, which must exist relative to the repository root or to the folder
//     of the file that names it. The project's notes outside the repository are allowed
//     only when written as a path into ../shared/.
// The scanner itself is tested below on small made-up texts, so that a scanner that finds
// nothing fails as loudly as a doc that names something gone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace formica {
namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------------------------------
// What exists.

struct Facts {
  std::set<std::string> tests;           // "<Suite>.<Name>": TEST, TEST_F, TEST_P, TYPED_TEST
  std::set<std::string> param_tests;     // those of TEST_P and TYPED_TEST_P
  std::set<std::string> instantiations;  // "<Prefix>/<Suite>": INSTANTIATE_TEST_SUITE_P
  std::set<std::string> verbs;           // the `formica` subcommands
  std::function<bool(const std::string&)> exists;  // a path relative to the repository root
};

bool ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// C++ text split into code (literals blanked) and comments, each as long as the text and
// with the text's newlines, so that offsets and line numbers carry over.
struct Split {
  std::string code;
  std::string comments;
};

Split split_cpp(const std::string& t) {
  const size_t n = t.size();
  Split s{std::string(n, ' '), std::string(n, ' ')};
  for (size_t k = 0; k < n; ++k) {
    if (t[k] == '\n') s.code[k] = s.comments[k] = '\n';
  }
  auto keep = [&](std::string& dst, size_t from, size_t to) {
    for (size_t k = from; k < to && k < n; ++k) {
      if (t[k] != '\n') dst[k] = t[k];
    }
  };
  auto quoted_end = [&](size_t open, char quote) {  // one past the closing quote
    size_t k = open + 1;
    while (k < n && t[k] != quote && t[k] != '\n') k += t[k] == '\\' ? 2 : 1;
    return std::min(k + 1, n);
  };
  size_t i = 0;
  while (i < n) {
    const char c = t[i];
    const char next = i + 1 < n ? t[i + 1] : '\0';
    if (c == '/' && next == '/') {
      size_t end = std::min(t.find('\n', i), n);
      keep(s.comments, i, end);
      i = end;
    } else if (c == '/' && next == '*') {
      size_t end = t.find("*/", i + 2);
      end = end == std::string::npos ? n : end + 2;
      keep(s.comments, i, end);
      i = end;
    } else if (c == '"') {
      size_t b = i;
      while (b > 0 && ident_char(t[b - 1])) --b;
      const std::string prefix = t.substr(b, i - b);
      if (prefix == "R" || prefix == "LR" || prefix == "uR" || prefix == "UR" || prefix == "u8R") {
        size_t open = t.find('(', i);
        if (open == std::string::npos) return s;
        const std::string close = ")" + t.substr(i + 1, open - i - 1) + "\"";
        size_t end = t.find(close, open);
        i = end == std::string::npos ? n : end + close.size();
      } else {
        i = quoted_end(i, '"');
      }
    } else if (c == '\'') {
      size_t b = i;
      while (b > 0 && (ident_char(t[b - 1]) || t[b - 1] == '.')) --b;
      if (b < i && std::isdigit(static_cast<unsigned char>(t[b]))) {
        s.code[i++] = c;  // a digit separator: 1'000
      } else {
        i = quoted_end(i, '\'');
      }
    } else {
      if (c != '\n') s.code[i] = c;
      ++i;
    }
  }
  return s;
}

// The comment part of a shell or CMake file: from a '#' that starts a line or follows a
// blank, to the end of the line.
std::string hash_comments(const std::string& t) {
  std::string out(t.size(), ' ');
  bool in_comment = false;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] == '\n') {
      out[k] = '\n';
      in_comment = false;
      continue;
    }
    if (!in_comment && t[k] == '#' &&
        (k == 0 || t[k - 1] == '\n' || t[k - 1] == ' ' || t[k - 1] == '\t')) {
      in_comment = true;
    }
    if (in_comment) out[k] = t[k];
  }
  return out;
}

// The tests that C++ code defines and instantiates, added to `facts`.
void collect_tests(const std::string& text, Facts& facts) {
  const std::string code = split_cpp(text).code;
  auto skip_blank = [&](size_t k) {
    while (k < code.size() && std::isspace(static_cast<unsigned char>(code[k]))) ++k;
    return k;
  };
  auto read_ident = [&](size_t& k) {
    size_t b = k;
    while (k < code.size() && ident_char(code[k])) ++k;
    return code.substr(b, k - b);
  };
  for (size_t i = 0; i < code.size();) {
    if (!ident_char(code[i]) || (i > 0 && ident_char(code[i - 1]))) {
      ++i;
      continue;
    }
    std::string macro = read_ident(i);
    static const std::set<std::string> kTests = {"TEST", "TEST_F", "TEST_P", "TYPED_TEST",
                                                 "TYPED_TEST_P"};
    static const std::set<std::string> kInstantiations = {
        "INSTANTIATE_TEST_SUITE_P", "INSTANTIATE_TEST_CASE_P", "INSTANTIATE_TYPED_TEST_SUITE_P"};
    if (!kTests.count(macro) && !kInstantiations.count(macro)) continue;
    size_t k = skip_blank(i);
    if (k >= code.size() || code[k] != '(') continue;
    k = skip_blank(k + 1);
    std::string first = read_ident(k);
    k = skip_blank(k);
    if (first.empty() || k >= code.size() || code[k] != ',') continue;
    k = skip_blank(k + 1);
    std::string second = read_ident(k);
    if (second.empty()) continue;
    if (kInstantiations.count(macro)) {
      facts.instantiations.insert(first + "/" + second);
    } else {
      facts.tests.insert(first + "." + second);
      if (macro.ends_with("_P")) facts.param_tests.insert(first + "." + second);
    }
    i = k;
  }
}

// The subcommands that C++ code defines with CLI11's add_subcommand("verb", ...).
void collect_verbs(const std::string& text, Facts& facts) {
  const std::string code = split_cpp(text).code;
  const std::string call = "add_subcommand";
  for (size_t i = code.find(call); i != std::string::npos; i = code.find(call, i + 1)) {
    size_t k = i + call.size();
    while (k < code.size() && std::isspace(static_cast<unsigned char>(code[k]))) ++k;
    if (k >= code.size() || code[k] != '(') continue;
    ++k;
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    if (k >= text.size() || text[k] != '"') continue;
    size_t end = text.find('"', k + 1);
    if (end != std::string::npos) facts.verbs.insert(text.substr(k + 1, end - k - 1));
  }
}

// ------------------------------------------------------------------------------------------
// The scanner: one file's text in, every name that does not exist out.

enum class Syntax { Markdown, CppComments, HashComments };

struct Finding {
  std::string file;
  int line = 0;
  std::string what;
};

struct Scan {
  std::vector<Finding> findings;
  std::map<std::string, int> checked;  // mentions checked, by kind: test, verb, path, markdown
};

// The repository's folders whose paths docs name, and the project notes kept outside it.
const std::vector<std::string> kPathPrefixes = {"engine/",   "blocks/", "sim/",   "cli/",
                                                "diagrams/", "tests/",  "bench/", "docs/",
                                                "scripts/",  ".ci/"};
const std::set<std::string> kOutsideNotes = {"DESIGN", "STYLE", "VPL-NOTES", "PAPER-NOTES"};

bool camel(const std::string& s) {
  if (s.empty() || !std::isupper(static_cast<unsigned char>(s[0]))) return false;
  bool lower = false;
  for (char c : s) {
    if (!ident_char(c)) return false;
    lower = lower || std::islower(static_cast<unsigned char>(c));
  }
  return lower;
}

// `pattern` with '*' for any run of characters.
bool glob_match(std::string_view pattern, std::string_view s) {
  if (pattern.empty()) return s.empty();
  if (pattern[0] == '*') {
    for (size_t k = 0; k <= s.size(); ++k) {
      if (glob_match(pattern.substr(1), s.substr(k))) return true;
    }
    return false;
  }
  return !s.empty() && s[0] == pattern[0] && glob_match(pattern.substr(1), s.substr(1));
}

class Scanner {
 public:
  Scanner(const Facts& facts, std::string file) : facts_(facts), file_(std::move(file)) {
    dir_ = fs::path(file_).parent_path().string();
  }

  Scan scan(const std::string& text, Syntax syntax) {
    std::string body = syntax == Syntax::Markdown      ? text
                       : syntax == Syntax::CppComments ? split_cpp(text).comments
                                                       : hash_comments(text);
    std::istringstream in(body);
    std::string line;
    bool fenced = false;
    for (line_ = 1; std::getline(in, line); ++line_) {
      bool fence = syntax == Syntax::Markdown && line.find("```") != std::string::npos &&
                   line.find_first_not_of(" \t") == line.find("```");
      if (fence) fenced = !fenced;
      // Where test names count: in Markdown only code (backticks, fenced blocks).
      std::string code(line.size(), ' ');
      for (size_t b = line.find('`'); b != std::string::npos;) {
        size_t e = line.find('`', b + 1);
        if (e == std::string::npos) break;
        code.replace(b + 1, e - b - 1, line.substr(b + 1, e - b - 1));
        b = line.find('`', e + 1);
      }
      tests_in(syntax == Syntax::Markdown && !fenced && !fence ? code : line, line);
      verbs_in(line);
      paths_in(line);
    }
    return std::move(result_);
  }

 private:
  void report(const std::string& what) { result_.findings.push_back({file_, line_, what}); }

  static bool test_token_char(char c) { return ident_char(c) || c == '/' || c == '.' || c == '*'; }

  // `s` is the part of `line` where test names count, the rest blanked.
  void tests_in(const std::string& s, const std::string& line) {
    for (size_t i = 0; i < s.size(); ++i) {
      if (!test_token_char(s[i]) || (i > 0 && test_token_char(s[i - 1]))) continue;
      size_t e = i;
      while (e < s.size() && test_token_char(s[e])) ++e;
      std::string token = s.substr(i, e - i);
      bool span = i > 0 && line[i - 1] == '`' && e < line.size() && line[e] == '`';
      i = e;
      // A name cut short with an ellipsis stands for the names it begins.
      if (token.ends_with("...")) token = token.substr(0, token.size() - 3) + "*";
      if (span && token.size() > 1 && token[0] == '.' && camel(token.substr(1))) {
        // `.<Name>` after `<Suite>.<Other>`: another test of the same suite.
        if (!last_suite_.empty())
          check_test("", last_suite_, token.substr(1), "", "`" + token + "`");
        continue;
      }
      while (!token.empty() && token.back() == '.') token.pop_back();
      // <Prefix>/<Suite>.<Name>/<param>: the parts between slashes, one with the dot.
      std::vector<std::string> parts;
      for (size_t b = 0;;) {
        size_t slash = token.find('/', b);
        parts.push_back(
            token.substr(b, slash == std::string::npos ? std::string::npos : slash - b));
        if (slash == std::string::npos) break;
        b = slash + 1;
      }
      size_t dotted = 0;
      while (dotted < parts.size() && parts[dotted].find('.') == std::string::npos) ++dotted;
      if (dotted == parts.size() || dotted > 1) continue;
      std::string prefix = dotted == 1 ? parts[0] : "";
      if (!prefix.empty() && !camel(prefix)) continue;
      const std::string& middle = parts[dotted];
      size_t dot = middle.find('.');
      std::string suite = middle.substr(0, dot);
      std::string name = middle.substr(dot + 1);
      if (!camel(suite) || name.find('.') != std::string::npos) continue;
      bool wild =
          name == "*" ||
          (!name.empty() && std::isupper(static_cast<unsigned char>(name[0])) &&
           std::all_of(name.begin(), name.end(), [](char c) { return ident_char(c) || c == '*'; }));
      if (!wild) continue;
      std::string param = dotted + 1 < parts.size() ? parts[dotted + 1] : "";
      check_test(prefix, suite, name, param, token);
    }
  }

  void check_test(const std::string& prefix, const std::string& suite, const std::string& name,
                  const std::string& param, const std::string& written) {
    ++result_.checked["test"];
    last_suite_ = suite;
    std::vector<std::string> in_suite;
    for (const auto& t : facts_.tests) {
      if (t.starts_with(suite + ".")) in_suite.push_back(t.substr(suite.size() + 1));
    }
    if (in_suite.empty()) {
      report("test " + written + ": there is no test suite " + suite);
      return;
    }
    if (!prefix.empty() && !facts_.instantiations.count(prefix + "/" + suite)) {
      report("test " + written + ": there is no INSTANTIATE_TEST_SUITE_P(" + prefix + ", " + suite +
             ", ...)");
      return;
    }
    bool found = false;
    for (const auto& t : in_suite) found = found || glob_match(name, t);
    if (!found) {
      std::string list;
      for (const auto& t : in_suite) list += (list.empty() ? "" : ", ") + t;
      report("test " + written + " does not exist; " + suite + " has: " + list);
      return;
    }
    if (!param.empty() && name.find('*') == std::string::npos &&
        !facts_.param_tests.count(suite + "." + name)) {
      report("test " + written + ": " + suite + "." + name + " is not parameterised");
    }
  }

  void verbs_in(const std::string& s) {
    const std::string word = "formica";
    for (size_t i = s.find(word); i != std::string::npos; i = s.find(word, i + 1)) {
      if (i > 0 && (ident_char(s[i - 1]) || s[i - 1] == '-' || s[i - 1] == '.')) continue;
      size_t k = i + word.size();
      if (k >= s.size() || (s[k] != ' ' && s[k] != '\t')) continue;
      while (k < s.size() && (s[k] == ' ' || s[k] == '\t')) ++k;
      size_t b = k;
      while (k < s.size() && (std::islower(static_cast<unsigned char>(s[k])) || s[k] == '-' ||
                              std::isdigit(static_cast<unsigned char>(s[k])))) {
        ++k;
      }
      if (b == k || !std::islower(static_cast<unsigned char>(s[b]))) continue;
      std::string verb = s.substr(b, k - b);
      if (verb == "command" || verb == "commands") continue;  // "the formica command"
      ++result_.checked["verb"];
      if (!facts_.verbs.count(verb)) {
        std::string list;
        for (const auto& v : facts_.verbs) list += " " + v;
        report("command `formica " + verb + "` does not exist; the verbs are:" + list);
      }
    }
  }

  static bool path_token_char(char c) {
    return ident_char(c) || static_cast<unsigned char>(c) >= 0x80 ||
           std::string_view("./-*<>{}[]?$~%@+").find(c) != std::string_view::npos;
  }

  bool exists_here(const std::string& path) const {
    if (facts_.exists(path)) return true;
    return !dir_.empty() && facts_.exists((fs::path(dir_) / path).lexically_normal().string());
  }

  void paths_in(const std::string& s) {
    for (size_t i = 0; i < s.size(); ++i) {
      if (!path_token_char(s[i]) || (i > 0 && path_token_char(s[i - 1]))) continue;
      size_t e = i;
      while (e < s.size() && path_token_char(s[e])) ++e;
      std::string token = s.substr(i, e - i);
      i = e;
      // Globs, placeholders and elisions name no one file.
      bool placeholder =
          token.find("...") != std::string::npos || token.find("NN") != std::string::npos ||
          std::any_of(token.begin(), token.end(), [](char c) {
            return static_cast<unsigned char>(c) >= 0x80 ||
                   std::string_view("*<>{}[]?$~%@+").find(c) != std::string_view::npos;
          });
      if (placeholder) continue;
      while (!token.empty() && (token.back() == '.' || token.back() == '-')) token.pop_back();
      if (token.starts_with("./")) token = token.substr(2);
      if (token.empty() || token.starts_with("../shared/")) continue;
      if (token.starts_with("../")) {
        // Relative to the file that names it, as a Markdown link is.
        std::string resolved = (fs::path(dir_) / token).lexically_normal().generic_string();
        ++result_.checked["path"];
        if (resolved.starts_with("..")) {
          report("path " + token + " points outside the repository (only ../shared/ may)");
        } else if (!facts_.exists(resolved)) {
          report("path " + token + " does not exist");
        }
        continue;
      }
      bool prefixed = std::any_of(kPathPrefixes.begin(), kPathPrefixes.end(),
                                  [&](const std::string& p) { return token.starts_with(p); });
      std::string stem = token.substr(0, token.find('.'));
      if (kOutsideNotes.count(stem) && (token == stem || token == stem + ".md")) {
        ++result_.checked["markdown"];
        report("`" + token +
               "` is a note outside the repository: point to the doc in docs/ that holds "
               "the fact, or write its path in ../shared/");
      } else if (token.ends_with(".md") && !prefixed) {
        ++result_.checked["markdown"];
        if (!exists_here(token)) report("Markdown file " + token + " is not in the repository");
      } else if (prefixed || (token.find('/') == std::string::npos && token.ends_with(".sh"))) {
        ++result_.checked["path"];
        if (!facts_.exists(token) &&
            !(token.find('/') == std::string::npos && exists_here(token))) {
          report("path " + token + " does not exist");
        }
      }
    }
  }

  const Facts& facts_;
  std::string file_;
  std::string dir_;
  int line_ = 0;
  std::string last_suite_;
  Scan result_;
};

Scan scan(const Facts& facts, const std::string& file, const std::string& text, Syntax syntax) {
  return Scanner(facts, file).scan(text, syntax);
}

std::string str(const std::vector<Finding>& findings) {
  std::string out;
  for (const auto& f : findings)
    out += f.file + ":" + std::to_string(f.line) + ": " + f.what + "\n";
  return out;
}

// ------------------------------------------------------------------------------------------
// The repository.

const fs::path kRoot = FORMICA_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string repo_path(const fs::path& p) {
  return p.lexically_relative(kRoot).generic_string();
}

// Every file under `dir`, sorted, leaving out test data.
std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_directory() && it->path() == kRoot / "tests" / "data") {
      it.disable_recursion_pending();
    } else if (it->is_regular_file()) {
      out.push_back(it->path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Facts repo_facts() {
  Facts facts;
  for (const auto& p : files_under(kRoot / "tests")) {
    if (p.extension() == ".cpp" || p.extension() == ".h") collect_tests(read(p), facts);
  }
  for (const auto& p : files_under(kRoot / "cli")) {
    if (p.extension() == ".cpp") collect_verbs(read(p), facts);
  }
  facts.exists = [](const std::string& path) { return fs::exists(kRoot / path); };
  return facts;
}

// The files to scan: Markdown at the top, in docs/ and in the code folders; the comments
// of the sources, build files and scripts.
std::vector<std::pair<fs::path, Syntax>> scanned_files() {
  std::vector<std::pair<fs::path, Syntax>> out;
  for (const char* top : {"README.md", "setup.sh", "test.sh", "CMakeLists.txt", ".ci/run"}) {
    fs::path p = kRoot / top;
    if (fs::exists(p))
      out.push_back({p, p.extension() == ".md" ? Syntax::Markdown : Syntax::HashComments});
  }
  for (const char* dir :
       {"docs", "diagrams", "engine", "blocks", "sim", "cli", "tests", "bench", "scripts"}) {
    for (const auto& p : files_under(kRoot / dir)) {
      std::string ext = p.extension().string();
      if (ext == ".md") {
        out.push_back({p, Syntax::Markdown});
      } else if (ext == ".h" || ext == ".hpp" || ext == ".cpp" || ext == ".cc") {
        out.push_back({p, Syntax::CppComments});
      } else if (ext == ".sh" || ext == ".cmake" || p.filename() == "CMakeLists.txt") {
        out.push_back({p, Syntax::HashComments});
      }
    }
  }
  return out;
}

// ------------------------------------------------------------------------------------------
// The repository's docs and comments.

TEST(DocsDrift, EveryTestCommandPathAndDocNamedExists) {
  const Facts facts = repo_facts();
  ASSERT_GT(facts.tests.size(), 100u) << "the TEST macros under tests/ were not found";
  ASSERT_TRUE(facts.tests.count("DocsDrift.EveryTestCommandPathAndDocNamedExists"));
  ASSERT_TRUE(facts.verbs.count("check") && facts.verbs.count("run"))
      << "cli/*.cpp defines no verbs";
  std::vector<Finding> findings;
  std::map<std::string, int> checked;
  size_t files = 0;
  for (const auto& [path, syntax] : scanned_files()) {
    Scan s = scan(facts, repo_path(path), read(path), syntax);
    findings.insert(findings.end(), s.findings.begin(), s.findings.end());
    for (const auto& [kind, count] : s.checked) checked[kind] += count;
    ++files;
  }
  EXPECT_GT(files, 100u);
  std::cout << "checked in " << files << " files: " << checked["test"] << " test names, "
            << checked["verb"] << " commands, " << checked["path"] << " paths, "
            << checked["markdown"] << " Markdown files\n";
  // A scanner that quietly finds nothing would pass; the repository names many of each.
  for (const char* kind : {"test", "verb", "path"}) EXPECT_GT(checked[kind], 10) << kind;
  EXPECT_TRUE(findings.empty()) << findings.size() << " names in docs and comments name nothing:\n"
                                << str(findings);
}

// ------------------------------------------------------------------------------------------
// The scanner itself, on made-up files.

Facts fake_facts() {
  Facts facts;
  collect_tests(
      "TEST(Alpha, DoesOne) {}\n"
      "TEST_F(Alpha, DoesTwo) {}\n"
      "TEST_P(Beta,\n       CasesPass) {}\n"
      "INSTANTIATE_TEST_SUITE_P(Table, Beta, ::testing::Values(1));\n"
      "// TEST(Gamma, InAComment) is no test\n"
      "const char* s = \"TEST(Gamma, InAString)\";\n",
      facts);
  collect_verbs(
      "app.add_subcommand(\"check\", \"Check\");\n// app.add_subcommand(\"gone\", \"\");\n", facts);
  facts.exists = [](const std::string& p) {
    static const std::set<std::string> kFiles = {"docs",       "docs/semantics.md",    "engine",
                                                 "engine/run", "engine/run/runtime.h", "README.md",
                                                 "setup.sh",   "docs/world.md"};
    std::string q = p.ends_with("/") ? p.substr(0, p.size() - 1) : p;
    return kFiles.count(q) > 0;
  };
  return facts;
}

std::vector<int> lines_of(const Scan& s) {
  std::vector<int> out;
  for (const auto& f : s.findings) out.push_back(f.line);
  return out;
}

TEST(DocsDrift, FindsTheTestMacros) {
  Facts facts = fake_facts();
  EXPECT_EQ(facts.tests,
            (std::set<std::string>{"Alpha.DoesOne", "Alpha.DoesTwo", "Beta.CasesPass"}));
  EXPECT_EQ(facts.param_tests, (std::set<std::string>{"Beta.CasesPass"}));
  EXPECT_EQ(facts.instantiations, (std::set<std::string>{"Table/Beta"}));
  EXPECT_EQ(facts.verbs, (std::set<std::string>{"check"}));
}

TEST(DocsDrift, SplitsCommentsFromCode) {
  Split s = split_cpp(
      "int a = 1'000;  // one\n"
      "auto t = R\"x(// not a comment )\" )x\"; /* two\nthree */ char c = '\"';\n"
      "const char* u = \"http://x\"; // four\n");
  EXPECT_EQ(s.comments.size(), s.code.size());
  std::string words;
  for (char c : s.comments) {
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '\n') words += c;
  }
  EXPECT_EQ(words, "one\ntwo\nthree\nfour\n");
  EXPECT_NE(s.code.find("1'000"), std::string::npos);
  EXPECT_NE(s.code.find("char c ="), std::string::npos);
}

TEST(DocsDrift, FindsABadNameOfEachKind) {
  const std::string doc =
      "# A doc\n"                                                 // 1
      "Proved by `Alpha.DoesThree`.\n"                            // 2: no such test
      "Proved by `Gamma.DoesOne`.\n"                              // 3: no such suite
      "Proved by `Other/Beta.CasesPass/join`.\n"                  // 4: no such instantiation
      "Proved by `Alpha.DoesOne/join`.\n"                         // 5: not parameterised
      "Proved by `Alpha.DoesOne`, `.DoesFour`.\n"                 // 6: shorthand, no such test
      "Run `formica explain E021`.\n"                             // 7: no such verb
      "See engine/value.h and `docs/gone.md`.\n"                  // 8: two missing paths
      "The design is in DESIGN.md, the notes in VPL-NOTES.\n"     // 9: two outside notes
      "Read [the paper notes](paper-notes.md).\n"                 // 10: no such Markdown file
      "Run ./nothing.sh first.\n"                                 // 11: no such script
      "Proved by `Alpha.Never...`.\n"                             // 12: no test begins so
      "See [it](../engine/run/gone.h), ../../elsewhere/x.txt\n";  // 13: missing, outside
  Scan s = scan(fake_facts(), "docs/fake.md", doc, Syntax::Markdown);
  EXPECT_EQ(lines_of(s), (std::vector<int>{2, 3, 4, 5, 6, 7, 8, 8, 9, 9, 10, 11, 12, 13, 13}))
      << str(s.findings);

  // In comments a test name needs no backticks; the code around comments is not read.
  const std::string source =
      "// Checked by Alpha.DoesThree, see engine/run/gone.h.\n"          // 1: test and path
      "const char* s = \"Alpha.Missing engine/gone.h formica gone\";\n"  // 2: a string, not read
      "int x;  /* then `formica gone` */\n";                             // 3: verb
  Scan c = scan(fake_facts(), "engine/run/fake.cpp", source, Syntax::CppComments);
  EXPECT_EQ(lines_of(c), (std::vector<int>{1, 1, 3})) << str(c.findings);

  Scan h = scan(fake_facts(), "scripts/fake.sh", "echo $# engine/gone  # see docs/gone.md\n",
                Syntax::HashComments);
  EXPECT_EQ(lines_of(h), (std::vector<int>{1})) << str(h.findings);
}

TEST(DocsDrift, AcceptsWhatExists) {
  const std::string doc =
      "Proved by `Alpha.DoesOne`, `.DoesTwo` and `Alpha.*`.\n"
      "Proved by `Table/Beta.CasesPass/join`, `Table/Beta.CasesPass/*` and `Beta.Cases*`.\n"
      "Outside backticks Nothing.Here is prose, **Laser.** is bold; `Alpha.Does...` is two.\n"
      "The formica command has verbs.\n"
      "Run `formica check FILE` or build/cli/formica check x; `formica::Time` is a type.\n"
      "See `engine/run/runtime.h:12`, docs/, `engine/run/`, docs/semantics.md.\n"
      "Globs and placeholders: tests/data/rules/*.cases.json, blocks/<family>.cpp, "
      "tests/data/bad/ENNN.\n"
      "The notes: ../shared/DESIGN.md. Start with ./setup.sh, then README.md and "
      "[world](world.md), [runtime.h](../engine/run/runtime.h).\n"
      "```\n"
      "build/cli/formica check docs/semantics.md\n"
      "```\n";
  Scan s = scan(fake_facts(), "docs/fake.md", doc, Syntax::Markdown);
  EXPECT_TRUE(s.findings.empty()) << str(s.findings);
  EXPECT_EQ(s.checked["test"], 7);
  EXPECT_EQ(s.checked["verb"], 3);
}

}  // namespace
}  // namespace formica
