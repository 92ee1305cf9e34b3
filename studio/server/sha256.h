// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex: the stamp by which the studio's
// editor knows whether a file changed on disk since it was opened (docs/studio-api.md).
//
//   sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
#pragma once

#include <string>
#include <string_view>

namespace formica::studio {

/// 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

}  // namespace formica::studio
