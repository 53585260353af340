// Turns the classic renderer's coded taps on or off for the renderers created in a scope
// (normally they are on for 8-bit stacks of SliceStack::codedTapsMinBytes and more).
#pragma once
#include <cstddef>
#include <cstdint>

#include "render/common/slice_stack.hpp"

namespace fsw::test {

class CodedTaps {
  public:
    explicit CodedTaps(bool on) : saved_(SliceStack::codedTapsMinBytes()) {
        SliceStack::codedTapsMinBytes() = on ? 0 : SIZE_MAX;
    }
    ~CodedTaps() { SliceStack::codedTapsMinBytes() = saved_; }
    CodedTaps(const CodedTaps&) = delete;
    CodedTaps& operator=(const CodedTaps&) = delete;

  private:
    std::size_t saved_;
};

}  // namespace fsw::test
