// Text for XML (SVG pictures, JUnit reports): the one escaper they share.
#pragma once

#include <string>
#include <string_view>

namespace formica {

/// `text` as XML character data or an attribute value in double quotes: & < > " escaped,
/// and the control characters XML 1.0 cannot hold (all but tab, newline, return) dropped.
inline std::string xml_escaped(std::string_view text) {
  std::string s;
  s.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&':
        s += "&amp;";
        break;
      case '<':
        s += "&lt;";
        break;
      case '>':
        s += "&gt;";
        break;
      case '"':
        s += "&quot;";
        break;
      default:
        if (static_cast<unsigned char>(ch) >= 0x20 || ch == '\n' || ch == '\t' || ch == '\r') {
          s += ch;
        }
    }
  }
  return s;
}

}  // namespace formica
