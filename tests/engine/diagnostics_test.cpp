// The bad-input corpus (tests/data/bad/, one file per case, named after the code it must
// produce) and the rules every diagnostic follows: a stable code, file:line:column, all
// errors collected, errors stop compilation and warnings do not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "blocks/library.h"
#include "engine/compile/compiler.h"
#include "engine/load/loader.h"

namespace formica {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = FORMICA_SOURCE_DIR;
const fs::path kBadDir = kSourceDir / "tests/data/bad";

// Codes produced by cases generated in this file rather than committed as files (a file
// that does not exist, a 64 MiB file, 100,000 nested brackets, 600 broken blocks).
// E303 (VPL input too large): VplBadInput.LargeFilesAndDecompressionBombsAreE303 (tests/vpl)
// makes its 50 MB file and its decompression bomb rather than keep them in the tree.
// E312 (VPL project without its diagram file): VplBadInput.AProjectWhoseDiagramFileIsMissingIsE312
// writes its project file at test time, so that no MRDS project file lives in the tree.
// E015, E016, E017 (a string, the blocks, the wires past their limits):
// LinearCheck.AStringPastTheLimitIsE015, LinearCheck.FilesPastTheBlockOrWireLimitAreE016AndE017
// and LinearCheck.SubDiagramsThatMultiplyPastTheLimitAreE016Once
// (tests/engine/linear_check_test.cpp).
const std::vector<std::string> kGeneratedCodes = {"E005", "E006", "E007", "E015", "E016",
                                                  "E017", "E303", "E312", "N001"};

// The only diagnostics without line:column: E006 (too large) and E007 (cannot read) are
// about the whole file and come before a byte of it is parsed; N001 is about the list.
bool has_no_position(const std::string& code) {
  return code == "E006" || code == "E007" || code == "N001";
}

std::vector<fs::path> diagram_files(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().string().ends_with(".diagram.json")) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// "E012-duplicate-block-id.diagram.json" -> "E012"
std::string code_of(const fs::path& file) {
  std::string name = file.filename().string();
  return name.substr(0, name.find('-'));
}

std::string stem_of(const fs::path& file) {
  std::string name = file.filename().string();
  return name.substr(0, name.size() - std::string(".diagram.json").size());
}

struct Result {
  std::shared_ptr<const Schedule> schedule;
  Diagnostics diags;
};

Result compile_path(const fs::path& file) {
  Result r;
  r.schedule = compile_file(file.string(), standard_library(), r.diags);
  return r;
}

Result compile_bad(std::string_view stem) {
  return compile_path(kBadDir / (std::string(stem) + ".diagram.json"));
}

const Diagnostic* find(const Diagnostics& diags, std::string_view code) {
  for (const auto& d : diags.items()) {
    if (d.code == code) return &d;
  }
  return nullptr;
}

std::vector<std::string> codes(const Diagnostics& diags) {
  std::vector<std::string> out;
  for (const auto& d : diags.items()) out.push_back(d.code);
  return out;
}

// A scratch file in the build tree, named after the test that writes it (tests may run in
// parallel processes).
fs::path scratch(std::string_view name) {
  fs::path dir = fs::path(FORMICA_BINARY_DIR) / "tests/diagnostics_scratch";
  fs::create_directories(dir);
  return dir / (std::string(name) + ".diagram.json");
}

void write_file(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

// ------------------------------------------------------------------------------------------
// Every file of the corpus.

class BadInputFile : public ::testing::TestWithParam<fs::path> {};

TEST_P(BadInputFile, ProducesTheCodeInItsName) {
  const fs::path& file = GetParam();
  const std::string code = code_of(file);
  const DiagnosticCode* entry = find_diagnostic_code(code);
  ASSERT_NE(entry, nullptr) << file.filename() << " is named after an unknown code";

  Result r = compile_path(file);  // (b): no crash, no exception
  const std::string all = format_diagnostics(r.diags);

  // (a) The code is among the diagnostics.
  EXPECT_TRUE(r.diags.contains(code)) << "expected " << code << ", got:\n" << all;

  // (c) Every diagnostic points into the file, except whole-file ones.
  for (const auto& d : r.diags.items()) {
    if (has_no_position(d.code)) continue;
    EXPECT_GT(d.loc.line, 0) << format_diagnostic(d);
    EXPECT_GT(d.loc.column, 0) << format_diagnostic(d);
    EXPECT_EQ(fs::path(d.loc.file).filename(), file.filename()) << format_diagnostic(d);
    EXPECT_FALSE(d.message.empty()) << format_diagnostic(d);
  }

  // (d) Errors stop compilation; warnings alone do not.
  if (entry->severity == Severity::Error) {
    EXPECT_EQ(r.schedule, nullptr) << all;
    EXPECT_TRUE(r.diags.has_errors()) << all;
  } else {
    EXPECT_FALSE(r.diags.has_errors()) << "a warning case must hold no error:\n" << all;
    EXPECT_NE(r.schedule, nullptr) << all;
  }
}

std::string test_name(const ::testing::TestParamInfo<fs::path>& info) {
  std::string name = stem_of(info.param);
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputFile, ::testing::ValuesIn(diagram_files(kBadDir)),
                         test_name);

TEST(BadInputCorpus, FilesAreNamedCodeDashWhat) {
  auto files = diagram_files(kBadDir);
  EXPECT_GE(files.size(), 40u);
  for (const auto& f : files) {
    std::string name = f.filename().string();
    ASSERT_GE(name.size(), 6u) << name;
    EXPECT_TRUE(std::isupper(static_cast<unsigned char>(name[0])) && name[4] == '-') << name;
    EXPECT_NE(find_diagnostic_code(code_of(f)), nullptr) << name;
    for (char c : stem_of(f).substr(5)) {
      EXPECT_TRUE(std::islower(static_cast<unsigned char>(c)) ||
                  std::isdigit(static_cast<unsigned char>(c)) || c == '-')
          << name;
    }
  }
}

// Exactly the diagnostics a mistake deserves: one mistake, one report, no cascade of
// follow-on errors about the wires of a block that could not be made.
TEST(BadInputCorpus, OneMistakeGivesOneDiagnostic) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"E010-unknown-block-type", {"E010"}},
      {"E010-missing-subdiagram", {"E010"}},
      {"E014-missing-block-type", {"E014", "E014"}},
      {"E021-unknown-input-port", {"E021"}},
      {"E022-unknown-output-port", {"E022"}},
      {"E027-unknown-field-of-a-wire-end", {"E027"}},
      {"E027-field-of-a-number", {"E027"}},
      {"E027-field-of-any", {"E027"}},
      {"E035-parameter-without-default", {"E035"}},
      {"E035-default-of-wrong-type", {"E035"}},
      {"E037-unknown-type", {"E037"}},
      {"E060-recursive-diagram", {"E060"}},
      {"E061-undeclared-output", {"E061"}},
      {"E070-unknown-variable", {"E070"}},
      {"E071-variable-without-type", {"E071"}},
      // The loader drops a malformed wire, so the input it fed is also reported unwired.
      {"E023-malformed-wire-end", {"E023", "W026"}},
      {"E023-field-on-the-to-end", {"E023", "W026"}},
  };
  for (const auto& [stem, expected] : cases) {
    Result r = compile_bad(stem);
    EXPECT_EQ(codes(r.diags), expected) << stem << ":\n" << format_diagnostics(r.diags);
  }
}

// ------------------------------------------------------------------------------------------
// Generated cases: too big or too odd to commit.

TEST(BadInputGenerated, MissingFileIsE007) {
  Result r = compile_path(kBadDir / "no-such-file.diagram.json");
  ASSERT_TRUE(r.diags.contains("E007")) << format_diagnostics(r.diags);
  EXPECT_EQ(r.schedule, nullptr);
  EXPECT_NE(find(r.diags, "E007")->loc.file.find("no-such-file"), std::string::npos);
}

TEST(BadInputGenerated, DeepNestingIsE005) {
  fs::path path = scratch("deep-nesting");
  write_file(path, std::string(100'000, '['));
  Result r = compile_path(path);
  const Diagnostic* d = find(r.diags, "E005");
  ASSERT_NE(d, nullptr) << format_diagnostics(r.diags);
  EXPECT_EQ(r.schedule, nullptr);
  EXPECT_EQ(d->loc.line, 1);
  EXPECT_EQ(d->loc.column, 257);  // the bracket that is one level too deep
  fs::remove(path);
}

TEST(BadInputGenerated, HugeFileIsE006) {
  // A sparse file: 64 MiB + 1 byte on paper, almost nothing on disk. It is refused by its
  // size, before a byte is read.
  fs::path path = scratch("huge");
  write_file(path, "{");
  fs::resize_file(path, (64u << 20) + 1);
  Result r = compile_path(path);
  EXPECT_TRUE(r.diags.contains("E006")) << format_diagnostics(r.diags);
  EXPECT_EQ(r.schedule, nullptr);
  fs::remove(path);

  // The same limit, smaller, through the reader's API.
  Diagnostics diags;
  auto doc = read_json_file((kSourceDir / "diagrams/examples/counter.diagram.json").string(), diags,
                            JsonLimits{.max_bytes = 64});
  EXPECT_FALSE(doc.has_value());
  EXPECT_TRUE(diags.contains("E006")) << format_diagnostics(diags);
}

TEST(BadInputGenerated, TooManyDiagnosticsEndWithN001) {
  std::string text = R"({ "format": "formica-diagram/1", "name": "flood", "blocks": [)";
  for (int i = 0; i < 600; ++i) {
    text += std::string(i ? "," : "") + "\n  { \"id\": \"b" + std::to_string(i) +
            "\", \"type\": \"math.ad\" }";
  }
  text += "\n] }\n";
  Diagnostics diags;
  auto spec = load_diagram_text(text, "flood.diagram.json", diags);
  ASSERT_TRUE(spec.has_value());
  EXPECT_EQ(compile(*spec, standard_library(), diags), nullptr);
  ASSERT_EQ(diags.items().size(), Diagnostics::kMaxItems + 1);
  EXPECT_EQ(diags.items().back().code, "N001");
  EXPECT_EQ(diags.items().back().severity, Severity::Note);
  EXPECT_EQ(diags.error_count(), 600u);  // counted, though not all kept
  EXPECT_EQ(diags.items()[499].loc.line, 501);
}

// ------------------------------------------------------------------------------------------
// The table of codes.

TEST(DiagnosticCodes, EveryCodeHasATest) {
  std::set<std::string> tested(kGeneratedCodes.begin(), kGeneratedCodes.end());
  for (const auto& f : diagram_files(kBadDir)) tested.insert(code_of(f));
  // Scenario codes: each file there is checked by BadScenario.EachFileGivesItsCode (tests/sim).
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(kSourceDir / "tests/data/bad-scenarios", ec)) {
    if (entry.path().string().ends_with(".scenario.json")) tested.insert(code_of(entry.path()));
  }
  // VPL import codes: each file there is checked by VplBadInput.EachFileGivesItsCode (tests/vpl).
  for (const auto& entry : fs::directory_iterator(kSourceDir / "tests/data/bad-vpl", ec)) {
    std::string name = entry.path().filename().string();
    if (name != "README.md") tested.insert(name.substr(0, name.find('-')));
  }
  for (const auto& c : diagnostic_codes()) {
    EXPECT_TRUE(tested.count(std::string(c.code)))
        << c.code << " (" << c.title
        << ") has no file in tests/data/bad/ or tests/data/bad-scenarios/ and no generated case";
  }
  for (const auto& code : kGeneratedCodes) EXPECT_NE(find_diagnostic_code(code), nullptr) << code;
}

TEST(DiagnosticCodes, AreUniqueAndDescribed) {
  std::set<std::string_view> seen;
  for (const auto& c : diagnostic_codes()) {
    EXPECT_TRUE(seen.insert(c.code).second) << "duplicate " << c.code;
    ASSERT_EQ(c.code.size(), 4u) << c.code;
    char expected = c.severity == Severity::Error     ? 'E'
                    : c.severity == Severity::Warning ? 'W'
                                                      : 'N';
    EXPECT_EQ(c.code[0], expected) << c.code;
    EXPECT_FALSE(c.title.empty()) << c.code;
    EXPECT_FALSE(c.explanation.empty()) << c.code;
  }
}

// ------------------------------------------------------------------------------------------
// Messages and hints.

TEST(Diagnostics, UnknownInputSuggestsTheClosestPort) {
  Result r = compile_bad("E021-unknown-input-port");
  const Diagnostic* d = find(r.diags, "E021");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->message, "block 'target' has no input 'mastr'");
  EXPECT_EQ(d->hint, "inputs of formation.follower_target are: master (did you mean 'master'?)");
  EXPECT_EQ(d->block, "target");
  EXPECT_EQ(d->loc.pointer, "/wires/1/to");
}

TEST(Diagnostics, UnknownBlockTypeSuggestsTheClosestType) {
  Result calculate = compile_bad("E010-misspelt-calculate");
  ASSERT_NE(find(calculate.diags, "E010"), nullptr);
  EXPECT_EQ(find(calculate.diags, "E010")->message, "unknown block type 'flow.calcualte'");
  EXPECT_EQ(find(calculate.diags, "E010")->hint, "did you mean 'flow.calculate'?");

  Result add = compile_bad("E010-unknown-block-type");
  ASSERT_NE(find(add.diags, "E010"), nullptr);
  EXPECT_EQ(find(add.diags, "E010")->hint, "did you mean 'math.add'?");

  // Nothing close: say where types come from rather than guess.
  Result missing = compile_bad("E010-missing-subdiagram");
  ASSERT_NE(find(missing.diags, "E010"), nullptr);
  EXPECT_NE(find(missing.diags, "E010")->hint.find("nor a diagram file"), std::string::npos);
}

TEST(Diagnostics, MisspeltNamesSuggestTheIntendedOne) {
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"E009-unknown-key", "E009", "did you mean 'params'?"},
      {"E030-unknown-parameter", "E030", "did you mean 'period'?"},
      {"E034-undeclared-reference", "E034", "did you mean 'period'?"},
      {"E053-unknown-function", "E053", "did you mean 'sqrt'?"},
      {"E061-undeclared-output", "E061", "did you mean 'count'?"},
      {"E022-unknown-output-port", "E022",
       "outputs of flow.clock are: tick, error (did you mean 'tick'?)"},
      {"E020-wire-to-unknown-block", "E020", "expected a block id: tick, twice"},
      {"E027-unknown-field-of-a-wire-end", "E027",
       "its fields are: x, z, heading (did you mean 'heading'?)"},
  };
  for (const auto& [stem, code, hint] : cases) {
    Result r = compile_bad(stem);
    const Diagnostic* d = find(r.diags, code);
    ASSERT_NE(d, nullptr) << stem;
    EXPECT_EQ(d->hint, hint) << stem;
  }
}

TEST(Diagnostics, CycleMessagePrintsThePath) {
  Result r = compile_bad("E042-cycle-without-state");
  const Diagnostic* d = find(r.diags, "E042");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->message, "cycle within one wave: ping -> pong -> entry -> ping");
}

TEST(Diagnostics, CycleThroughAVariableIsNotAnError) {
  Result r = compile_path(kSourceDir / "tests/data/good/variable-cycle.diagram.json");
  EXPECT_NE(r.schedule, nullptr);
  EXPECT_TRUE(r.diags.items().empty()) << format_diagnostics(r.diags);
}

TEST(Diagnostics, ExpressionErrorsPointAtTheCharacter) {
  // The string "1 +" opens at column 73, so its end (offset 3) is at column 73 + 1 + 3.
  Result r = compile_bad("E050-expression-syntax");
  const Diagnostic* d = find(r.diags, "E050");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->loc.line, 6);
  EXPECT_EQ(d->loc.column, 77);
  EXPECT_EQ(d->block, "calc");
  EXPECT_EQ(d->loc.pointer, "/blocks/1/params/expression");

  Result types = compile_bad("E052-expression-type");
  ASSERT_NE(find(types.diags, "E052"), nullptr);
  EXPECT_EQ(find(types.diags, "E052")->message, "operator '+' cannot be applied to bool and int");
}

TEST(Diagnostics, AllIndependentErrorsAreReported) {
  Result r = compile_bad("E032-three-independent-errors");
  EXPECT_EQ(r.schedule, nullptr);
  EXPECT_EQ(codes(r.diags), (std::vector<std::string>{"E032", "E010", "E030"}))
      << format_diagnostics(r.diags);
  EXPECT_EQ(r.diags.error_count(), 3u);
  // In file order, each on its own line.
  ASSERT_EQ(r.diags.items().size(), 3u);
  EXPECT_EQ(r.diags.items()[0].loc.line, 6);
  EXPECT_EQ(r.diags.items()[1].loc.line, 7);
  EXPECT_EQ(r.diags.items()[2].loc.line, 8);
}

TEST(Diagnostics, FormatLooksLikeACompiler) {
  const fs::path file = kBadDir / "E012-duplicate-block-id.diagram.json";
  Result r = compile_path(file);
  const Diagnostic* d = find(r.diags, "E012");
  ASSERT_NE(d, nullptr);
  std::string text = format_diagnostic(*d);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            file.string() + ":6:13: error[E012]: duplicate block id 'tick'");
  EXPECT_NE(text.find("\n  hint: each block in a diagram needs its own id\n"), std::string::npos)
      << text;

  Result warning = compile_bad("W036-unused-parameter");
  ASSERT_NE(find(warning.diags, "W036"), nullptr);
  text = format_diagnostic(*find(warning.diags, "W036"));
  EXPECT_EQ(text.substr(0, text.find('\n')),
            (kBadDir / "W036-unused-parameter.diagram.json").string() +
                ":6:5: warning[W036]: parameter 'gain' of diagram 'leftover_parameter' is never "
                "used");

  // Without a position: "file: error[...]"; without a file: just the severity.
  Diagnostic whole{Severity::Error, "E007", {"x.diagram.json"}, {}, "cannot read it", "check"};
  EXPECT_EQ(format_diagnostic(whole),
            "x.diagram.json: error[E007]: cannot read it\n  hint: check\n");
  Diagnostic bare{Severity::Note, "N001", {}, {}, "too many", {}};
  EXPECT_EQ(format_diagnostic(bare), "note[N001]: too many\n");
}

// ------------------------------------------------------------------------------------------
// Robustness: thousands of broken variants of the good files.

// One random edit of the kinds a bad editor, a bad merge or a bad disk makes.
void mutate(std::string& text, std::mt19937& rng) {
  static const std::string kBytes =
      std::string("{}[],:\"\\0123456789.-+eE tfn\n$") + '\0' + "\xff\xc3";
  auto pick = [&](size_t n) { return n ? static_cast<size_t>(rng() % n) : 0; };
  if (text.empty()) {
    text.push_back(kBytes[pick(kBytes.size())]);
    return;
  }
  size_t at = pick(text.size());
  switch (rng() % 6) {
    case 0:  // a byte replaced by one that matters to JSON
      text[at] = kBytes[pick(kBytes.size())];
      break;
    case 1:  // such a byte inserted
      text.insert(at, 1, kBytes[pick(kBytes.size())]);
      break;
    case 2:  // a few bytes deleted
      text.erase(at, 1 + pick(16));
      break;
    case 3:  // truncated
      text.resize(at);
      break;
    case 4:  // any byte at all
      text[at] = static_cast<char>(rng() & 0xff);
      break;
    default: {  // a span duplicated elsewhere
      size_t len = std::min<size_t>(1 + pick(40), text.size() - at);
      std::string span = text.substr(at, len);
      text.insert(pick(text.size()), span);
    }
  }
}

TEST(BadInput, RandomMutationsNeverCrash) {
  // The seeds: every shipped diagram and good fixture that compiles cleanly today.
  std::vector<fs::path> candidates = diagram_files(kSourceDir / "tests/data/good");
  for (const char* dir : {"diagrams", "diagrams/examples", "diagrams/parts", "tests/data/sub"}) {
    for (const auto& f : diagram_files(kSourceDir / dir)) candidates.push_back(f);
  }
  std::vector<fs::path> files;
  std::vector<std::string> texts;
  for (const auto& f : candidates) {
    if (compile_path(f).diags.has_errors()) continue;
    std::ifstream in(f, std::ios::binary);
    texts.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    files.push_back(f);
  }
  ASSERT_GE(files.size(), 2u);

  std::mt19937 rng(20240601);
  int failures = 0;
  for (int i = 0; i < 4000; ++i) {
    size_t which = rng() % files.size();
    std::string text = texts[which];
    int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) mutate(text, rng);

    Diagnostics diags;
    std::shared_ptr<const Schedule> schedule;
    // Named like the original, so sub-diagram types resolve beside it.
    auto spec = load_diagram_text(text, files[which].string(), diags);
    if (spec) schedule = compile(*spec, standard_library(), diags);
    if (!schedule) {
      ++failures;
      EXPECT_TRUE(diags.has_errors())
          << "mutation " << i << " of " << files[which].filename() << " failed without an error:\n"
          << format_diagnostics(diags) << "\n--- text:\n"
          << text;
    } else {
      EXPECT_FALSE(diags.has_errors()) << "mutation " << i << ": a schedule despite errors";
    }
    for (const auto& d : diags.items()) {
      if (d.severity != Severity::Error || has_no_position(d.code)) continue;
      EXPECT_GT(d.loc.line, 0) << "mutation " << i << ": " << format_diagnostic(d);
    }
    if (::testing::Test::HasFailure()) break;  // one reproducer is enough
  }
  EXPECT_GT(failures, 1000);  // most mutations must break the file, or the test tests little
}

}  // namespace
}  // namespace formica
