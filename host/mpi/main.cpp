// fsw-mpi: sort-last parallel rendering over MPI. `mpirun -np P fsw-mpi render VOLUME ...` takes
// the options of `fsw render`; each rank reads its slab of the volume along z (with ghost
// layers; raw and NRRD files in place, other files whole, which rank 0 says), renders it on the
// whole volume's slice grid (fsw/brick.hpp), the layers are composited by direct send
// (direct_send.hpp) and rank 0 warps and writes the image. The public API only.
// Exit codes: 0 success, 2 bad input or options, 1 any other failure; every rank exits with
// the same code, and one message (from rank 0) names the rank that failed.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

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
    Volume voxels;         // the brick's stored box
    bool inPlace = true;   // read a box at a time
    std::string whyWhole;  // when not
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
    return v;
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

int render(const cli::RenderArgs& a, const Ranks& r) {
    const auto start = std::chrono::steady_clock::now();
    cli::RenderPlan plan;
    int code = runStep(r, "options", [&] {
        plan = cli::planRender(a, false);
        checkSupported(plan.options);
        if (r.rank == 0) cli::checkOutputPath(a.output);
    });
    if (code) return code;

    Brick brick;
    RankVolume mine;
    code = runStep(r, "reading " + a.volume.describe(),
                   [&] { mine = readRankVolume(a.volume, r, brick); });
    if (code) return code;
    if (r.rank == 0 && !mine.inPlace && !a.quiet)
        std::fprintf(stderr,
                     "fsw-mpi: note: %s is not read in place (compressed or not raw/NRRD): each "
                     "rank read it whole and kept its slab\n",
                     a.volume.describe().c_str());
    const ValueRange range = wholeRange(
        r, mine.voxels.hasRange() ? ValueRange{mine.voxels.rangeMin(), mine.voxels.rangeMax()}
                                  : ValueRange{0, 0});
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
    int code = 0;
    try {
        app.parse(argc, argv);
        code = fsw::mpi::render(args, r);
    } catch (const CLI::ParseError& e) {
        // Every rank parsed the same arguments: rank 0 speaks for all.
        code = r.rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
        if (code != 0) code = 2;
    }
    MPI_Finalize();
    return code;
}
