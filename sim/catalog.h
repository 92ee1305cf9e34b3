// The block catalog for programs: every block with its ports and parameters, the named
// record types and the expression functions, as `formica blocks --json` prints it and the
// studio's GET /api/catalog serves it (docs/cli.md, docs/studio-api.md).
//
//   std::cout << sim::blocks_json().dump(2) << "\n";
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "engine/core/types.h"

namespace formica::sim {

/// {"format": "formica-catalog/1", "blocks": [...], "types": [...], "functions": [...]} of
/// the standard library.
nlohmann::ordered_json blocks_json();

/// A type as the catalog and the diagram views write it (Type::short_str): what Type::parse
/// reads, and the named records of the catalog's "types" ("scan", "list<scan>") too.
std::optional<Type> parse_catalog_type(std::string_view text);

}  // namespace formica::sim
