// The renderer tests' view directions: azimuth / elevation pairs, and the View of one.
#pragma once
#include "fsw/view.hpp"

namespace fsw::test {

struct AzEl {
    double az, el;
};

inline View viewOf(const AzEl& ae, int width, int height) {
    View v;
    v.azimuth = ae.az;
    v.elevation = ae.el;
    v.width = width;
    v.height = height;
    return v;
}

}  // namespace fsw::test
