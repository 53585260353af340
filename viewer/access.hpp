// Who may open the page's WebSocket: the rules of server.hpp as plain functions.
#pragma once
#include <string>
#include <string_view>

namespace fsw::viewer {

struct AccessRules {
    std::string token;
    std::string bind;  // the listening address; a wildcard (0.0.0.0, ::) accepts any Host name
};

// The value of `key` in a request target's query ("/ws?token=abc" -> "abc"); empty if absent.
std::string queryValue(std::string_view target, std::string_view key);
// The path of a request target ("/ws?token=abc" -> "/ws").
std::string_view targetPath(std::string_view target);

// Empty when the upgrade may proceed, else why not (for the 403 body).
std::string refusal(const AccessRules& rules, std::string_view target, std::string_view host,
                    std::string_view origin);

// 32 hex digits from the operating system's random source.
std::string randomToken();
// Compares in time independent of where the strings differ.
bool sameSecret(std::string_view a, std::string_view b);

}  // namespace fsw::viewer
