// Parsing an expression: a lexer for VPL's C#-like tokens and a recursive-descent parser
// with C# precedence. Recursion is bounded (kMaxNesting), so no input can overflow the stack.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "engine/core/utf8.h"
#include "engine/expr/expr.h"
#include "engine/expr/expr_internal.h"

namespace formica::expr {
namespace detail {

void Reporter::error(std::string_view code, int offset, std::string message, std::string hint) {
  SourceLoc at = loc_;
  // Columns count characters, not bytes, as editors do: skip UTF-8 continuation bytes.
  int chars = 0;
  for (int k = 0; k < offset && k < static_cast<int>(text_.size()); ++k) {
    if ((static_cast<unsigned char>(text_[k]) & 0xC0) != 0x80) ++chars;
  }
  if (at.column > 0) at.column += 1 + chars;
  diags_.add(code, std::move(at), std::move(message), std::move(hint), block_).expr_column =
      1 + chars;
  ++errors_;
}

namespace {

// ---------------------------------------------------------------------------------------
// Lexer

struct Token {
  Tok kind = Tok::End;
  int pos = 0;  // byte offset in the text
  int len = 0;
  uint64_t int_value = 0;  // up to 2^63, which only a unary minus can make valid
  double number = 0;
  std::string text;  // identifier or decoded string literal
};

bool is_ident_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_ident_char(char c) {
  return is_ident_start(c) || is_digit(c);
}
int hex_value(char c) {
  if (is_digit(c)) return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

class Lexer {
 public:
  Lexer(std::string_view text, Reporter& rep) : s_(text), rep_(rep) {}

  /// All tokens, ending with End; false after reporting E050.
  bool run(std::vector<Token>& out) {
    for (;;) {
      while (i_ < s_.size() &&
             (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r' || s_[i_] == '\n')) {
        ++i_;
      }
      Token t;
      t.pos = static_cast<int>(i_);
      if (i_ >= s_.size()) {
        out.push_back(std::move(t));
        return true;
      }
      if (!next(t)) return false;
      t.len = static_cast<int>(i_) - t.pos;
      out.push_back(std::move(t));
    }
  }

 private:
  bool fail(size_t at, std::string message, std::string hint = {}) {
    rep_.error("E050", static_cast<int>(at), std::move(message), std::move(hint));
    return false;
  }
  char peek(size_t k = 0) const { return i_ + k < s_.size() ? s_[i_ + k] : '\0'; }

  bool next(Token& t) {
    char c = s_[i_];
    if (is_digit(c) || (c == '.' && is_digit(peek(1)))) return number(t);
    if (is_ident_start(c)) {
      size_t start = i_;
      while (i_ < s_.size() && is_ident_char(s_[i_])) ++i_;
      t.text = std::string(s_.substr(start, i_ - start));
      // VPL spells the logical operators as words too; C# keywords are case-sensitive.
      static constexpr std::pair<std::string_view, Tok> kKeywords[] = {
          {"true", Tok::True},  {"false", Tok::False}, {"null", Tok::Null},
          {"AND", Tok::AndAnd}, {"OR", Tok::OrOr},     {"NOT", Tok::Not}};
      t.kind = Tok::Ident;
      for (const auto& [word, kind] : kKeywords) {
        if (t.text == word) t.kind = kind;
      }
      return true;
    }
    if (c == '"') return string(t);
    if (c == '@' && peek(1) == '"') return verbatim(t);
    // Two-character operators first, so that `<=` is not `<` then `=`. `=` alone compares,
    // as in VPL.
    struct Punct {
      std::string_view text;
      Tok kind;
    };
    static constexpr Punct kPunct[] = {
        {"||", Tok::OrOr},    {"&&", Tok::AndAnd},  {"==", Tok::Eq},      {"!=", Tok::Ne},
        {"<=", Tok::Le},      {">=", Tok::Ge},      {"(", Tok::LParen},   {")", Tok::RParen},
        {"[", Tok::LBracket}, {"]", Tok::RBracket}, {"{", Tok::LBrace},   {"}", Tok::RBrace},
        {".", Tok::Dot},      {",", Tok::Comma},    {"?", Tok::Question}, {":", Tok::Colon},
        {"|", Tok::Or},       {"^", Tok::Xor},      {"&", Tok::And},      {"=", Tok::Eq},
        {"!", Tok::Not},      {"<", Tok::Lt},       {">", Tok::Gt},       {"+", Tok::Plus},
        {"-", Tok::Minus},    {"*", Tok::Star},     {"/", Tok::Slash},    {"%", Tok::Percent}};
    for (const auto& p : kPunct) {
      if (s_.substr(i_, p.text.size()) == p.text) {
        i_ += p.text.size();
        t.kind = p.kind;
        return true;
      }
    }
    if (c == '\'') {
      return fail(i_, "character literals are not supported", "write a string: \"x\"");
    }
    std::string shown = static_cast<unsigned char>(c) < 0x80 && c >= ' '
                            ? "'" + std::string(1, c) + "'"
                            : "byte 0x" + std::string(1, "0123456789abcdef"[(c >> 4) & 15]) +
                                  std::string(1, "0123456789abcdef"[c & 15]);
    return fail(i_, "unexpected character " + shown);
  }

  bool number(Token& t) {
    size_t start = i_;
    bool is_float = false;
    if (peek() == '0' && (peek(1) == 'x' || peek(1) == 'X')) {
      i_ += 2;
      uint64_t v = 0;
      size_t digits = i_;
      while (hex_value(peek()) >= 0) {
        if (v > (std::numeric_limits<uint64_t>::max() >> 4)) {
          return fail(start, "integer literal is too large");
        }
        v = v * 16 + static_cast<uint64_t>(hex_value(peek()));
        ++i_;
      }
      if (i_ == digits) return fail(start, "malformed hexadecimal literal");
      t.kind = Tok::Int;
      t.int_value = v;
      return int_suffix(start);
    }
    while (is_digit(peek())) ++i_;
    if (peek() == '.' && is_digit(peek(1))) {
      is_float = true;
      ++i_;
      while (is_digit(peek())) ++i_;
    }
    if (peek() == 'e' || peek() == 'E') {
      size_t e = i_;
      ++i_;
      if (peek() == '+' || peek() == '-') ++i_;
      if (!is_digit(peek())) return fail(e, "malformed exponent in number literal");
      while (is_digit(peek())) ++i_;
      is_float = true;
    }
    std::string_view digits = s_.substr(start, i_ - start);
    char suffix = peek();
    // C#'s float, double and decimal suffixes all mean Formica's one number type.
    bool number_suffix = suffix == 'f' || suffix == 'F' || suffix == 'd' || suffix == 'D' ||
                         suffix == 'm' || suffix == 'M';
    if (number_suffix) ++i_;
    if (is_float || number_suffix) {
      if (is_ident_char(peek())) return fail(start, "malformed number literal");
      double d = 0;
      auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), d);
      if (ec == std::errc::result_out_of_range || !std::isfinite(d)) {
        return fail(start, "number literal is out of range");
      }
      if (ec != std::errc() || end != digits.data() + digits.size()) {
        return fail(start, "malformed number literal");
      }
      t.kind = Tok::Number;
      t.number = d;
      return true;
    }
    uint64_t v = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec != std::errc() || end != digits.data() + digits.size() ||
        v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()) + 1) {
      return fail(start, "integer literal is too large",
                  "ints are 64-bit; write a number such as 1e19 for larger values");
    }
    t.kind = Tok::Int;
    t.int_value = v;
    return int_suffix(start);
  }

  // C#'s L, U and UL suffixes: Formica has one int type.
  bool int_suffix(size_t start) {
    if (peek() == 'u' || peek() == 'U') ++i_;
    if (peek() == 'l' || peek() == 'L') ++i_;
    if (is_ident_char(peek()) || peek() == '.') return fail(start, "malformed number literal");
    return true;
  }

  bool string(Token& t) {
    size_t start = i_++;
    t.kind = Tok::String;
    while (i_ < s_.size()) {
      char c = s_[i_];
      if (c == '"') {
        ++i_;
        return true;
      }
      if (c == '\n') return fail(start, "newline in string literal", "write \\n");
      if (c != '\\') {
        t.text += c;
        ++i_;
        continue;
      }
      size_t esc = i_;
      char e = peek(1);
      i_ += 2;
      switch (e) {
        case '\'':
          t.text += '\'';
          break;
        case '"':
          t.text += '"';
          break;
        case '\\':
          t.text += '\\';
          break;
        case '0':
          t.text += '\0';
          break;
        case 'a':
          t.text += '\a';
          break;
        case 'b':
          t.text += '\b';
          break;
        case 'f':
          t.text += '\f';
          break;
        case 'n':
          t.text += '\n';
          break;
        case 'r':
          t.text += '\r';
          break;
        case 't':
          t.text += '\t';
          break;
        case 'v':
          t.text += '\v';
          break;
        case 'u':
        case 'U':
        case 'x': {
          // \uXXXX and \UXXXXXXXX have fixed lengths; \x takes one to four hex digits.
          int max_digits = e == 'u' ? 4 : e == 'U' ? 8 : 4;
          uint32_t cp = 0;
          int n = 0;
          while (n < max_digits && hex_value(peek()) >= 0) {
            cp = cp * 16 + static_cast<uint32_t>(hex_value(peek()));
            ++i_;
            ++n;
          }
          if (n == 0 || (e != 'x' && n != max_digits)) {
            return fail(esc, "malformed \\" + std::string(1, e) + " escape");
          }
          if (cp >= 0xD800 && cp <= 0xDBFF && peek() == '\\' && peek(1) == 'u') {
            // A UTF-16 surrogate pair, as C# writes characters beyond the BMP.
            uint32_t low = 0;
            int m = 0;
            while (m < 4 && hex_value(peek(2 + m)) >= 0) {
              low = low * 16 + static_cast<uint32_t>(hex_value(peek(2 + m)));
              ++m;
            }
            if (m == 4 && low >= 0xDC00 && low <= 0xDFFF) {
              i_ += 6;
              cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
            }
          }
          if ((cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF) {
            return fail(esc, "escape is not a valid Unicode character");
          }
          append_utf8(t.text, cp);
          break;
        }
        default:
          if (esc + 1 >= s_.size()) return fail(start, "unterminated string literal");
          return fail(esc, "unknown escape sequence \\" + std::string(1, e),
                      "use \\\\ for a backslash, or a verbatim string @\"...\"");
      }
    }
    return fail(start, "unterminated string literal");
  }

  bool verbatim(Token& t) {
    size_t start = i_;
    i_ += 2;
    t.kind = Tok::String;
    while (i_ < s_.size()) {
      if (s_[i_] == '"') {
        if (peek(1) == '"') {  // "" is one quote inside @"..."
          t.text += '"';
          i_ += 2;
          continue;
        }
        ++i_;
        return true;
      }
      t.text += s_[i_++];
    }
    return fail(start, "unterminated verbatim string literal");
  }

  std::string_view s_;
  Reporter& rep_;
  size_t i_ = 0;
};

// ---------------------------------------------------------------------------------------
// Parser

class Parser {
 public:
  Parser(std::string_view text, std::vector<Token> tokens, Reporter& rep)
      : text_(text), toks_(std::move(tokens)), rep_(rep) {}

  /// The root node, or -1 after reporting E050/E056.
  int parse() {
    if (peek().kind == Tok::End) return fail(0, "empty expression");
    int root = expression();
    if (root < 0) return -1;
    if (peek().kind != Tok::End) {
      return fail(peek().pos, "unexpected " + spell(peek()) + " after the expression",
                  peek().kind == Tok::Ident ? "is an operator missing?" : "");
    }
    return root;
  }

  std::vector<Node> nodes;

 private:
  struct NestingGuard {
    explicit NestingGuard(int& n) : n_(n) { ++n_; }
    ~NestingGuard() { --n_; }
    int& n_;
  };

  const Token& peek(size_t k = 0) const { return toks_[std::min(p_ + k, toks_.size() - 1)]; }
  const Token& take() { return toks_[std::min(p_++, toks_.size() - 1)]; }

  int fail(int pos, std::string message, std::string hint = {}) {
    if (!failed_) rep_.error("E050", pos, std::move(message), std::move(hint));
    failed_ = true;
    return -1;
  }
  int too_deep(int pos) {
    if (!failed_) {
      rep_.error("E056", pos,
                 "expression nests deeper than " + std::to_string(kMaxNesting) + " levels",
                 "split it over several blocks");
    }
    failed_ = true;
    return -1;
  }

  std::string spell(const Token& t) const {
    if (t.kind == Tok::End) return "end of expression";
    return "'" + std::string(text_.substr(t.pos, t.len)) + "'";
  }

  int add(Node n) {
    for (int child : {n.a, n.b, n.c}) {
      if (child >= 0) n.depth = std::max(n.depth, nodes[child].depth + 1);
    }
    for (int child : n.args) n.depth = std::max(n.depth, nodes[child].depth + 1);
    if (n.depth > kMaxTreeDepth) {
      if (!failed_) {
        rep_.error(
            "E056", n.pos,
            "expression is longer than " + std::to_string(kMaxTreeDepth) + " operations in a chain",
            "split it over several blocks");
      }
      failed_ = true;
      return -1;
    }
    nodes.push_back(std::move(n));
    return static_cast<int>(nodes.size()) - 1;
  }

  bool expect(Tok kind, const char* what) {
    if (peek().kind == kind) {
      take();
      return true;
    }
    fail(peek().pos, std::string("expected ") + what + ", found " + spell(peek()));
    return false;
  }

  int expression() {
    NestingGuard guard(nesting_);
    if (nesting_ > kMaxNesting) return too_deep(peek().pos);
    int cond = binary(1);
    if (cond < 0 || peek().kind != Tok::Question) return cond;
    const Token& q = take();
    Node n;
    n.kind = NodeKind::Ternary;
    n.start = nodes[cond].start;
    n.pos = q.pos;
    n.len = q.len;
    n.a = cond;
    n.b = expression();
    if (n.b < 0 || !expect(Tok::Colon, "':' of the conditional ?:")) return -1;
    n.c = expression();
    if (n.c < 0) return -1;
    return add(std::move(n));
  }

  static int precedence(Tok t) {
    switch (t) {
      case Tok::OrOr:
        return 1;
      case Tok::AndAnd:
        return 2;
      case Tok::Or:
        return 3;
      case Tok::Xor:
        return 4;
      case Tok::And:
        return 5;
      case Tok::Eq:
      case Tok::Ne:
        return 6;
      case Tok::Lt:
      case Tok::Le:
      case Tok::Gt:
      case Tok::Ge:
        return 7;
      case Tok::Plus:
      case Tok::Minus:
        return 8;
      case Tok::Star:
      case Tok::Slash:
      case Tok::Percent:
        return 9;
      default:
        return 0;
    }
  }

  // Precedence climbing: left-associative chains loop instead of recursing, so recursion
  // depth grows only with nesting.
  int binary(int min_prec) {
    int lhs = unary();
    while (lhs >= 0) {
      int prec = precedence(peek().kind);
      if (prec == 0 || prec < min_prec) break;
      const Token& op = take();
      Node n;
      n.kind = NodeKind::Binary;
      n.op = op.kind;
      n.pos = op.pos;
      n.len = op.len;
      n.start = nodes[lhs].start;
      n.a = lhs;
      n.b = binary(prec + 1);
      if (n.b < 0) return -1;
      lhs = add(std::move(n));
    }
    return lhs;
  }

  static bool starts_operand(Tok t) {
    return t == Tok::Ident || t == Tok::Int || t == Tok::Number || t == Tok::String ||
           t == Tok::True || t == Tok::False || t == Tok::LParen || t == Tok::LBrace ||
           t == Tok::LBracket || t == Tok::Not;
  }

  // `(int)x`: C# type keywords always cast; `number`, not a C# keyword, only when an
  // operand follows, so that `(number) - 1` still subtracts from a field named number.
  bool cast_ahead(CastTo& to) const {
    if (peek().kind != Tok::LParen || peek(1).kind != Tok::Ident || peek(2).kind != Tok::RParen) {
      return false;
    }
    const std::string& name = peek(1).text;
    if (name == "int" || name == "long") {
      to = CastTo::Int;
    } else if (name == "double" || name == "float" || name == "decimal") {
      to = CastTo::Number;
    } else if (name == "bool") {
      to = CastTo::Bool;
    } else if (name == "number" && starts_operand(peek(3).kind)) {
      to = CastTo::Number;
    } else {
      return false;
    }
    return true;
  }

  int unary() {
    const Token& t = peek();
    CastTo to;
    if (t.kind == Tok::Minus || t.kind == Tok::Plus || t.kind == Tok::Not) {
      NestingGuard guard(nesting_);
      if (nesting_ > kMaxNesting) return too_deep(t.pos);
      take();
      // Fold a negative literal here: -9223372036854775808 is only valid as a whole.
      if (t.kind == Tok::Minus && (peek().kind == Tok::Int || peek().kind == Tok::Number) &&
          !postfix_follows(1)) {
        const Token& lit = take();
        Node n;
        n.start = n.pos = t.pos;
        n.len = lit.pos + lit.len - t.pos;
        if (lit.kind == Tok::Number) {
          n.kind = NodeKind::Number;
          n.number = -lit.number;
        } else {
          n.kind = NodeKind::Int;
          n.int_value = static_cast<int64_t>(0 - lit.int_value);  // wraps only at 2^63
        }
        return add(std::move(n));
      }
      Node n;
      n.kind = NodeKind::Unary;
      n.op = t.kind;
      n.start = n.pos = t.pos;
      n.len = t.len;
      n.a = unary();
      if (n.a < 0) return -1;
      return add(std::move(n));
    }
    if (cast_ahead(to)) {
      NestingGuard guard(nesting_);
      if (nesting_ > kMaxNesting) return too_deep(t.pos);
      Node n;
      n.kind = NodeKind::Cast;
      n.cast = to;
      n.start = n.pos = t.pos;
      n.text = peek(1).text;
      p_ += 3;
      n.len = peek().pos - t.pos;
      n.a = unary();
      if (n.a < 0) return -1;
      return add(std::move(n));
    }
    return postfix();
  }

  // After a literal at peek(k - 1), does member access or indexing bind to it first?
  bool postfix_follows(size_t k) const {
    Tok next = peek(k).kind;
    return next == Tok::Dot || next == Tok::LBracket || next == Tok::LParen;
  }

  int postfix() {
    int n = primary();
    while (n >= 0) {
      const Token& t = peek();
      if (t.kind == Tok::Dot) {
        take();
        const Token& name = peek();
        if (name.kind != Tok::Ident) return fail(name.pos, "expected a member name after '.'");
        take();
        Node m;
        m.kind = NodeKind::Member;
        m.start = nodes[n].start;
        m.pos = name.pos;
        m.len = name.len;
        m.text = name.text;
        m.a = n;
        n = add(std::move(m));
      } else if (t.kind == Tok::LBracket) {
        NestingGuard guard(nesting_);
        take();
        Node m;
        m.kind = NodeKind::Index;
        m.start = nodes[n].start;
        m.pos = t.pos;
        m.len = t.len;
        m.a = n;
        m.b = expression();
        if (m.b < 0 || !expect(Tok::RBracket, "']'")) return -1;
        n = add(std::move(m));
      } else if (t.kind == Tok::LParen) {
        NestingGuard guard(nesting_);
        take();
        Node m;
        m.kind = NodeKind::Call;
        m.start = nodes[n].start;
        m.pos = nodes[n].pos;
        m.len = nodes[n].len;
        m.a = n;
        if (peek().kind != Tok::RParen) {
          for (;;) {
            int arg = expression();
            if (arg < 0) return -1;
            m.args.push_back(arg);
            if (peek().kind != Tok::Comma) break;
            take();
          }
        }
        if (!expect(Tok::RParen, "',' or ')' in the argument list")) return -1;
        n = add(std::move(m));
      } else {
        break;
      }
    }
    return n;
  }

  int primary() {
    const Token& t = peek();
    Node n;
    n.start = n.pos = t.pos;
    n.len = t.len;
    switch (t.kind) {
      case Tok::Int:
        if (t.int_value > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
          return fail(t.pos, "integer literal is too large",
                      "ints are 64-bit; write a number such as 1e19 for larger values");
        }
        n.kind = NodeKind::Int;
        n.int_value = static_cast<int64_t>(t.int_value);
        break;
      case Tok::Number:
        n.kind = NodeKind::Number;
        n.number = t.number;
        break;
      case Tok::String:
        n.kind = NodeKind::String;
        n.text = t.text;
        break;
      case Tok::True:
      case Tok::False:
        n.kind = NodeKind::Bool;
        n.int_value = t.kind == Tok::True;
        break;
      case Tok::Null:
        n.kind = NodeKind::Null;
        break;
      case Tok::Ident:
        if (t.text == "list" && typed_list_ahead() > 0) return typed_list();
        n.kind = NodeKind::Name;
        n.text = t.text;
        break;
      case Tok::LParen: {
        take();
        int inner = expression();
        if (inner < 0 || !expect(Tok::RParen, "')'")) return -1;
        return inner;
      }
      case Tok::LBrace:
        return record();
      case Tok::LBracket:
        return list_literal();
      case Tok::End:
        return fail(t.pos, "expression ends where an operand is expected");
      default:
        return fail(t.pos, "expected an operand, found " + spell(t));
    }
    take();
    return add(std::move(n));
  }

  // `{name: expr, ...}`: a record literal. Field names are identifiers, each once.
  int record() {
    NestingGuard guard(nesting_);
    const Token& open = take();
    if (nesting_ > kMaxNesting) return too_deep(open.pos);
    Node n;
    n.kind = NodeKind::Record;
    n.start = n.pos = open.pos;
    n.len = open.len;
    if (peek().kind == Tok::RBrace) {
      return fail(peek().pos, "a record needs at least one field", "write {name: value, ...}");
    }
    for (;;) {
      const Token& name = peek();
      if (name.kind != Tok::Ident) {
        return fail(name.pos, "expected a field name, found " + spell(name),
                    "records are written {name: value, ...}");
      }
      if (std::find(n.names.begin(), n.names.end(), name.text) != n.names.end()) {
        return fail(name.pos, "field '" + name.text + "' appears twice in the record");
      }
      n.names.push_back(name.text);
      take();
      if (!expect(Tok::Colon, "':' after the field name")) return -1;
      int value = expression();
      if (value < 0) return -1;
      n.args.push_back(value);
      if (peek().kind == Tok::Comma) {
        take();
        if (peek().kind == Tok::RBrace) break;  // a trailing comma, as in C#'s initialisers
        continue;
      }
      if (peek().kind == Tok::RBrace) break;
      return fail(peek().pos, "expected ',' or '}' in the record, found " + spell(peek()));
    }
    take();
    n.len = 1;
    return add(std::move(n));
  }

  // `list<T>(`: the number of tokens from `list` to the `(`, or 0 when what follows `list`
  // is no type (a field named list compared: `list < a`). A type is names, `<>`, `{}`,
  // `:` and `,` only.
  size_t typed_list_ahead() const {
    if (peek(1).kind != Tok::Lt) return 0;
    int depth = 0;
    for (size_t k = 1;; ++k) {
      Tok t = peek(k).kind;
      if (t == Tok::Lt) {
        ++depth;
      } else if (t == Tok::Gt) {
        if (--depth == 0) return peek(k + 1).kind == Tok::LParen ? k + 1 : 0;
      } else if (t != Tok::Ident && t != Tok::LBrace && t != Tok::RBrace && t != Tok::Colon &&
                 t != Tok::Comma) {
        return 0;
      }
    }
  }

  // `list<number>()`, `list<int>(1, 2)`: a list of a given item type, empty or not.
  // Each item is an expression(), which counts the nesting.
  int typed_list() {
    const Token& name = peek();
    size_t open = typed_list_ahead();
    const Token& lt = peek(1);
    const Token& gt = peek(open - 1);
    Node n;
    n.kind = NodeKind::List;
    n.start = n.pos = name.pos;
    n.len = name.len;
    int from = lt.pos + lt.len;
    int depth = 0;  // Type::parse recurses: list<list<...>> is bounded like any nesting
    for (size_t k = 1; k + 1 < open; ++k) {
      Tok t = peek(k).kind;
      depth += t == Tok::Lt || t == Tok::LBrace ? 1 : t == Tok::Gt || t == Tok::RBrace ? -1 : 0;
      if (nesting_ + depth > kMaxNesting) return too_deep(peek(k).pos);
    }
    n.text = std::string(text_.substr(from, gt.pos - from));
    if (!Type::parse(n.text)) {
      return fail(from, "'" + n.text + "' is not a type",
                  "write list<number>(), list<int>(), list<string>(), list<pose>(), ...");
    }
    p_ += open + 1;
    if (!items(n, Tok::RParen, "')'")) return -1;
    return add(std::move(n));
  }

  // `[a, b, c]`: a list whose item type is that of its items.
  int list_literal() {
    const Token& open = take();
    Node n;
    n.kind = NodeKind::List;
    n.start = n.pos = open.pos;
    n.len = open.len;
    if (!items(n, Tok::RBracket, "']'")) return -1;
    return add(std::move(n));
  }

  // Comma-separated expressions up to `close`, a trailing comma allowed, into n.args.
  bool items(Node& n, Tok close, const char* what) {
    while (peek().kind != close) {
      int item = expression();
      if (item < 0) return false;
      n.args.push_back(item);
      if (peek().kind != Tok::Comma) break;
      take();
    }
    return expect(close, (std::string("',' or ") + what + " in the list").c_str());
  }

  std::string_view text_;
  std::vector<Token> toks_;
  Reporter& rep_;
  size_t p_ = 0;
  int nesting_ = 0;
  bool failed_ = false;
};

}  // namespace

int parse_text(std::string_view text, Reporter& rep, std::vector<Node>& nodes) {
  std::vector<Token> tokens;
  if (!Lexer(text, rep).run(tokens)) return -1;
  Parser parser(text, std::move(tokens), rep);
  int root = parser.parse();
  nodes = std::move(parser.nodes);
  return root;
}

}  // namespace detail

}  // namespace formica::expr
