// Reading what a VPL project is made of, within limits: the project file (`*.mvpl`, small
// XML), its gzip-compressed diagram (`Diagrams.xml.compressed`, `Dataflow.xml.compressed`)
// and the XML inside. Every problem is a coded diagnostic (E300-E309) naming the file and,
// for XML, the line:column and the element path; nothing is ever expanded without a bound.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <string_view>

#include "engine/core/diagnostics.h"

namespace formica::vpl {

/// The bounds every input is read within.
struct Limits {
  size_t max_file_bytes = 50u << 20;      // a file on disk, compressed or not
  size_t max_inflated_bytes = 64u << 20;  // what one gzip stream may expand to
  size_t max_depth = 256;                 // XML element nesting
  size_t max_elements = 2'000'000;        // XML elements in one document
};

/// A parsed XML document with its text (kept for line:column of diagnostics).
struct XmlFile {
  std::string file;  // as named in diagnostics
  std::string text;
  std::unique_ptr<pugi::xml_document> doc;
};

/// The bytes of a file; E300 when it cannot be read, E303 when it is larger than the limit.
std::optional<std::string> read_bytes(const std::string& path, const Limits& limits,
                                      Diagnostics& diags);

/// The inflated bytes of a gzip stream: E301 when it is not gzip, E302 when it is truncated
/// or corrupt, E303 when it expands past the limit.
std::optional<std::string> gunzip(std::string_view packed, const std::string& file,
                                  const Limits& limits, Diagnostics& diags);

/// Parsed XML whose root element's local name is `root`: E304 for XML that is not
/// well-formed (at its line:column), E305 for another root, E306 for a document type
/// declaration (VPL files have none; entities are never expanded), E303 past the limits.
std::optional<XmlFile> parse_xml(std::string text, const std::string& file, std::string_view root,
                                 const Limits& limits, Diagnostics& diags);

/// An element's local name, without its namespace prefix ("ns0:Name" is "Name").
std::string_view local_name(const pugi::xml_node& node);
/// The first child element of that local name (an empty node if there is none).
pugi::xml_node child(const pugi::xml_node& node, std::string_view name);
/// The text of that child, trimmed ("" if there is none).
std::string child_text(const pugi::xml_node& node, std::string_view name);
/// The element's path from the root, by local names with 1-based positions among siblings
/// of the same name: "/ViewModel/Program/Activities/Activity[2]/Actions/Action[1]".
std::string xml_path(const pugi::xml_node& node);
/// Where an element is, for a diagnostic: the file, line:column and its xml_path as pointer.
SourceLoc xml_loc(const XmlFile& xml, const pugi::xml_node& node);

}  // namespace formica::vpl
