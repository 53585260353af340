// The whole public API of fsw in one include.
//
// Threads, for the whole API: distinct renderers may render at the same time from different
// threads; one renderer's calls must not overlap (fsw/renderer.hpp). Volume, VolumeView,
// Image, TransferFunction, RenderOptions and View are values: their const member functions
// may run on several threads at once, a mutating call must not overlap any other call on the
// same object. listOpenCLDevices() and resolveOpenCLDevice() may be called from any thread.
// Errors: everything fsw throws derives from fsw::Error (fsw/error.hpp).
#pragma once
#include "fsw/backend.hpp"
#include "fsw/brick.hpp"
#include "fsw/error.hpp"
#include "fsw/export.hpp"
#include "fsw/factorization.hpp"
#include "fsw/filters.hpp"
#include "fsw/generators.hpp"
#include "fsw/image.hpp"
#include "fsw/math.hpp"
#include "fsw/preintegration.hpp"
#include "fsw/reference_raycaster.hpp"
#include "fsw/render.hpp"
#include "fsw/renderer.hpp"
#include "fsw/transfer_function.hpp"
#include "fsw/version.hpp"
#include "fsw/view.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"
#include "fsw/volume_view.hpp"
