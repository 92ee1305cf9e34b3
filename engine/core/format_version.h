// The format tag every Formica file starts with ("formica-diagram/1"), and what to say when
// a file carries another one: docs/format-versions.md is the policy.
#pragma once

#include <string>
#include <string_view>

namespace formica {

struct FormatProblem {
  std::string message;
  std::string hint;
};

/// Why `found` (the file's "format", as written) is not `expected` ("formica-diagram/1"):
/// a newer version of the same format ("formica-diagram/2" is newer than this Formica), a
/// file of another kind ("a scenario file, not a diagram"), or a tag Formica never wrote.
FormatProblem format_problem(std::string_view found, std::string_view expected);

}  // namespace formica
