// fsw's version: at compile time (the headers included) and at run time (the library loaded).
#pragma once
#include "fsw/export.hpp"

#define FSW_VERSION_MAJOR 2
#define FSW_VERSION_MINOR 1
#define FSW_VERSION_PATCH 0
#define FSW_VERSION_STRING "2.1.0"

namespace fsw {

struct Version {
    int major, minor, patch;
};

// The headers' version.
constexpr Version kHeaderVersion{FSW_VERSION_MAJOR, FSW_VERSION_MINOR, FSW_VERSION_PATCH};

// The loaded library's version, and as "2.0.0". A program built against headers of another
// minor version than the library it runs with can tell by comparing with kHeaderVersion.
FSW_API Version libraryVersion();
FSW_API const char* libraryVersionString();

}  // namespace fsw
