// fsw-bench view-memory: what a renderer over a caller's buffer costs in memory. A smooth
// n^3 uint8 volume (n = 512 by default) is filled in the process's own buffer, a VolumeView
// made over it (no copy), a renderer made and one frame rendered. The rise of the peak
// resident set (VmHWM) from just before the view to after the frame is compared with what
// the renderer says it holds (Renderer::memoryBytes: its own representation, caches, the
// frame's buffers) plus 10% of the input: the view and the frame must not copy the input.
// One method per process (the peak is the process's). Prints JSON; exit 1 when over.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "commands.hpp"
#include "fsw/renderer.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {

// The process's peak resident set in bytes (VmHWM), 0 when unknown.
uint64_t peakResidentBytes() {
    return uint64_t(peakRssMb() * 1024.0 * 1024.0);
}

}  // namespace

BenchAction addViewMemoryBench(CLI::App& app) {
    struct Args {
        int n = 512;
        std::string method = "classic";
        int size = 512;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "view-memory", "Peak memory of a VolumeView and one frame over a caller's n^3 buffer");
    sub->add_option("--n", a->n, "Volume edge (voxels)")->capture_default_str();
    sub->add_option("--method", a->method, "fourier, classic, preintegrated or spatial")
        ->capture_default_str();
    sub->add_option("--size", a->size, "Image width and height")->capture_default_str();
    return [a]() {
        const int64_t n = a->n;
        const std::vector<uint8_t> buffer = smoothVolume(n);
        const uint64_t before = peakResidentBytes();
        Timer t;
        const VolumeView view(buffer.data(), ScalarType::UInt8, {n, n, n});
        RenderOptions o;
        o.method = parseMethod(a->method);
        std::unique_ptr<Renderer> r = makeRenderer(view, o);
        View v;
        v.azimuth = 30;
        v.elevation = 20;
        v.width = v.height = a->size;
        RenderStats stats;
        const Image img = r->render(TransferFunction::preset("grey-ramp"), v, &stats);
        const double ms = t.ms();
        const uint64_t after = peakResidentBytes();
        const uint64_t input = buffer.size();
        const uint64_t held = r->memoryBytes() + img.pixels().size() * sizeof(float);
        const uint64_t rise = after - before;
        const uint64_t bound = held + input / 10;
        std::printf(
            "{\"bench\": \"view-memory\", \"method\": \"%s\", \"n\": %lld, \"input_bytes\": %llu, "
            "\"peak_before\": %llu, \"peak_after\": %llu, \"rise_bytes\": %llu, "
            "\"renderer_bytes\": %llu, \"bound_bytes\": %llu, \"rise_per_input_byte\": %.2f, "
            "\"first_image_ms\": %.0f, \"within\": %s}\n",
            a->method.c_str(), static_cast<long long>(n), static_cast<unsigned long long>(input),
            static_cast<unsigned long long>(before), static_cast<unsigned long long>(after),
            static_cast<unsigned long long>(rise), static_cast<unsigned long long>(held),
            static_cast<unsigned long long>(bound), double(rise) / double(input), ms,
            rise <= bound ? "true" : "false");
        return rise <= bound ? 0 : 1;
    };
}

const BenchRegistration kViewMemoryReg("view-memory", addViewMemoryBench);

}  // namespace fsw::bench
