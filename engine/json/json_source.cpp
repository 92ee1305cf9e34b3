#include "engine/json/json_source.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "engine/core/utf8.h"

namespace formica {

namespace {

using Json = nlohmann::ordered_json;
constexpr uint32_t kNoNode = std::numeric_limits<uint32_t>::max();

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || is_digit(c) || c == '_' || c == '.' ||
         c == '-' || c == '+';
}

std::string hex4(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04X", v & 0xFFFFu);
  return buf;
}

std::string describe_pos(JsonPos p) {
  return "line " + std::to_string(p.line) + ", column " + std::to_string(p.column);
}

// The offset of the first byte that makes text not UTF-8 text (a NUL, or a byte sequence
// RFC 3629 rejects: overlong forms, surrogates, code points above U+10FFFF), or npos.
size_t find_non_text(std::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    // Diagram files are almost all ASCII: take eight bytes at a time while there is no
    // high bit and no zero byte among them.
    while (i + 8 <= n) {
      uint64_t w;
      std::memcpy(&w, s + i, 8);
      const uint64_t high = 0x8080808080808080ull;
      const uint64_t has_zero = (w - 0x0101010101010101ull) & ~w & high;
      if ((w & high) != 0 || has_zero != 0) break;
      i += 8;
    }
    if (i >= n) break;
    const unsigned c = s[i];
    if (c == 0) return i;
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;  // U+D800..U+DFFF are surrogates, not characters
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n) return i;
    if (s[i + 1] < lo || s[i + 1] > hi) return i;
    for (size_t k = 2; k < len; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

// Line and column of a byte offset, counted from begin (after a BOM). Used only on error
// paths and for the first diagnostics, so a plain scan is fine.
JsonPos position_of(std::string_view text, size_t begin, size_t off) {
  JsonPos p{1, 1};
  for (size_t i = begin; i < off && i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++p.line;
      p.column = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++p.column;
    }
  }
  return p;
}

// The bytes that end the fast scan through a string: its end, an escape, a control
// character (an error), and a non-ASCII byte (which makes columns differ from bytes).
constexpr auto kStringStop = [] {
  std::array<bool, 256> stop{};
  for (int c = 0; c < 0x20; ++c) stop[c] = true;
  for (int c = 0x80; c < 0x100; ++c) stop[c] = true;
  stop['"'] = stop['\\'] = true;
  return stop;
}();

}  // namespace

// Parses with an explicit stack of open containers instead of recursion, so that the depth
// limit, not the C++ stack, decides how deep a file may nest.
class JsonParser {
 public:
  JsonParser(std::string_view text, const std::string& file, Diagnostics& diags,
             const JsonLimits& limits, JsonTree tree)
      : text_(text), file_(file), diags_(diags), limits_(limits), tree_(tree == JsonTree::Build) {}

  std::optional<JsonDocument> run() {
    if (text_.size() > limits_.max_bytes || text_.size() >= kNoNode) {
      diags_.add("E006", SourceLoc{file_, 0, 0, ""},
                 "file is " + std::to_string(text_.size()) + " bytes; the limit is " +
                     std::to_string(limits_.max_bytes) + " bytes",
                 "split the file, or check that it is the file you meant");
      return std::nullopt;
    }
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // editors on Windows write a BOM
    begin_ = line_start_ = col_at_ = pos_;
    if (!check_text()) return std::nullopt;
    skip_ws();
    if (pos_ >= text_.size()) {
      diags_.add(
          "E002", SourceLoc{file_, 1, 1, ""},
          text_.size() == begin_ ? "file is empty" : "file holds only whitespace",
          "a diagram file holds one JSON object: { \"format\": \"formica-diagram/1\", ... }");
      return std::nullopt;
    }
    doc_.file = file_;
    index_->file_ = file_;
    // A diagram has about one value per 16 bytes; reserving that avoids most regrowth
    // without holding much more than the tree itself will.
    index_->nodes_.reserve(text_.size() / 16);
    index_->children_.reserve(text_.size() / 16);
    index_->by_key_.reserve(text_.size() / 16);
    index_->keys_.reserve(text_.size() / 8);
    index_->strings_.reserve(text_.size() / 4);
    if (!parse()) return std::nullopt;
    skip_ws();
    if (pos_ < text_.size()) {
      return fail("E001", here(pos_),
                  "expected the end of the file after the JSON value, found " + describe(pos_),
                  text_[pos_] == '/' ? "JSON has no comments"
                                     : "a JSON file holds one value; wrap several in [ ... ]",
                  "");
    }
    if (!duplicates_.empty()) return fail_with_duplicates();
    if (tree_) doc_.root = std::move(values_.back());
    doc_.index_ = std::move(index_);
    return std::move(doc_);
  }

 private:
  struct Frame {
    bool is_object;
    bool empty;         // nothing parsed inside yet
    uint32_t node;      // this container's node
    uint32_t index;     // its index in a parent array (for pointers in diagnostics)
    size_t value_base;  // its elements start here in values_
    size_t child_base;  // and their nodes here in kids_
  };
  struct Key {
    JsonPos pos;
    uint32_t begin = 0;
    uint32_t size = 0;
  };
  struct Duplicate {
    JsonPos pos;
    std::string message, hint, pointer;
  };

  // --- positions -------------------------------------------------------------------------

  // Column of a byte offset on the current line. Positions are asked for in increasing
  // order, so counting on from the last one keeps this linear even on a one-line file.
  JsonPos here(size_t off) {
    if (off < col_at_) {
      if (off < line_start_) return position_of(text_, begin_, off);
      col_at_ = line_start_;
      col_ = 1;
    }
    if (!non_ascii_) {
      col_ += static_cast<int>(off - col_at_);
      col_at_ = off;
      return JsonPos{line_, col_};
    }
    // A column is a code point: count the bytes and take off the UTF-8 continuation bytes
    // (10xxxxxx), eight at a time.
    size_t continuation = 0;
    size_t i = col_at_;
    for (; i + 8 <= off; i += 8) {
      uint64_t w;
      std::memcpy(&w, text_.data() + i, 8);
      const uint64_t high = w & 0x8080808080808080ull;
      if (high != 0) continuation += size_t(std::popcount(high & ~(w << 1)));
    }
    for (; i < off; ++i) continuation += (static_cast<unsigned char>(text_[i]) & 0xC0) == 0x80;
    col_ += static_cast<int>(off - col_at_ - continuation);
    col_at_ = off;
    if (off >= pos_) non_ascii_ = false;
    return JsonPos{line_, col_};
  }

  void skip_ws() {
    const size_t n = text_.size();
    while (pos_ < n) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r') {
        ++pos_;
      } else if (c == '\n') {
        // Only whitespace can hold a line break (strings cannot), so lines are counted here.
        ++pos_;
        ++line_;
        line_start_ = col_at_ = pos_;
        col_ = 1;
        non_ascii_ = false;
      } else {
        break;
      }
    }
  }

  // --- diagnostics -----------------------------------------------------------------------

  bool check_text() {
    const size_t bad = find_non_text(text_.substr(begin_));
    if (bad == std::string_view::npos) return true;
    const size_t off = begin_ + bad;
    const JsonPos p = position_of(text_, begin_, off);
    const bool nul = text_[off] == '\0';
    const bool utf16 = text_.substr(0, 2) == "\xFF\xFE" || text_.substr(0, 2) == "\xFE\xFF" ||
                       (text_.size() >= 2 && (text_[0] == '\0' || text_[1] == '\0'));
    std::string hint = utf16 ? "the file looks like UTF-16 text; save it as UTF-8"
                       : nul ? "probably a binary file, not a JSON text file"
                             : "save the file as UTF-8 (it may be in Latin-1 or Windows-1252)";
    diags_.add("E004", SourceLoc{file_, p.line, p.column, ""},
               std::string(nul ? "NUL byte" : "invalid UTF-8") + " at byte offset " +
                   std::to_string(off) + " (" + describe_pos(p) + ")",
               std::move(hint));
    return false;
  }

  // What is at off, for "found ..." in a message.
  std::string describe(size_t off) const {
    if (off >= text_.size()) return "the end of the file";
    const auto c = static_cast<unsigned char>(text_[off]);
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_') {
      size_t end = off;
      while (end < text_.size() && end - off < 24 && is_word_char(text_[end])) ++end;
      return "'" + std::string(text_.substr(off, end - off)) + "'";
    }
    if (c < 0x20 || c == 0x7F) return "a control character (U+" + hex4(c) + ")";
    size_t len = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
    return "'" + std::string(text_.substr(off, len)) + "'";
  }

  std::string escape_message(size_t off) const {
    const auto c = static_cast<unsigned char>(text_[off]);
    if (c > 0x20 && c < 0x7F) return std::string("invalid escape '\\") + char(c) + "' in a string";
    return "invalid escape: '\\' followed by " + describe(off);
  }

  std::string word_at(size_t off) const {
    size_t end = off;
    while (end < text_.size() && is_word_char(text_[end])) ++end;
    return std::string(text_.substr(off, end - off));
  }

  // The hint for a value position holding something that starts no value.
  std::string value_hint(size_t off) const {
    if (off >= text_.size()) return "";
    const char c = text_[off];
    if (c == '\'') return "JSON strings use double quotes";
    if (c == '/') return "JSON has no comments";
    if (c == '+') return "JSON numbers have no leading '+'";
    if (c == '.') return "write 0.5, not .5";
    if (c == '}' || c == ']') return "a value is missing here";
    const std::string w = word_at(off);
    if (w.empty()) return "";
    if (w == "NaN" || w == "Infinity" || w == "inf" || w == "nan") {
      return "JSON has no NaN or Infinity";
    }
    if (w == "True" || w == "False" || w == "Null" || w == "None" || w == "TRUE" || w == "FALSE" ||
        w == "NULL") {
      return "JSON writes true, false and null in lower case";
    }
    return "text needs double quotes: \"" + w + "\"";
  }

  std::string key_text(uint32_t node) const {
    return index_->keys_.substr(index_->nodes_[node].key_begin, index_->nodes_[node].key_size);
  }

  // The JSON pointer of the innermost open container, and, with at_value, of the member or
  // element being parsed in it.
  std::string pointer(bool at_value) const {
    std::string p;
    for (size_t i = 1; i < frames_.size(); ++i) {
      p += '/';
      p += frames_[i - 1].is_object ? json_pointer_escape(key_text(frames_[i].node))
                                    : std::to_string(frames_[i].index);
    }
    if (at_value && !frames_.empty() && kids_.size() > frames_.back().child_base) {
      p += '/';
      p += frames_.back().is_object ? json_pointer_escape(key_text(kids_.back()))
                                    : std::to_string(kids_.size() - 1 - frames_.back().child_base);
    }
    return p;
  }

  std::nullopt_t fail(std::string_view code, JsonPos p, std::string message, std::string hint,
                      std::string ptr) {
    // Duplicates found so far precede the point where parsing stopped.
    flush_duplicates();
    diags_.add(code, SourceLoc{file_, p.line, p.column, std::move(ptr)}, std::move(message),
               std::move(hint));
    return std::nullopt;
  }
  bool syntax_error(JsonPos p, std::string message, std::string hint, bool at_value) {
    fail("E001", p, std::move(message), std::move(hint), pointer(at_value));
    return false;
  }
  bool syntax_error(size_t off, std::string message, std::string hint, bool at_value) {
    return syntax_error(here(off), std::move(message), std::move(hint), at_value);
  }

  void flush_duplicates() {
    // Inner objects close, and so report, before outer ones: put them back in file order.
    std::stable_sort(duplicates_.begin(), duplicates_.end(), [](const auto& a, const auto& b) {
      return a.pos.line != b.pos.line ? a.pos.line < b.pos.line : a.pos.column < b.pos.column;
    });
    for (auto& d : duplicates_) {
      diags_.add("E001", SourceLoc{file_, d.pos.line, d.pos.column, std::move(d.pointer)},
                 std::move(d.message), std::move(d.hint));
    }
    duplicates_.clear();
  }
  std::nullopt_t fail_with_duplicates() {
    flush_duplicates();
    return std::nullopt;
  }

  // --- values ----------------------------------------------------------------------------

  bool parse() {
    if (!begin_value(Key{})) return false;
    while (!frames_.empty()) {
      if (!step()) return false;
    }
    return true;
  }

  // One member or element of the innermost open container, or its end.
  bool step() {
    Frame& f = frames_.back();
    const bool is_object = f.is_object;
    const bool first_member = f.empty;
    const char close = is_object ? '}' : ']';
    skip_ws();
    if (f.empty) {
      f.empty = false;
      if (pos_ < text_.size() && text_[pos_] == close) return close_container();
    } else {
      if (pos_ < text_.size() && text_[pos_] == close) return close_container();
      if (pos_ >= text_.size() || text_[pos_] != ',') return missing_comma(f);
      const JsonPos comma = here(pos_);
      ++pos_;
      skip_ws();
      if (pos_ < text_.size() && text_[pos_] == close) {
        return syntax_error(
            comma, std::string("trailing comma: JSON allows no ',' before '") + close + "'",
            is_object ? "remove the ',' after the last member"
                      : "remove the ',' after the last element",
            false);
      }
    }
    Key key;
    if (is_object) {
      if (pos_ >= text_.size() || text_[pos_] != '"') {
        std::string hint = value_hint(pos_);
        if (hint.rfind("text needs", 0) == 0) {
          hint = "member names need double quotes: \"" + word_at(pos_) + "\"";
        }
        return syntax_error(pos_,
                            std::string("expected a member name in double quotes") +
                                (first_member ? " or '}'" : "") + ", found " + describe(pos_),
                            std::move(hint), false);
      }
      key.pos = here(pos_);
      key.begin = static_cast<uint32_t>(index_->keys_.size());
      if (!parse_string(index_->keys_, key.pos, false)) return false;
      key.size = static_cast<uint32_t>(index_->keys_.size() - key.begin);
      skip_ws();
      if (pos_ >= text_.size() || text_[pos_] != ':') {
        return syntax_error(pos_, "expected ':' after member name, found " + describe(pos_), "",
                            false);
      }
      ++pos_;
      skip_ws();
    }
    return begin_value(key);
  }

  bool missing_comma(const Frame& f) {
    const bool eof = pos_ >= text_.size();
    std::string hint;
    const std::string what = f.is_object ? "object" : "array";
    const std::string opened = describe_pos(index_->nodes_[f.node].value);
    if (eof) {
      hint = "the " + what + " opened at " + opened + " is never closed";
    } else if (text_[pos_] == '}' || text_[pos_] == ']') {
      hint = "brackets do not match: the " + what + " opened at " + opened + " is not closed";
    } else if (text_[pos_] == '/') {
      hint = "JSON has no comments";
    } else {
      hint = f.is_object ? "a ',' is probably missing between members"
                         : "a ',' is probably missing between elements";
    }
    return syntax_error(pos_,
                        f.is_object
                            ? "expected ',' or '}' after object member, found " + describe(pos_)
                            : "expected ',' or ']' after array element, found " + describe(pos_),
                        std::move(hint), false);
  }

  // Starts the value at pos_: a scalar is parsed whole, a container is opened.
  bool begin_value(const Key& key) {
    if (pos_ >= text_.size()) {
      return syntax_error(pos_, "expected a value, found the end of the file", "", false);
    }
    const JsonPos p = here(pos_);
    const auto id = static_cast<uint32_t>(index_->nodes_.size());
    index_->nodes_.push_back(JsonIndex::Node{p, key.pos, key.begin, key.size});
    if (!frames_.empty()) index_->nodes_.back().parent = frames_.back().node;
    if (!frames_.empty()) kids_.push_back(id);
    const char c = text_[pos_];
    switch (c) {
      case '{':
      case '[': {
        if (frames_.size() >= static_cast<size_t>(std::max(limits_.max_depth, 0))) {
          fail("E005", p,
               "nesting deeper than " + std::to_string(limits_.max_depth) +
                   " levels of arrays and objects",
               "flatten the data, or split it into sub-diagrams", pointer(true));
          return false;
        }
        index_->nodes_.back().kind = c == '{' ? JsonIndex::Kind::Object : JsonIndex::Kind::Array;
        uint32_t index = 0;
        if (!frames_.empty()) {
          index = static_cast<uint32_t>(kids_.size() - 1 - frames_.back().child_base);
        }
        frames_.push_back(Frame{c == '{', true, id, index, values_.size(), kids_.size()});
        ++pos_;
        return true;
      }
      case '"': {
        std::string& strings = index_->strings_;
        const size_t begin = strings.size();
        if (!parse_string(strings, p, true)) return false;
        JsonIndex::Node& node = index_->nodes_[id];
        node.kind = JsonIndex::Kind::String;
        node.first = static_cast<uint32_t>(begin);
        node.count = static_cast<uint32_t>(strings.size() - begin);
        if (tree_) values_.emplace_back(strings.substr(begin));
        return true;
      }
      case 't':
        return literal("true", id, true);
      case 'f':
        return literal("false", id, false);
      case 'n':
        return literal("null", id, std::nullopt);
      default:
        if (c == '-' || is_digit(c)) return parse_number(id);
        return syntax_error(p, "expected a value, found " + describe(pos_), value_hint(pos_), true);
    }
  }

  // true, false (value set) and null (none).
  bool literal(std::string_view word, uint32_t id, std::optional<bool> value) {
    if (text_.substr(pos_, word.size()) != word ||
        (pos_ + word.size() < text_.size() && is_word_char(text_[pos_ + word.size()]))) {
      return syntax_error(pos_, "expected a value, found " + describe(pos_), value_hint(pos_),
                          true);
    }
    pos_ += word.size();
    JsonIndex::Node& node = index_->nodes_[id];
    node.kind = value ? JsonIndex::Kind::Bool : JsonIndex::Kind::Null;
    node.first = value.value_or(false) ? 1 : 0;
    if (tree_) values_.push_back(value ? Json(*value) : Json(nullptr));
    return true;
  }

  void number_value(uint32_t id, JsonIndex::Kind kind, int64_t bits) {
    JsonIndex::Node& node = index_->nodes_[id];
    node.kind = kind;
    node.first = static_cast<uint32_t>(index_->numbers_.size());
    index_->numbers_.push_back(bits);
  }

  bool parse_number(uint32_t id) {
    const size_t start = pos_;
    const size_t n = text_.size();
    const bool negative = text_[pos_] == '-';
    if (negative) ++pos_;
    if (pos_ >= n || !is_digit(text_[pos_])) {
      const bool inf = text_.substr(pos_, 8) == "Infinity";
      return syntax_error(pos_, "expected a digit after '-', found " + describe(pos_),
                          inf ? "JSON has no NaN or Infinity" : "", true);
    }
    if (text_[pos_] == '0' && pos_ + 1 < n && is_digit(text_[pos_ + 1])) {
      return syntax_error(start, "leading zeros are not allowed in numbers",
                          "write 7, not 07 (JSON numbers are decimal)", true);
    }
    const size_t int_begin = pos_;
    while (pos_ < n && is_digit(text_[pos_])) ++pos_;
    const size_t int_end = pos_;
    bool integer = true;
    if (pos_ < n && text_[pos_] == '.') {
      ++pos_;
      if (pos_ >= n || !is_digit(text_[pos_])) {
        return syntax_error(pos_,
                            "expected a digit after the decimal point, found " + describe(pos_),
                            "write 1.0 or 1, not 1.", true);
      }
      while (pos_ < n && is_digit(text_[pos_])) ++pos_;
      integer = false;
    }
    if (pos_ < n && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < n && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (pos_ >= n || !is_digit(text_[pos_])) {
        return syntax_error(pos_, "expected a digit in the exponent, found " + describe(pos_), "",
                            true);
      }
      while (pos_ < n && is_digit(text_[pos_])) ++pos_;
      integer = false;
    }
    if (integer && int_end - int_begin <= 19) {
      // At most 19 digits cannot overflow uint64; larger magnitudes than int64 become doubles.
      uint64_t m = 0;
      for (size_t i = int_begin; i < int_end; ++i) m = m * 10 + unsigned(text_[i] - '0');
      const uint64_t limit = uint64_t(std::numeric_limits<int64_t>::max()) + (negative ? 1 : 0);
      if (m <= limit) {
        // Negate in unsigned arithmetic: -(2^63) has no positive int64 counterpart.
        const int64_t v = negative ? static_cast<int64_t>(~m + 1) : static_cast<int64_t>(m);
        number_value(id, JsonIndex::Kind::Integer, v);
        if (tree_) values_.emplace_back(v);
        return true;
      }
    }
    double d = 0;
    const char* first = text_.data() + start;
    const char* last = text_.data() + pos_;
    // from_chars, unlike strtod, ignores the locale: "1.5" means the same everywhere.
    const auto [ptr, ec] = std::from_chars(first, last, d);
    if (ec == std::errc::result_out_of_range) {
      if (overflows(start)) {
        return syntax_error(start, "number out of range: " + std::string(first, last),
                            "numbers must be within about ±1.8e308", true);
      }
      d = negative ? -0.0 : 0.0;  // too small to represent: as close to zero as it gets
    } else if (ec != std::errc() || ptr != last) {
      return syntax_error(start, "malformed number " + std::string(first, last), "", true);
    }
    number_value(id, JsonIndex::Kind::Real, std::bit_cast<int64_t>(d));
    if (tree_) values_.emplace_back(d);
    return true;
  }

  // Whether the out-of-range number at start is too large (rather than too small): its
  // decimal exponent, counted from the first significant digit, is positive.
  bool overflows(size_t start) const {
    size_t i = start + (text_[start] == '-' ? 1 : 0);
    long magnitude = 0;
    bool seen = false;  // a significant digit
    for (; i < pos_ && is_digit(text_[i]); ++i) {
      seen = seen || text_[i] != '0';
      if (seen) ++magnitude;
    }
    if (i < pos_ && text_[i] == '.') {
      for (++i; i < pos_ && is_digit(text_[i]); ++i) {
        if (seen) break;
        if (text_[i] != '0') seen = true;
        --magnitude;
      }
      while (i < pos_ && is_digit(text_[i])) ++i;
    }
    if (i < pos_ && (text_[i] == 'e' || text_[i] == 'E')) {
      ++i;
      const bool neg = text_[i] == '-';
      if (text_[i] == '-' || text_[i] == '+') ++i;
      long e = 0;
      for (; i < pos_; ++i) e = std::min(e * 10 + (text_[i] - '0'), 100000000l);
      magnitude += neg ? -e : e;
    }
    return magnitude > 0;
  }

  // Parses the string whose opening quote is at pos_, appending its unescaped text to out.
  bool parse_string(std::string& out, JsonPos open, bool at_value) {
    const size_t n = text_.size();
    const size_t begin = out.size();  // out may hold other strings before this one
    ++pos_;
    size_t run = pos_;
    for (;;) {
      while (pos_ < n) {
        const auto c = static_cast<unsigned char>(text_[pos_]);
        if (kStringStop[c]) {
          if (c < 0x80) break;
          non_ascii_ = true;
        }
        ++pos_;
      }
      out.append(text_.data() + run, pos_ - run);
      if (pos_ >= n) {
        return syntax_error(open, "unterminated string: no closing '\"' before the end of the file",
                            "", at_value);
      }
      const char c = text_[pos_];
      if (c == '"') {
        ++pos_;
        return out.size() - begin <= limits_.max_string || string_too_long(open, at_value);
      }
      if (c == '\\') {
        if (!parse_escape(out, open, at_value)) return false;
        run = pos_;
        continue;
      }
      if (c == '\n' || c == '\r') {
        return syntax_error(pos_, "line break in a string (a missing closing '\"'?)",
                            "strings end on the line they start; write a line break as \\n",
                            at_value);
      }
      return syntax_error(pos_, "control character U+" + hex4(unsigned(c)) + " in a string",
                          c == '\t' ? "write a tab as \\t" : "write it as \\u" + hex4(unsigned(c)),
                          at_value);
    }
  }

  bool string_too_long(JsonPos open, bool at_value) {
    fail("E015", open, "a string longer than " + std::to_string(limits_.max_string) + " bytes",
         "no name, expression or doc needs that much; split the text or keep it in another file",
         pointer(at_value));
    return false;
  }

  bool parse_escape(std::string& out, JsonPos open, bool at_value) {
    const size_t esc = pos_;
    ++pos_;
    if (pos_ >= text_.size()) {
      return syntax_error(open, "unterminated string: no closing '\"' before the end of the file",
                          "", at_value);
    }
    const char c = text_[pos_++];
    switch (c) {
      case '"':
        out += '"';
        return true;
      case '\\':
        out += '\\';
        return true;
      case '/':
        out += '/';
        return true;
      case 'b':
        out += '\b';
        return true;
      case 'f':
        out += '\f';
        return true;
      case 'n':
        out += '\n';
        return true;
      case 'r':
        out += '\r';
        return true;
      case 't':
        out += '\t';
        return true;
      case 'u':
        break;
      default:
        pos_ = esc;
        return syntax_error(esc, escape_message(esc + 1),
                            "the escapes are \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX; write a "
                            "backslash as \\\\ (or use '/' in paths)",
                            at_value);
    }
    uint32_t cp = 0;
    if (!hex_digits(&cp)) {
      return syntax_error(esc, "invalid \\u escape: expected four hex digits", "", at_value);
    }
    if (cp >= 0xDC00 && cp <= 0xDFFF) {
      return syntax_error(esc, "invalid \\u escape: lone low surrogate \\u" + hex4(cp),
                          "a low surrogate (\\uDC00-\\uDFFF) must follow a high one", at_value);
    }
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      uint32_t low = 0;
      if (text_.substr(pos_, 2) != "\\u" || (pos_ += 2, !hex_digits(&low)) || low < 0xDC00 ||
          low > 0xDFFF) {
        return syntax_error(esc, "invalid \\u escape: lone high surrogate \\u" + hex4(cp),
                            "a high surrogate (\\uD800-\\uDBFF) must be followed by a low one "
                            "(\\uDC00-\\uDFFF)",
                            at_value);
      }
      cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
    }
    append_utf8(out, cp);
    return true;
  }

  bool hex_digits(uint32_t* cp) {
    if (pos_ + 4 > text_.size()) return false;
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = text_[pos_ + i];
      v <<= 4;
      if (is_digit(c)) {
        v |= uint32_t(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        v |= uint32_t(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        v |= uint32_t(c - 'A' + 10);
      } else {
        return false;
      }
    }
    pos_ += 4;
    *cp = v;
    return true;
  }

  // Ends the innermost container at pos_: moves its elements into one value and files its
  // children in the position index.
  bool close_container() {
    ++pos_;
    const Frame f = frames_.back();
    const size_t count = kids_.size() - f.child_base;
    auto& children = index_->children_;
    auto& by_key = index_->by_key_;
    const auto first = static_cast<uint32_t>(children.size());
    {
      JsonIndex::Node& node = index_->nodes_[f.node];
      node.first = first;
      node.count = static_cast<uint32_t>(count);
    }
    children.insert(children.end(), kids_.begin() + static_cast<ptrdiff_t>(f.child_base),
                    kids_.end());
    kids_.resize(f.child_base);
    by_key.resize(children.size());
    const auto keys = [&](uint32_t ordinal) {
      const JsonIndex::Node& m = index_->nodes_[children[first + ordinal]];
      return std::string_view(index_->keys_).substr(m.key_begin, m.key_size);
    };
    if (f.is_object) {
      // Sorting the member names once serves both the duplicate check (equal names end up
      // side by side) and lookups by pointer (a binary search); ties keep file order so the
      // second of two equal keys is the one reported.
      for (uint32_t i = 0; i < count; ++i) by_key[first + i] = i;
      const auto before = [&](uint32_t a, uint32_t b) {
        const int c = keys(a).compare(keys(b));
        return c != 0 ? c < 0 : a < b;
      };
      if (count <= 16) {
        // Most objects have a handful of members, where insertion sort beats std::sort.
        for (size_t i = first + 1; i < by_key.size(); ++i) {
          const uint32_t o = by_key[i];
          size_t j = i;
          for (; j > first && before(o, by_key[j - 1]); --j) by_key[j] = by_key[j - 1];
          by_key[j] = o;
        }
      } else {
        // A large object (a diagram's view): sort the keys themselves, rather than ordinals
        // that every comparison has to look up.
        std::vector<std::pair<std::string_view, uint32_t>> sorted(count);
        for (uint32_t i = 0; i < count; ++i) sorted[i] = {keys(i), i};
        std::sort(sorted.begin(), sorted.end());
        for (uint32_t i = 0; i < count; ++i) by_key[first + i] = sorted[i].second;
      }
      for (size_t i = first + 1, run = first; i < by_key.size(); ++i) {
        if (keys(by_key[i]) != keys(by_key[run])) {
          run = i;
        } else if (duplicates_.size() < Diagnostics::kMaxItems) {
          report_duplicate(children[first + by_key[run]], children[first + by_key[i]]);
        }
      }
    }
    frames_.pop_back();
    if (!tree_) return true;
    Json value;
    if (f.is_object) {
      value = Json(Json::value_t::object);
      auto& object = value.get_ref<Json::object_t&>();
      object.reserve(count);
      for (uint32_t i = 0; i < count; ++i) {
        // The vector's own emplace_back: ordered_map::emplace would search for the key again,
        // which is quadratic in the member count, and duplicates are already rejected.
        object.Json::object_t::Container::emplace_back(std::string(keys(i)),
                                                       std::move(values_[f.value_base + i]));
      }
    } else {
      value = Json(Json::value_t::array);
      auto& array = value.get_ref<Json::array_t&>();
      array.reserve(count);
      std::move(values_.begin() + static_cast<ptrdiff_t>(f.value_base), values_.end(),
                std::back_inserter(array));
    }
    values_.erase(values_.begin() + static_cast<ptrdiff_t>(f.value_base), values_.end());
    values_.push_back(std::move(value));
    return true;
  }

  void report_duplicate(uint32_t earlier, uint32_t later) {
    const std::string key = Json(key_text(later)).dump();  // quoted and escaped
    // frames_ still holds the object, so pointer(false) is the object's own pointer.
    duplicates_.push_back(Duplicate{index_->nodes_[later].key, "duplicate key " + key,
                                    "the first " + key + " is at " +
                                        describe_pos(index_->nodes_[earlier].key) +
                                        "; an object takes each key once",
                                    pointer(false) + "/" + json_pointer_escape(key_text(later))});
  }

  std::string_view text_;
  const std::string& file_;
  Diagnostics& diags_;
  const JsonLimits& limits_;
  const bool tree_;  // build the nlohmann tree too

  size_t pos_ = 0;
  size_t begin_ = 0;  // after the BOM
  int line_ = 1;
  size_t line_start_ = 0;
  size_t col_at_ = 0;  // here() has counted columns up to this offset
  int col_ = 1;        // the column at col_at_
  // Whether pos_ has passed a non-ASCII byte since col_at_. Only strings can hold one (outside
  // them it is a syntax error), and while there is none, columns are plain byte distances.
  bool non_ascii_ = false;

  JsonDocument doc_;
  std::shared_ptr<JsonIndex> index_ = std::make_shared<JsonIndex>();
  std::vector<Frame> frames_;
  std::vector<Json> values_;    // finished values not yet in their container
  std::vector<uint32_t> kids_;  // their nodes
  std::vector<Duplicate> duplicates_;
};

// --- lookups by pointer -------------------------------------------------------------------

uint32_t JsonIndex::resolve(std::string_view pointer, bool* complete) const {
  *complete = false;
  if (nodes_.empty()) return kNoNode;
  uint32_t cur = 0;
  if (pointer.empty()) {
    *complete = true;
    return cur;
  }
  if (pointer[0] != '/') return cur;
  std::string unescaped;
  size_t begin = 1;
  for (;;) {
    size_t end = pointer.find('/', begin);
    if (end == std::string_view::npos) end = pointer.size();
    std::string_view token = pointer.substr(begin, end - begin);
    if (token.find('~') != std::string_view::npos) {
      unescaped.clear();
      for (size_t i = 0; i < token.size(); ++i) {
        if (token[i] != '~') {
          unescaped += token[i];
        } else if (i + 1 < token.size() && (token[i + 1] == '0' || token[i + 1] == '1')) {
          unescaped += token[++i] == '0' ? '~' : '/';
        } else {
          return cur;  // not a valid pointer token
        }
      }
      token = unescaped;
    }
    const Node& node = nodes_[cur];
    uint32_t next = kNoNode;
    if (node.kind == Kind::Array) {
      const bool canonical = !token.empty() && (token == "0" || token[0] != '0');
      uint32_t index = 0;
      const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), index);
      if (canonical && ec == std::errc() && ptr == token.data() + token.size() &&
          index < node.count) {
        next = children_[node.first + index];
      }
    } else if (node.kind == Kind::Object) {
      next = member(cur, token);
    }
    if (next == kNoNode) return cur;
    cur = next;
    if (end == pointer.size()) {
      *complete = true;
      return cur;
    }
    begin = end + 1;
  }
}

uint32_t JsonIndex::element(uint32_t node, size_t index) const {
  const Node& n = nodes_[node];
  return n.kind == Kind::Array && index < n.count ? children_[n.first + index] : kNone;
}

uint32_t JsonIndex::member(uint32_t node, std::string_view key) const {
  const Node& n = nodes_[node];
  if (n.kind != Kind::Object) return kNone;
  const auto name = [&](uint32_t ordinal) { return this->key(children_[n.first + ordinal]); };
  const auto b = by_key_.begin() + n.first;
  const auto it = std::lower_bound(b, b + n.count, key,
                                   [&](uint32_t o, std::string_view k) { return name(o) < k; });
  return it != b + n.count && name(*it) == key ? children_[n.first + *it] : kNone;
}

std::string JsonIndex::pointer(uint32_t node) const {
  std::vector<uint32_t> path;
  for (uint32_t n = node; nodes_[n].parent != kNone; n = nodes_[n].parent) path.push_back(n);
  std::string p;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const Node& parent = nodes_[nodes_[*it].parent];
    p += '/';
    if (parent.kind == Kind::Object) {
      p += json_pointer_escape(key(*it));
    } else {
      // Pre-order numbering: an array's elements have increasing node numbers.
      const auto b = children_.begin() + parent.first;
      p += std::to_string(std::lower_bound(b, b + parent.count, *it) - b);
    }
  }
  return p;
}

SourceLoc JsonIndex::loc(uint32_t node, bool key) const {
  const Node& n = nodes_[node];
  const JsonPos p = key && n.key.line > 0 ? n.key : n.value;
  return SourceLoc{file_, p.line, p.column, pointer(node)};
}

JsonPos JsonDocument::position(std::string_view pointer) const {
  if (!index_) return JsonPos{};
  bool complete = false;
  const uint32_t n = index_->resolve(pointer, &complete);
  return n == kNoNode ? JsonPos{} : index_->nodes_[n].value;
}

JsonPos JsonDocument::key_position(std::string_view pointer) const {
  if (!index_) return JsonPos{};
  bool complete = false;
  const uint32_t n = index_->resolve(pointer, &complete);
  if (n == kNoNode) return JsonPos{};
  const JsonIndex::Node& node = index_->nodes_[n];
  return complete && node.key.line > 0 ? node.key : node.value;
}

SourceLoc JsonDocument::loc(std::string_view pointer) const {
  const JsonPos p = position(pointer);
  return SourceLoc{file, p.line, p.column, std::string(pointer)};
}

SourceLoc JsonDocument::key_loc(std::string_view pointer) const {
  const JsonPos p = key_position(pointer);
  return SourceLoc{file, p.line, p.column, std::string(pointer)};
}

SourceRef JsonDocument::ref(std::string_view pointer) const {
  bool complete = false;
  const uint32_t n = index_ ? index_->resolve(pointer, &complete) : kNoNode;
  if (!complete) throw std::logic_error("no JSON value at " + std::string(pointer));
  return SourceRef(index_, n, false);
}

SourceRef JsonDocument::ref_to(const JsonIndex& index, uint32_t node) {
  return SourceRef(index.shared_from_this(), node, false);
}

JsonNode JsonDocument::node(std::string_view pointer) const {
  bool complete = false;
  const uint32_t n = index_ ? index_->resolve(pointer, &complete) : kNoNode;
  if (!complete) throw std::logic_error("no JSON value at " + std::string(pointer));
  return JsonNode(index_.get(), n);
}

// --- JsonNode -------------------------------------------------------------------------------

JsonNode::value_t JsonNode::type() const {
  switch (kind()) {
    case JsonIndex::Kind::Null:
      return value_t::null;
    case JsonIndex::Kind::Bool:
      return value_t::boolean;
    case JsonIndex::Kind::Integer:
      return value_t::number_integer;
    case JsonIndex::Kind::Real:
      return value_t::number_float;
    case JsonIndex::Kind::String:
      return value_t::string;
    case JsonIndex::Kind::Array:
      return value_t::array;
    case JsonIndex::Kind::Object:
      return value_t::object;
  }
  return value_t::null;
}

std::string_view JsonNode::string() const {
  if (!is_string()) return {};
  return std::string_view(index_->strings_).substr(node().first, node().count);
}

double JsonNode::number() const {
  const int64_t bits = index_->numbers_[node().first];
  if (kind() == JsonIndex::Kind::Integer) return static_cast<double>(bits);
  return kind() == JsonIndex::Kind::Real ? std::bit_cast<double>(bits) : 0.0;
}

JsonNode JsonNode::operator[](size_t i) const {
  if (i >= size()) throw std::logic_error("no JSON element " + std::to_string(i));
  return JsonNode(index_, index_->children_[node().first + i]);
}

std::optional<JsonNode> JsonNode::find(std::string_view key) const {
  const uint32_t n = index_->member(node_, key);
  if (n == JsonIndex::kNone) return std::nullopt;
  return JsonNode(index_, n);
}

SourceRef JsonNode::ref() const {
  return JsonDocument::ref_to(*index_, node_);
}

Json JsonNode::to_json() const {
  switch (kind()) {
    case JsonIndex::Kind::Null:
      return Json(nullptr);
    case JsonIndex::Kind::Bool:
      return Json(boolean());
    case JsonIndex::Kind::Integer:
      return Json(index_->numbers_[node().first]);
    case JsonIndex::Kind::Real:
      return Json(number());
    case JsonIndex::Kind::String:
      return Json(std::string(string()));
    case JsonIndex::Kind::Array: {
      Json array = Json::array();
      for (size_t i = 0; i < size(); ++i) array.push_back((*this)[i].to_json());
      return array;
    }
    case JsonIndex::Kind::Object: {
      Json object = Json::object();
      auto& members = object.get_ref<Json::object_t&>();
      for (size_t i = 0; i < size(); ++i) {
        const JsonNode m = (*this)[i];
        members.Json::object_t::Container::emplace_back(std::string(m.key()), m.to_json());
      }
      return object;
    }
  }
  return Json(nullptr);
}

// --- SourceRef ------------------------------------------------------------------------------

SourceRef SourceRef::fixed(SourceLoc loc) {
  SourceRef r;
  r.fixed_ = std::make_shared<const SourceLoc>(std::move(loc));
  return r;
}

SourceLoc SourceRef::loc() const {
  if (fixed_) return *fixed_;
  return index_ ? index_->loc(node_, key_) : SourceLoc{};
}

SourceRef SourceRef::element(size_t index) const {
  const uint32_t n = index_ ? index_->element(node_, index) : JsonIndex::kNone;
  if (n == JsonIndex::kNone) throw std::logic_error("no JSON element " + std::to_string(index));
  return SourceRef(index_, n, false);
}

SourceRef SourceRef::member(std::string_view key) const {
  const uint32_t n = index_ ? index_->member(node_, key) : JsonIndex::kNone;
  if (n == JsonIndex::kNone) throw std::logic_error("no JSON member " + std::string(key));
  return SourceRef(index_, n, false);
}

SourceRef SourceRef::key() const {
  SourceRef r = *this;
  r.key_ = true;
  return r;
}

// --- entry points ---------------------------------------------------------------------------

std::optional<JsonDocument> parse_json(std::string_view text, const std::string& file,
                                       Diagnostics& diags, const JsonLimits& limits,
                                       JsonTree tree) {
  return JsonParser(text, file, diags, limits, tree).run();
}

std::optional<std::string> read_json_text(const std::string& path, Diagnostics& diags,
                                          const JsonLimits& limits) {
  const SourceLoc where{path, 0, 0, ""};
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) {
    diags.add("E007", where, "cannot read '" + path + "': no such file",
              "check the path; relative paths start from the current directory");
    return std::nullopt;
  }
  if (status.type() == std::filesystem::file_type::directory) {
    diags.add("E007", where, "cannot read '" + path + "': it is a directory",
              "give the path of a .json file");
    return std::nullopt;
  }
  // A regular file's size is known up front, so a huge one is refused before reading it.
  if (status.type() == std::filesystem::file_type::regular) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > limits.max_bytes) {
      diags.add("E006", where,
                "file is " + std::to_string(size) + " bytes; the limit is " +
                    std::to_string(limits.max_bytes) + " bytes",
                "split the file, or check that it is the file you meant");
      return std::nullopt;
    }
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    diags.add("E007", where, "cannot read '" + path + "': " + std::strerror(errno));
    return std::nullopt;
  }
  std::string text;
  char buf[1 << 16];
  bool too_large = false;
  for (;;) {
    const size_t got = std::fread(buf, 1, sizeof buf, f);
    text.append(buf, got);
    if (text.size() > limits.max_bytes) {
      too_large = true;  // not a regular file (a pipe, a device): refuse once past the limit
      break;
    }
    if (got < sizeof buf) break;
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) {
    diags.add("E007", where, "cannot read '" + path + "': read error");
    return std::nullopt;
  }
  if (too_large) {
    diags.add("E006", where,
              "file is larger than the limit of " + std::to_string(limits.max_bytes) + " bytes",
              "split the file, or check that it is the file you meant");
    return std::nullopt;
  }
  return text;
}

std::optional<JsonDocument> read_json_file(const std::string& path, Diagnostics& diags,
                                           const JsonLimits& limits, JsonTree tree) {
  auto text = read_json_text(path, diags, limits);
  if (!text) return std::nullopt;
  return parse_json(*text, path, diags, limits, tree);
}

std::string json_pointer_escape(std::string_view key) {
  std::string out;
  out.reserve(key.size());
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace formica
