#include "vpl/source.h"

#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

namespace formica::vpl {
namespace {

namespace fs = std::filesystem;

SourceRef at_file(const std::string& file) {
  return SourceRef::fixed(SourceLoc{file, 0, 0, ""});
}

std::string mib(size_t bytes) {
  return std::to_string(bytes >> 20) + " MiB";
}

// Line and column (1-based) of a byte offset into text.
std::pair<int, int> line_column(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, static_cast<int>(offset - line_start) + 1};
}

// The deepest nesting and the number of elements, without recursion (a hostile document
// can be deeper than any stack).
std::pair<size_t, size_t> depth_and_count(const pugi::xml_node& root) {
  size_t deepest = 0, count = 0;
  std::vector<std::pair<pugi::xml_node, size_t>> stack{{root, 1}};
  while (!stack.empty()) {
    auto [node, depth] = stack.back();
    stack.pop_back();
    ++count;
    deepest = std::max(deepest, depth);
    for (auto c = node.first_child(); c; c = c.next_sibling()) {
      if (c.type() == pugi::node_element) stack.emplace_back(c, depth + 1);
    }
  }
  return {deepest, count};
}

bool declares_doctype(std::string_view text) {
  size_t root = text.find('<');
  while (root != std::string_view::npos &&
         (text.compare(root, 2, "<?") == 0 || text.compare(root, 4, "<!--") == 0)) {
    size_t end = text.compare(root, 2, "<?") == 0 ? text.find("?>", root) : text.find("-->", root);
    if (end == std::string_view::npos) return false;
    root = text.find('<', end);
  }
  return root != std::string_view::npos && text.compare(root, 9, "<!DOCTYPE") == 0;
}

}  // namespace

std::optional<std::string> read_bytes(const std::string& path, const Limits& limits,
                                      Diagnostics& diags) {
  std::error_code ec;
  auto size = fs::file_size(path, ec);
  if (ec || !fs::is_regular_file(path, ec)) {
    diags.add("E300", at_file(path), "cannot read '" + path + "'",
              "the file does not exist or is not a regular file");
    return std::nullopt;
  }
  if (size > limits.max_file_bytes) {
    diags.add("E303", at_file(path),
              "'" + path + "' is " + std::to_string(size) + " bytes, more than the " +
                  mib(limits.max_file_bytes) + " a VPL file may have");
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) {
    diags.add("E300", at_file(path), "cannot read '" + path + "'");
    return std::nullopt;
  }
  return bytes;
}

std::optional<std::string> gunzip(std::string_view packed, const std::string& file,
                                  const Limits& limits, Diagnostics& diags) {
  if (packed.size() < 18 || static_cast<unsigned char>(packed[0]) != 0x1f ||
      static_cast<unsigned char>(packed[1]) != 0x8b) {
    diags.add("E301", at_file(file), "'" + file + "' is not gzip-compressed",
              "VPL's *.xml.compressed files are gzip streams (they start with the bytes 1f 8b)");
    return std::nullopt;
  }
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) {
    diags.add("E302", at_file(file), "zlib could not start inflating '" + file + "'");
    return std::nullopt;
  }
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data()));
  z.avail_in = static_cast<uInt>(packed.size());
  std::string out;
  std::vector<char> buffer(1 << 16);
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(buffer.data());
    z.avail_out = static_cast<uInt>(buffer.size());
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) break;
    out.append(buffer.data(), buffer.size() - z.avail_out);
    if (out.size() > limits.max_inflated_bytes) {
      inflateEnd(&z);
      diags.add("E303", at_file(file),
                "'" + file + "' expands to more than " + mib(limits.max_inflated_bytes),
                "a real VPL diagram is well under a megabyte; this may be a decompression bomb");
      return std::nullopt;
    }
  }
  std::string why = z.msg ? z.msg : "";
  inflateEnd(&z);
  if (rc != Z_STREAM_END) {
    std::string what = rc == Z_BUF_ERROR || rc == Z_OK ? "truncated" : "corrupt";
    diags.add("E302", at_file(file),
              "'" + file + "' is " + what + " gzip" + (why.empty() ? "" : " (" + why + ")"),
              "the file was cut short or damaged; save the project again in VPL");
    return std::nullopt;
  }
  return out;
}

std::optional<XmlFile> parse_xml(std::string text, const std::string& file, std::string_view root,
                                 const Limits& limits, Diagnostics& diags) {
  if (declares_doctype(text)) {
    diags.add("E306", SourceRef::fixed(SourceLoc{file, 1, 1, ""}),
              "'" + file + "' declares a document type (<!DOCTYPE>)",
              "VPL files have none; Formica reads no DTD and expands no entity");
    return std::nullopt;
  }
  XmlFile xml{file, std::move(text), std::make_unique<pugi::xml_document>()};
  auto result = xml.doc->load_buffer(xml.text.data(), xml.text.size(), pugi::parse_default,
                                     pugi::encoding_auto);
  if (!result) {
    auto [line, column] = line_column(xml.text, static_cast<size_t>(result.offset));
    diags.add("E304", SourceRef::fixed(SourceLoc{file, line, column, ""}),
              std::string("'") + file + "' is not well-formed XML: " + result.description());
    return std::nullopt;
  }
  auto element = xml.doc->document_element();
  if (local_name(element) != root) {
    diags.add("E305", SourceRef::fixed(xml_loc(xml, element)),
              "'" + file + "' has the root element <" + std::string(element.name()) + ">, not <" +
                  std::string(root) + ">",
              root == "ViewModel" ? "a VPL diagram's root is <ViewModel>"
                                  : "a VPL project file's root is <RoboticsProject>");
    return std::nullopt;
  }
  auto [depth, count] = depth_and_count(element);
  if (depth > limits.max_depth || count > limits.max_elements) {
    diags.add("E303", SourceRef::fixed(xml_loc(xml, element)),
              "'" + file + "' nests " + std::to_string(depth) + " elements deep and holds " +
                  std::to_string(count) + " elements, more than the importer reads (" +
                  std::to_string(limits.max_depth) + " deep, " +
                  std::to_string(limits.max_elements) + " elements)");
    return std::nullopt;
  }
  return xml;
}

std::string_view local_name(const pugi::xml_node& node) {
  std::string_view name = node.name();
  size_t colon = name.rfind(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

pugi::xml_node child(const pugi::xml_node& node, std::string_view name) {
  for (auto c = node.first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_element && local_name(c) == name) return c;
  }
  return {};
}

std::string child_text(const pugi::xml_node& node, std::string_view name) {
  std::string_view t = child(node, name).child_value();
  size_t b = t.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  size_t e = t.find_last_not_of(" \t\r\n");
  return std::string(t.substr(b, e - b + 1));
}

std::string xml_path(const pugi::xml_node& node) {
  std::vector<std::string> parts;
  for (auto n = node; n && n.type() == pugi::node_element; n = n.parent()) {
    int index = 1, same = 0;
    for (auto s = n.parent().first_child(); s; s = s.next_sibling()) {
      if (s.type() != pugi::node_element || local_name(s) != local_name(n)) continue;
      ++same;
      if (s == n) index = same;
    }
    std::string part(local_name(n));
    if (same > 1) part += "[" + std::to_string(index) + "]";
    parts.push_back(std::move(part));
  }
  std::string path;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) path += "/" + *it;
  return path;
}

SourceLoc xml_loc(const XmlFile& xml, const pugi::xml_node& node) {
  auto [line, column] = line_column(xml.text, static_cast<size_t>(node.offset_debug()));
  if (node.offset_debug() < 0) line = column = 0;
  return SourceLoc{xml.file, line, column, xml_path(node)};
}

}  // namespace formica::vpl
