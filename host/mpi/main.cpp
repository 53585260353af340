// fsw-mpi: sort-last parallel rendering over MPI. `mpirun -np P fsw-mpi render VOLUME ...` takes
// the options of `fsw render`; each rank reads its slab of the volume along z (with ghost
// layers; raw and NRRD files in place, other files whole, which rank 0 says), renders it on the
// whole volume's slice grid (fsw/brick.hpp), the layers are composited by direct send
// (direct_send.hpp) and rank 0 warps and writes the image. The public API only.
// Exit codes: 0 success, 2 bad input or options, 1 any other failure; every rank exits with
// the same code, and one message (from rank 0) names the rank that failed.
#include <mpi.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "collective.hpp"
#include "direct_send.hpp"
#include "fsw/fsw.hpp"
#include "render_args.hpp"
#include "volume_options.hpp"

namespace fsw::mpi {

namespace {

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// --threads 0: the machine's cores shared among the ranks on it (MPI_COMM_TYPE_SHARED), so
// that P ranks on one machine do not run P times its cores.
int threadsPerRank(const Ranks& r) {
    MPI_Comm local;
    MPI_Comm_split_type(r.comm, MPI_COMM_TYPE_SHARED, r.rank, MPI_INFO_NULL, &local);
    int onNode = 1;
    MPI_Comm_size(local, &onNode);
    MPI_Comm_free(&local);
    const int cores = int(std::thread::hardware_concurrency());
    return std::max(1, cores / std::max(1, onNode));
}

// The methods and backends bricks render (BrickRenderer's own check, before any file is read).
void checkSupported(const RenderOptions& o) {
    if (o.method == Method::Fourier || o.method == Method::Spatial)
        throw InputError(std::string("--method ") + methodName(o.method) +
                         ": not yet over MPI (its spectrum is the whole volume's; expected "
                         "--method classic or --method preintegrated)");
    if (o.backend != Backend::Cpu)
        throw InputError("--backend: the OpenCL backend is not yet over MPI (expected cpu)");
}

// This rank's voxels: a slab of the file (or of the built-in volume), its range its own.
struct RankVolume {
    Dims dims{0, 0, 0};
    Vec3d spacing{1, 1, 1};
    ScalarType type = ScalarType::UInt8;
    Volume voxels;        // the brick's stored box
    bool inPlace = true;  // read a box at a time
    // The range of its finite samples ({+inf, -inf} when it holds none: all NaN).
    ValueRange finite{std::numeric_limits<double>::infinity(),
                      -std::numeric_limits<double>::infinity()};
};

RankVolume readRankVolume(const cli::VolumeOptions& vo, const Ranks& r, Brick& brick) {
    RankVolume v;
    std::optional<Volume> builtIn;
    std::optional<VolumeFile> file;
    if (vo.builtIn()) {
        builtIn = vo.load();
        v.dims = builtIn->dims();
        v.spacing = builtIn->spacing();
        v.type = builtIn->type();
    } else {
        RawLayout raw;
        const bool isRaw = vo.rawLayout(raw);
        file = VolumeFile::open(vo.path, isRaw ? &raw : nullptr, vo.readOptions());
        v.dims = file->dims();
        v.spacing = vo.spacingOverride().value_or(file->spacing());
        v.type = file->type();
        v.inPlace = file->readsInPlace();
    }
    if (v.dims[2] < r.size)
        throw InputError(vo.describe() + ": " + std::to_string(v.dims[2]) + " slices along z for " +
                         std::to_string(r.size) + " ranks (expected at least one slice a rank)");
    brick = splitIntoSlabs(v.dims, r.size, brickGhostLayers())[std::size_t(r.rank)];
    if (file) {
        v.voxels = file->readBox(brick.stored);
    } else {
        const Box& b = brick.stored;
        const Dims n = b.size();
        v.voxels = Volume(n, v.type, v.spacing);
        const std::size_t elem = scalarSize(v.type);
        for (int64_t z = 0; z < n[2]; ++z)
            for (int64_t y = 0; y < n[1]; ++y)
                std::memcpy(
                    v.voxels.bytes() + std::size_t((z * n[1] + y) * n[0]) * elem,
                    builtIn->bytes() +
                        std::size_t(((b.begin[2] + z) * v.dims[1] + b.begin[1] + y) * v.dims[0] +
                                    b.begin[0]) *
                            elem,
                    std::size_t(n[0]) * elem);
        v.voxels.updateRange();
    }
    v.voxels.setSpacing(v.spacing);
    // The box's range is its finite samples' (readBox); only a float box can hold NaN alone,
    // and only then is it scanned a second time, for the count.
    const Volume& b = v.voxels;
    const bool floats = b.type() == ScalarType::Float32 || b.type() == ScalarType::Float64;
    if (!floats) {
        v.finite = ValueRange{b.rangeMin(), b.rangeMax()};
    } else {
        const VolumeView finite(b.bytes(), b.type(), b.dims(), denseStrides(b.dims()), b.spacing(),
                                std::nullopt, NanPolicy::Transparent);
        if (finite.nanCount() < finite.voxelCount()) v.finite = finite.range();
    }
    return v;
}

// One rank's figures of a frame, for --report.
struct RankFigures {
    double readMs = 0, brickMs = 0, compositeMs = 0, exchangeMs = 0, gatherMs = 0;
    double bytesSent = 0, peakRssBytes = 0, storedVoxels = 0;
};

double peakRssBytes() {
    struct rusage u {};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) * 1024.0;  // kilobytes on Linux
}

std::vector<RankFigures> gatherFigures(const Ranks& r, const RankFigures& mine) {
    constexpr int kFields = sizeof(RankFigures) / sizeof(double);
    std::vector<RankFigures> all(static_cast<std::size_t>(r.size));
    MPI_Gather(&mine, kFields, MPI_DOUBLE, all.data(), kFields, MPI_DOUBLE, 0, r.comm);
    return all;
}

void writeReport(const std::string& path, const std::vector<RankFigures>& all,
                 const std::string& method, const Dims& dims, int interW, int interH,
                 double totalMs, bool inPlace) {
    std::ofstream out(path);
    out << "{\"method\": \"" << method << "\", \"ranks\": " << all.size() << ", \"dims\": ["
        << dims[0] << ", " << dims[1] << ", " << dims[2] << "], \"intermediate\": [" << interW
        << ", " << interH << "], \"read_in_place\": " << (inPlace ? "true" : "false")
        << ", \"total_ms\": " << totalMs << ", \"per_rank\": [";
    for (std::size_t k = 0; k < all.size(); ++k) {
        const RankFigures& f = all[k];
        out << (k ? ", " : "") << "{\"read_ms\": " << f.readMs << ", \"brick_ms\": " << f.brickMs
            << ", \"composite_ms\": " << f.compositeMs << ", \"exchange_ms\": " << f.exchangeMs
            << ", \"gather_ms\": " << f.gatherMs << ", \"bytes_sent\": " << uint64_t(f.bytesSent)
            << ", \"peak_rss_bytes\": " << uint64_t(f.peakRssBytes)
            << ", \"stored_voxels\": " << uint64_t(f.storedVoxels) << "}";
    }
    out << "]}\n";
    if (!out) throw Error("--report " + path + ": cannot write the report");
}

// The transfer function of `fsw render` for the whole range (--iso, --tf, the defaults).
TransferFunction transferFunction(const cli::RenderArgs& a, const ValueRange& range,
                                  std::string& spec) {
    spec = !a.tf.empty() ? a.tf : (a.volume.builtIn() ? "iso-solid" : "grey-ramp");
    if (a.isoOption->count() == 0) return TransferFunction::fromSpec(spec, range.lo, range.hi);
    const double span = range.hi - range.lo;
    const double v = span > 0 ? (a.iso - range.lo) / span : 0.5;
    if (!(v > 0 && v < 1))
        throw InputError("--iso " + std::to_string(a.iso) + ": outside the volume's value range (" +
                         std::to_string(range.lo) + ", " + std::to_string(range.hi) + ")");
    spec = "iso " + std::to_string(a.iso);
    return TransferFunction::isoSolid(v);
}

int render(const cli::RenderArgs& a, const std::string& report, const Ranks& r) {
    const auto start = std::chrono::steady_clock::now();
    cli::RenderPlan plan;
    const int sharedThreads = threadsPerRank(r);  // collective: outside the step
    int code = runStep(r, "options", [&] {
        plan = cli::planRender(a, false);
        if (a.threads == 0) plan.options.threads = sharedThreads;
        checkSupported(plan.options);
        if (r.rank == 0) cli::checkOutputPath(a.output);
        if (r.rank == 0 && !report.empty()) cli::checkOutputPath(report, "--report", "the report");
    });
    if (code) return code;

    Brick brick;
    RankVolume mine;
    code = runStep(r, "reading " + a.volume.describe(),
                   [&] { mine = readRankVolume(a.volume, r, brick); });
    if (code) return code;
    if (r.rank == 0 && !mine.inPlace && !a.quiet)
        std::fprintf(stderr,
                     "fsw-mpi: note: %s is not read in place (compressed, scaled NIfTI, DICOM, "
                     "TIFF or .den): each rank read it whole and kept its slab\n",
                     a.volume.describe().c_str());
    // The union of the slabs' finite ranges; {0, 0} when every sample is NaN (as readVolume).
    ValueRange range = wholeRange(r, mine.finite);
    if (!(range.lo <= range.hi)) range = ValueRange{0, 0};
    const double readMs = msSince(start);

    Image layer;
    TransferFunction tf;
    std::string tfSpec;
    RenderStats stats;
    code = runStep(r, "rendering", [&] {
        tf = transferFunction(a, range, tfSpec);
        const Volume& v = mine.voxels;
        const VolumeView view(v.bytes(), v.type(), v.dims(), denseStrides(v.dims()), v.spacing(),
                              range, NanPolicy::Transparent);
        BrickRenderer renderer(view, brick, plan.options);
        renderer.renderLayer(tf, plan.view, layer, &stats);
        if (int64_t(layer.width()) * layer.height() * 4 > INT_MAX)
            throw InputError("the intermediate image of " + std::to_string(layer.width()) + "x" +
                             std::to_string(layer.height()) +
                             " pixels is too large for one MPI message (expected a smaller "
                             "--size or --magnify)");
    });
    if (code) return code;

    const auto compositeStart = std::chrono::steady_clock::now();
    const std::vector<Brick> bricks = splitIntoSlabs(mine.dims, r.size, brickGhostLayers());
    const std::vector<int> order = compositingOrder(bricks, plan.view, mine.spacing);
    CompositeFigures fig;
    const Image inter = compositeDirectSend(r, layer, order, &fig);
    const double compositeMs = msSince(compositeStart);
    code = runStep(r, "writing " + a.output, [&] {
        if (r.rank != 0) return;
        Image img = warpIntermediate(inter, plan.view, mine.dims, mine.spacing, plan.options);
        if (plan.opaque) img = overBackground(img, plan.background);
        writeImage(a.output, img);
    });
    if (code) return code;
    double slowest = stats.totalMs;
    MPI_Reduce(r.rank == 0 ? MPI_IN_PLACE : &slowest, &slowest, 1, MPI_DOUBLE, MPI_MAX, 0, r.comm);
    if (!report.empty()) {
        RankFigures mineFig;
        mineFig.readMs = readMs;
        mineFig.brickMs = stats.totalMs;
        mineFig.compositeMs = compositeMs;
        mineFig.exchangeMs = fig.exchangeMs;
        mineFig.gatherMs = fig.gatherMs;
        mineFig.bytesSent = double(fig.bytesSent);
        mineFig.peakRssBytes = peakRssBytes();
        mineFig.storedVoxels = double(mine.voxels.voxelCount());
        const std::vector<RankFigures> all = gatherFigures(r, mineFig);
        if (r.rank == 0)
            writeReport(report, all, a.method, mine.dims, layer.width(), layer.height(),
                        msSince(start), mine.inPlace);
    }
    if (r.rank == 0 && !a.quiet)
        std::printf(
            "fsw-mpi: rendered %s (%s, %dx%d, %s) on %d ranks: read %.1f ms, slowest brick "
            "%.1f ms, composite %.1f ms (exchange %.1f, gather %.1f), total %.1f ms -> wrote %s\n",
            a.volume.describe().c_str(), a.method.c_str(), plan.view.width, plan.view.height,
            tfSpec.c_str(), r.size, readMs, slowest, compositeMs, fig.exchangeMs, fig.gatherMs,
            msSince(start), a.output.c_str());
    return 0;
}

}  // namespace

}  // namespace fsw::mpi

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    fsw::mpi::Ranks r;
    MPI_Comm_rank(r.comm, &r.rank);
    MPI_Comm_size(r.comm, &r.size);
    CLI::App app{"fsw-mpi: sort-last parallel shear-warp rendering over MPI (mpirun -np P)"};
    app.require_subcommand(1);
    fsw::cli::RenderArgs args;
    CLI::App* sub = app.add_subcommand(
        "render",
        "Render a volume to an image, each rank a slab of it (the options of fsw render)");
    fsw::cli::addRenderOptions(*sub, args);
    std::string report;
    sub->add_option("--report", report,
                    "Write every rank's figures as JSON (read, brick, composite ms; bytes sent; "
                    "peak resident bytes)");
    int code = 0;
    try {
        app.parse(argc, argv);
        code = fsw::mpi::render(args, report, r);
    } catch (const CLI::ParseError& e) {
        // Every rank parsed the same arguments: rank 0 speaks for all.
        code = r.rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
        if (code != 0) code = 2;
    } catch (const std::exception& e) {
        // Outside the agreed steps (e.g. memory for the compositing buffers): the other ranks
        // may wait in a collective for this one, so the job is aborted, not left hanging.
        std::fprintf(stderr, "fsw-mpi: rank %d of %d: %s\n", r.rank, r.size, e.what());
        std::fflush(stderr);
        if (r.size > 1) MPI_Abort(r.comm, 1);
        code = 1;
    }
    MPI_Finalize();
    return code;
}
