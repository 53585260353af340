// The renderers' side of RenderControl (fsw/renderer.hpp): the cancel check and progress.
#pragma once
#include <atomic>

#include "fsw/renderer.hpp"

namespace fsw {

// Whether the control's cancel flag is raised (worker threads poll it to skip the rest of
// their share; the calling thread then throws by checkCancel).
inline bool cancelRequested(const RenderControl* control) {
    return control && control->cancel && control->cancel->load(std::memory_order_relaxed);
}

// Throws Cancelled when the control's cancel flag is raised.
inline void checkCancel(const RenderControl* control) {
    if (cancelRequested(control)) throw Cancelled("render cancelled");
}

// Reports the fraction done (the caller keeps it non-decreasing).
inline void reportProgress(const RenderControl* control, double fraction) {
    if (control && control->progress) control->progress(fraction);
}

}  // namespace fsw
