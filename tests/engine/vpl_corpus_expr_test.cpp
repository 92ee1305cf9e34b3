// Every expression of the real VPL programs in the corpus must parse: Formica's syntax is a
// superset of what VPL authors wrote. The corpus is third-party and read here at test time
// only; nothing of it is copied into the project.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "engine/expr/expr.h"

#ifdef FORMICA_HAVE_PUGIXML
#include <pugixml.hpp>
#endif

namespace formica::expr {
namespace {

namespace fs = std::filesystem;

fs::path corpus_dir() {
  if (const char* env = std::getenv("FORMICA_VPL_CORPUS"); env && *env) return env;
  return FORMICA_VPL_CORPUS;
}

// The *.xml.compressed files are gzip streams; 16 + MAX_WBITS makes zlib expect the header.
bool gunzip(const fs::path& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  std::string packed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) return false;
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) return false;
  z.next_in = reinterpret_cast<Bytef*>(packed.data());
  z.avail_in = static_cast<uInt>(packed.size());
  char buffer[1 << 16];
  int rc;
  do {
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) break;
    out.append(buffer, sizeof buffer - z.avail_out);
  } while (rc != Z_STREAM_END);
  inflateEnd(&z);
  return rc == Z_STREAM_END;
}

#ifdef FORMICA_HAVE_PUGIXML

// Namespace prefixes vary between files: compare local names.
std::string_view local_name(const pugi::xml_node& node) {
  std::string_view name = node.name();
  size_t colon = name.rfind(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

pugi::xml_node child(const pugi::xml_node& node, std::string_view name) {
  for (pugi::xml_node c : node.children()) {
    if (c.type() == pugi::node_element && local_name(c) == name) return c;
  }
  return {};
}

std::string trimmed(const char* text) {
  std::string s = text;
  size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

struct Expression {
  std::string where;  // Calculate or Choice
  std::string text;
};

// Calculate{Expression} (Calculate and Data blocks) and Choice{Conditions/If|Else{Test}}
// (If and Switch blocks). The ProgramView's Calculate and Choice boxes carry no text.
void collect(const pugi::xml_node& root, std::vector<Expression>& out) {
  std::vector<pugi::xml_node> stack = {root};
  while (!stack.empty()) {
    pugi::xml_node node = stack.back();
    stack.pop_back();
    for (pugi::xml_node c : node.children()) {
      if (c.type() == pugi::node_element) stack.push_back(c);
    }
    std::string_view name = local_name(node);
    if (name == "Calculate") {
      if (pugi::xml_node e = child(node, "Expression")) {
        std::string text = trimmed(e.child_value());
        if (!text.empty()) out.push_back({"Calculate", text});
      }
    } else if (name == "Choice") {
      for (pugi::xml_node condition : child(node, "Conditions").children()) {
        if (condition.type() != pugi::node_element) continue;
        if (pugi::xml_node test = child(condition, "Test")) {
          std::string text = trimmed(test.child_value());
          if (!text.empty()) out.push_back({"Choice", text});
        }
      }
    }
  }
}

#endif

TEST(VplCorpusExpr, EveryExpressionParses) {
#ifndef FORMICA_HAVE_PUGIXML
  GTEST_SKIP() << "built without pugixml";
#else
  fs::path dir = corpus_dir();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) GTEST_SKIP() << "no VPL corpus at " << dir;

  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.size() > 15 &&
        name.compare(name.size() - 15, 15, ".xml.compressed") == 0) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());  // a stable order for the failure list
  if (files.empty()) GTEST_SKIP() << "no *.xml.compressed under " << dir;

  size_t checked = 0, typed = 0;
  for (const auto& file : files) {
    std::string xml;
    if (!gunzip(file, xml)) {
      ADD_FAILURE() << file << ": not a gzip stream";
      continue;
    }
    pugi::xml_document doc;
    pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
    if (!parsed) {
      ADD_FAILURE() << file << ": " << parsed.description();
      continue;
    }
    std::vector<Expression> expressions;
    collect(doc, expressions);
    for (const auto& e : expressions) {
      ++checked;
      Diagnostics diags;
      SourceLoc loc;
      loc.file = file.string();
      EXPECT_TRUE(check_syntax(e.text, diags, loc))
          << file << " (" << e.where << "): " << e.text << "\n"
          << format_diagnostics(diags);
      // Full compilation without a scope fails on most names, but must never fail silently.
      Diagnostics typing;
      if (compile(e.text, Scope{}, typing, loc)) {
        ++typed;
      } else {
        EXPECT_TRUE(typing.has_errors()) << e.text;
      }
    }
  }
  EXPECT_GT(checked, 0u);
  RecordProperty("expressions", static_cast<int>(checked));
  RecordProperty("files", static_cast<int>(files.size()));
  std::cout << "VPL corpus: checked " << checked << " expressions in " << files.size() << " files; "
            << typed << " also type-check with an empty scope\n";
#endif
}

}  // namespace
}  // namespace formica::expr
