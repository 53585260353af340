// FSW_API marks what libfsw.so exports: the public classes and functions declared in
// include/fsw/. The library is built with hidden visibility, so everything without it is
// internal (and cmake/fsw.map keeps anything outside namespace fsw local as well).
#pragma once

#if defined(_WIN32)
#define FSW_API
#else
#define FSW_API __attribute__((visibility("default")))
#endif
