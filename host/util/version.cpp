// The library's run-time version (fsw/version.hpp).
#include "fsw/version.hpp"

namespace fsw {

Version libraryVersion() {
    return kHeaderVersion;
}

const char* libraryVersionString() {
    return FSW_VERSION_STRING;
}

}  // namespace fsw
