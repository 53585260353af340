// How a public entry point runs the work below it: fsw errors pass through, memory that could
// not be had is bad input (a request that cannot fit), anything else an Error.
#pragma once
#include <exception>
#include <new>
#include <string>

#include "fsw/error.hpp"

namespace fsw {

// Runs fn; `what` names the work in messages ("rendering", "reading the volume").
template <typename Fn>
void guarded(const char* what, Fn&& fn) {
    try {
        fn();
    } catch (const Error&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw InputError(std::string("out of memory while ") + what +
                         " (try a smaller volume, image, step or zoom)");
    } catch (const std::exception& e) {
        throw Error(std::string("internal error while ") + what + ": " + e.what());
    }
}

}  // namespace fsw
