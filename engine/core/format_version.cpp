#include "engine/core/format_version.h"

#include <charconv>

namespace formica {

namespace {

struct Tag {
  std::string_view kind;  // "diagram"
  long version = -1;      // 1; -1 when the tag is not "formica-KIND/N"
};

Tag parse(std::string_view text) {
  constexpr std::string_view kPrefix = "formica-";
  Tag tag;
  const size_t slash = text.find('/');
  if (!text.starts_with(kPrefix) || slash == std::string_view::npos) return tag;
  std::string_view number = text.substr(slash + 1);
  long v = 0;
  auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
  if (ec != std::errc() || end != number.data() + number.size() || v < 1) return tag;
  tag.kind = text.substr(kPrefix.size(), slash - kPrefix.size());
  tag.version = v;
  return tag;
}

}  // namespace

FormatProblem format_problem(std::string_view found, std::string_view expected) {
  const Tag file = parse(found);
  const Tag ours = parse(expected);
  const std::string wanted(expected);
  if (file.version > 0 && file.kind == ours.kind && file.version > ours.version) {
    return {"the file is " + std::string(found) + ", a newer format than this Formica reads (" +
                wanted + ")",
            "upgrade Formica: every later version still reads " + wanted +
                " files (docs/format-versions.md)"};
  }
  if (file.version > 0 && file.kind != ours.kind) {
    return {"this is a " + std::string(file.kind) + " file (" + std::string(found) + "), not a " +
                std::string(ours.kind),
            "expected \"format\": \"" + wanted + "\""};
  }
  return {"unsupported format \"" + std::string(found) + "\"",
          "this version of Formica reads \"" + wanted + "\""};
}

}  // namespace formica
