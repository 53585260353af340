// The page's files (web/*), embedded in the binary at build time (cmake/embed_web.cmake).
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fsw::viewer {

struct Asset {
    const unsigned char* data;
    std::size_t size;
};

// The embedded file of that name ("index.html", "app.js"), or nullptr.
const Asset* findAsset(std::string_view name);
std::vector<std::string> assetNames();
// "text/html; charset=utf-8" and so on by extension; application/octet-stream otherwise.
const char* mimeType(std::string_view name);

}  // namespace fsw::viewer
