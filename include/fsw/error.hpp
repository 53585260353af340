// Error types thrown by fsw. InputError marks bad user input (files, options):
// the command-line tool maps it to exit code 2.
#pragma once
#include <stdexcept>
#include <string>

#include "fsw/export.hpp"

namespace fsw {

// Any failure inside fsw.
class FSW_API Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Bad input: a malformed file, an unsupported field value, an absurd size, a bad option.
// The message names the file (or option), the field and what was expected.
class FSW_API InputError : public Error {
  public:
    using Error::Error;
};

}  // namespace fsw
