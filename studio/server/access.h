// Who may talk to the studio server: the holder of the access token, through the server's
// own address. The token is printed at start, as Jupyter does; the Host and Origin checks
// keep out a page on another site that resolves its name to 127.0.0.1 (DNS rebinding) and
// cross-site requests from the user's own browser (docs/studio.md, "Security").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace formica::studio {

/// 32 hex digits from std::random_device.
std::string random_token();

/// The value of `name` in a Cookie header ("a=1; formica_token=T"), or "".
std::string cookie_value(std::string_view cookie_header, std::string_view name);

class Access {
 public:
  /// `hosts`: the authorities a request may name in Host ("127.0.0.1:8765",
  /// "localhost:8765"); an Origin must be "http://" and one of them.
  Access(std::string token, std::vector<std::string> hosts);

  const std::string& token() const { return token_; }
  /// The token, compared in constant time, from ?token=, X-Formica-Token or the cookie.
  bool token_ok(std::string_view query, std::string_view header,
                std::string_view cookie_header) const;
  bool host_ok(std::string_view host) const;
  /// No Origin (a same-origin GET, curl) is fine; any other must be the server's own.
  bool origin_ok(std::string_view origin) const;

  static constexpr const char* kCookie = "formica_token";
  static constexpr const char* kHeader = "X-Formica-Token";

 private:
  bool equals_token(std::string_view candidate) const;
  std::string token_;
  std::vector<std::string> hosts_;
};

}  // namespace formica::studio
