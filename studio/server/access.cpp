#include "studio/server/access.h"

#include <algorithm>
#include <random>

namespace formica::studio {

std::string random_token() {
  std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 4; ++i) {
    uint64_t bits = (uint64_t(device()) << 32) | device();
    for (int j = 0; j < 8; ++j, bits >>= 4) token += kHex[bits & 15];
  }
  return token;
}

std::string cookie_value(std::string_view cookie_header, std::string_view name) {
  while (!cookie_header.empty()) {
    size_t end = cookie_header.find(';');
    std::string_view part = cookie_header.substr(0, end);
    cookie_header = end == std::string_view::npos ? "" : cookie_header.substr(end + 1);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    size_t eq = part.find('=');
    if (eq != std::string_view::npos && part.substr(0, eq) == name) {
      return std::string(part.substr(eq + 1));
    }
  }
  return "";
}

Access::Access(std::string token, std::vector<std::string> hosts)
    : token_(std::move(token)), hosts_(std::move(hosts)) {}

bool Access::equals_token(std::string_view candidate) const {
  if (candidate.size() != token_.size() || token_.empty()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < token_.size(); ++i) diff |= uint8_t(candidate[i] ^ token_[i]);
  return diff == 0;
}

bool Access::token_ok(std::string_view query, std::string_view header,
                      std::string_view cookie_header) const {
  return equals_token(query) || equals_token(header) ||
         equals_token(cookie_value(cookie_header, kCookie));
}

bool Access::host_ok(std::string_view host) const {
  return std::find(hosts_.begin(), hosts_.end(), host) != hosts_.end();
}

bool Access::origin_ok(std::string_view origin) const {
  if (origin.empty()) return true;
  if (!origin.starts_with("http://")) return false;
  return host_ok(origin.substr(7));
}

}  // namespace formica::studio
