// A JSON reader that remembers where every value came from.
//
// Every Formica diagnostic names file:line:column, and nlohmann-json does not keep the
// positions of values, so this reader parses the text itself, builds the same
// nlohmann::ordered_json tree, and keeps a compact position index beside it. It accepts
// exactly RFC 8259 JSON (no comments, no trailing commas, no NaN) plus a leading UTF-8 BOM,
// and rejects duplicate keys, which nlohmann silently resolves to the last one.
//
//   Diagnostics diags;
//   auto doc = read_json_file("diagrams/follower.diagram.json", diags);
//   if (doc) diags.add("E009", doc->key_loc("/blocks/3/paramz"), "unknown key 'paramz'");
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/diagnostics.h"

namespace formica {

/// A position in a source file, both counting from 1 (0 means unknown). The column counts
/// Unicode code points, not bytes, so that it matches the caret an editor shows on lines
/// with non-ASCII names or docs; a tab counts as one column.
struct JsonPos {
  int line = 0;
  int column = 0;
  friend bool operator==(const JsonPos&, const JsonPos&) = default;
};

/// Where each value of a parsed JSON file starts, and the values themselves (JsonNode reads
/// them). Shared by the document and by every SourceRef into it, so that a diagram spec can
/// keep positions after the document is gone.
class JsonIndex : public std::enable_shared_from_this<JsonIndex> {
 public:
  /// {file, line, column, pointer} of a node: where its key is written when key is set and
  /// it has one (an object member), else where its value starts.
  SourceLoc loc(uint32_t node, bool key) const;
  /// Resolves as much of pointer as exists; returns the deepest node and whether all of it did.
  uint32_t resolve(std::string_view pointer, bool* complete) const;
  /// The child of a container node: an array element by index, an object member by key.
  /// kNone when it has none.
  uint32_t element(uint32_t node, size_t index) const;
  uint32_t member(uint32_t node, std::string_view key) const;

  static constexpr uint32_t kNone = UINT32_MAX;

 private:
  friend class JsonParser;
  friend struct JsonDocument;
  friend class JsonNode;
  // A tree of positions mirroring the document, instead of a map from pointer strings, so
  // that no pointer is built while parsing (a deep file would make that quadratic in
  // memory); a pointer is built from the tree only when a diagnostic asks for one.
  enum class Kind : uint8_t { Null, Bool, Integer, Real, String, Array, Object };
  struct Node {
    JsonPos value;
    JsonPos key;             // object members only
    uint32_t key_begin = 0;  // the member's key, unescaped, in keys_
    uint32_t key_size = 0;
    // Containers: children in file order at children_[first, first+count); objects also:
    // member ordinals sorted by key at by_key_[first, ...). Strings: the unescaped text at
    // strings_[first, first+count). Numbers: numbers_[first]. Booleans: first is the value.
    uint32_t first = 0;
    uint32_t count = 0;
    uint32_t parent = kNone;
    Kind kind = Kind::Null;
  };

  std::string_view key(uint32_t node) const {
    return std::string_view(keys_).substr(nodes_[node].key_begin, nodes_[node].key_size);
  }
  std::string pointer(uint32_t node) const;

  std::string file_;
  std::vector<Node> nodes_;  // pre-order; node 0 is the root
  std::vector<uint32_t> children_;
  std::vector<uint32_t> by_key_;  // parallel to children_ (unused for arrays)
  std::string keys_;              // every member key, unescaped, back to back
  std::string strings_;           // every string value, unescaped, back to back
  std::vector<int64_t> numbers_;  // integers as they are, other numbers as their double's bits
};

/// One value of a parsed file, read from the position index rather than from the
/// nlohmann tree: the loader reads diagrams this way, so that a diagram file needs no
/// tree. Cheap to copy; valid while its document's index lives.
///   JsonNode blocks = doc.node().find("blocks").value();
///   for (size_t i = 0; i < blocks.size(); ++i) use(blocks[i].find("id")->string());
class JsonNode {
 public:
  using value_t = nlohmann::ordered_json::value_t;

  /// The type as nlohmann names it; integers are number_integer, other numbers number_float.
  value_t type() const;
  bool is_object() const { return kind() == JsonIndex::Kind::Object; }
  bool is_array() const { return kind() == JsonIndex::Kind::Array; }
  bool is_string() const { return kind() == JsonIndex::Kind::String; }
  bool is_number() const {
    return kind() == JsonIndex::Kind::Integer || kind() == JsonIndex::Kind::Real;
  }

  /// A string's text; a number's value (as a double); a boolean's.
  std::string_view string() const;
  double number() const;
  bool boolean() const { return node().first != 0; }

  /// The elements of an array or the members of an object, in file order.
  size_t size() const { return is_array() || is_object() ? node().count : 0; }
  JsonNode operator[](size_t i) const;
  /// The key of an object member (for the members operator[] gives).
  std::string_view key() const { return index_->key(node_); }
  /// An object's member by key, if it has one.
  std::optional<JsonNode> find(std::string_view key) const;

  /// Where the value is (and, through SourceRef::key(), where its key is written).
  SourceRef ref() const;
  /// The value as an nlohmann tree (for messages that quote it, and literals).
  nlohmann::ordered_json to_json() const;

 private:
  friend struct JsonDocument;
  JsonNode(const JsonIndex* index, uint32_t node) : index_(index), node_(node) {}
  const JsonIndex::Node& node() const { return index_->nodes_[node_]; }
  JsonIndex::Kind kind() const { return node().kind; }

  const JsonIndex* index_;
  uint32_t node_;
};

/// A parsed JSON file and where each of its values starts.
struct JsonDocument {
  nlohmann::ordered_json root;  // object keys keep file order; null when read without a tree
  std::string file;             // as given to the reader

  /// Where the value at a JSON pointer starts ("/blocks/3/params/L"; "" is the root). For a
  /// string that is its opening quote. A pointer that does not resolve gives the position of
  /// its nearest ancestor that does, so that "missing key" diagnostics point at the object.
  JsonPos position(std::string_view pointer) const;
  /// Where the key of an object member starts (its opening quote): key_position("/params/L")
  /// is where "L" is written. For an array element or the root this is the value's position;
  /// for a pointer that does not resolve, the nearest ancestor's position().
  JsonPos key_position(std::string_view pointer) const;
  /// {file, line, column, pointer} for a diagnostic about the value at pointer.
  SourceLoc loc(std::string_view pointer) const;
  /// {file, line, column, pointer} for a diagnostic about the key at pointer.
  SourceLoc key_loc(std::string_view pointer) const;
  /// The same as loc(pointer), for later: nothing is looked up until a diagnostic needs it.
  /// The value must exist (std::logic_error otherwise).
  ///   SourceRef wire = doc.ref("/wires/3");  SourceRef to = wire.member("to");
  SourceRef ref(std::string_view pointer) const;
  /// The value at a JSON pointer as a JsonNode; it must exist (std::logic_error otherwise).
  JsonNode node(std::string_view pointer = "") const;

 private:
  friend class JsonParser;
  friend class JsonNode;
  // SourceRef lets only the document make refs into an index.
  static SourceRef ref_to(const JsonIndex& index, uint32_t node);
  // Walked independently of root: editing root afterwards cannot make a lookup read out of
  // bounds, edited parts simply keep their parsed positions.
  std::shared_ptr<const JsonIndex> index_;
};

/// Limits that keep a hostile or mistaken file (a binary, a generated monster) from
/// exhausting memory or time. The defaults match E005, E006 and E015 in the code table.
struct JsonLimits {
  size_t max_bytes = 64u << 20;
  int max_depth = 256;           // arrays and objects nested in each other; the root container is 1
  size_t max_string = 1u << 20;  // bytes of one string or key, once unescaped
};

/// Whether a document gets an nlohmann tree (JsonDocument::root). Without one, root is null
/// and the values are read through JsonDocument::node(); building and destroying the tree
/// is most of the cost of reading a large diagram.
enum class JsonTree : uint8_t { Build, Skip };

/// Reads and parses a JSON file. On failure adds one or more diagnostics and returns nullopt:
/// E007 cannot read, E006 too large, E002 empty, E004 not UTF-8 text (NUL bytes or invalid
/// UTF-8), E005 nested deeper than max_depth, E001 malformed JSON (including duplicate keys)
/// at the position where parsing stopped, saying what was expected.
std::optional<JsonDocument> read_json_file(const std::string& path, Diagnostics& diags,
                                           const JsonLimits& limits = {},
                                           JsonTree tree = JsonTree::Build);

/// Only the reading of read_json_file: the file's bytes, or nullopt after E007 or E006.
std::optional<std::string> read_json_text(const std::string& path, Diagnostics& diags,
                                          const JsonLimits& limits = {});

/// Parses text as if read from file (used only in positions and messages).
std::optional<JsonDocument> parse_json(std::string_view text, const std::string& file,
                                       Diagnostics& diags, const JsonLimits& limits = {},
                                       JsonTree tree = JsonTree::Build);

/// Escapes one key for use as a JSON pointer token: "~" becomes "~0", "/" becomes "~1".
///   "/params/" + json_pointer_escape("a/b")  ->  "/params/a~1b"
std::string json_pointer_escape(std::string_view key);

}  // namespace formica
