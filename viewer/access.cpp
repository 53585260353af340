#include "access.hpp"

#include <cstdio>
#include <random>

namespace fsw::viewer {

std::string_view targetPath(std::string_view target) {
    return target.substr(0, target.find('?'));
}

std::string queryValue(std::string_view target, std::string_view key) {
    const std::size_t q = target.find('?');
    if (q == std::string_view::npos) return {};
    std::string_view rest = target.substr(q + 1);
    while (!rest.empty()) {
        const std::size_t amp = rest.find('&');
        const std::string_view pair = rest.substr(0, amp);
        const std::size_t eq = pair.find('=');
        if (eq != std::string_view::npos && pair.substr(0, eq) == key)
            return std::string(pair.substr(eq + 1));
        if (amp == std::string_view::npos) break;
        rest = rest.substr(amp + 1);
    }
    return {};
}

namespace {

// "127.0.0.1:8080" -> "127.0.0.1", "[::1]:80" -> "[::1]".
std::string_view hostName(std::string_view host) {
    if (!host.empty() && host.front() == '[') return host.substr(0, host.find(']') + 1);
    return host.substr(0, host.find(':'));
}

bool wildcard(const std::string& bind) { return bind == "0.0.0.0" || bind == "::" || bind.empty(); }

bool hostAllowed(const AccessRules& rules, std::string_view host) {
    const std::string_view name = hostName(host);
    if (name.empty()) return false;
    if (wildcard(rules.bind)) return true;
    return name == "127.0.0.1" || name == "localhost" || name == "[::1]" || name == rules.bind ||
           (name.size() > 2 && name.substr(1, name.size() - 2) == rules.bind);
}

}  // namespace

bool sameSecret(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    unsigned char diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) diff |= (unsigned char)(a[i] ^ b[i]);
    return diff == 0;
}

std::string refusal(const AccessRules& rules, std::string_view target, std::string_view host,
                    std::string_view origin) {
    if (targetPath(target) != "/ws") return "no such socket";
    if (!sameSecret(queryValue(target, "token"), rules.token)) return "missing or wrong token";
    if (!hostAllowed(rules, host)) return "Host is not a name of this server";
    if (origin != "http://" + std::string(host)) return "Origin is not this page's";
    return {};
}

std::string randomToken() {
    std::random_device device;  // getrandom(2) on Linux
    std::string token;
    for (int i = 0; i < 4; ++i) {
        char part[9];
        std::snprintf(part, sizeof part, "%08x", unsigned(device()));
        token += part;
    }
    return token;
}

}  // namespace fsw::viewer
