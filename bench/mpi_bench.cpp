// fsw-bench mpi: strong scaling of fsw-mpi. A smooth n^3 uint8 volume is written as a raw file
// (read in place, each rank its slab), then `mpirun -np P fsw-mpi render ... --report` runs
// for P = 1 .. --max-ranks and each method, --repeat times (the fastest run is kept). Figures
// from the report: the slowest rank's read, brick (preprocessing and frame), compositing and
// total, the bytes the ranks sent, the largest peak resident set of a rank. Ranks beyond the
// machine's cores are oversubscribed and the CSV says so. CSV on stdout, --json FILE, --plot
// FILE.png (time and speedup against P, peak memory per rank against P).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_common.hpp"
#include "commands.hpp"
#include "fsw/error.hpp"
#include "plot.hpp"

namespace fsw::bench {

namespace {

struct Run {
    std::string method;
    int ranks = 1;
    double totalMs = 0, readMs = 0, brickMs = 0, compositeMs = 0;
    uint64_t bytesSent = 0, peakRss = 0, storedVoxels = 0;
};

// fsw-mpi next to this program (build/), unless given.
std::string defaultFswMpi() {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("fsw-mpi") : (self.parent_path() / "fsw-mpi").string();
}

std::string mpirunPrefix(int ranks) {
    std::string cmd = "mpirun";
    if (geteuid() == 0) cmd += " --allow-run-as-root";
    return cmd + " --oversubscribe --mca btl self,vader --mca oob_tcp_if_include lo -np " +
           std::to_string(ranks);
}

Run runOnce(const std::string& fswMpi, const std::string& volume, int64_t n,
            const std::string& method, int ranks, int size, const std::string& dir) {
    const std::string report = dir + "/report.json", image = dir + "/image.png";
    std::filesystem::remove(report);
    const std::string cmd = mpirunPrefix(ranks) + " " + shellQuote(fswMpi) + " render " +
                            shellQuote(volume) + " --dims " + std::to_string(n) + " " +
                            std::to_string(n) + " " + std::to_string(n) +
                            " --type uint8 --method " + method + " --size " + std::to_string(size) +
                            "x" + std::to_string(size) + " -q --report " + shellQuote(report) +
                            " -o " + shellQuote(image) + " 2>&1";
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
        char buf[4096];
        std::size_t got;
        while ((got = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, got);
        if (pclose(p) != 0) throw Error("fsw-bench mpi: `" + cmd + "` failed:\n" + out);
    } else {
        throw Error("fsw-bench mpi: cannot run `" + cmd + "`");
    }
    std::ifstream in(report);
    if (!in) throw Error("fsw-bench mpi: no report from `" + cmd + "`:\n" + out);
    const nlohmann::json j = nlohmann::json::parse(in);
    Run r;
    r.method = method;
    r.ranks = ranks;
    r.totalMs = j.at("total_ms").get<double>();
    for (const nlohmann::json& k : j.at("per_rank")) {
        r.readMs = std::max(r.readMs, k.at("read_ms").get<double>());
        r.brickMs = std::max(r.brickMs, k.at("brick_ms").get<double>());
        r.compositeMs = std::max(r.compositeMs, k.at("composite_ms").get<double>());
        r.bytesSent += k.at("bytes_sent").get<uint64_t>();
        r.peakRss = std::max(r.peakRss, k.at("peak_rss_bytes").get<uint64_t>());
        r.storedVoxels = std::max(r.storedVoxels, k.at("stored_voxels").get<uint64_t>());
    }
    return r;
}

std::string csvOf(const std::vector<Run>& runs, int64_t n, int cores) {
    std::ostringstream s;
    s << "method,n,ranks,cores,oversubscribed,total_ms,read_ms,brick_ms,composite_ms,"
         "speedup_total,speedup_brick,bytes_sent,peak_rss_bytes,stored_voxels\n";
    for (const Run& r : runs) {
        const auto one = std::find_if(runs.begin(), runs.end(), [&](const Run& o) {
            return o.method == r.method && o.ranks == 1;
        });
        char line[512];
        std::snprintf(line, sizeof line,
                      "%s,%lld,%d,%d,%s,%.1f,%.1f,%.1f,%.2f,%.2f,%.2f,%llu,%llu,%llu\n",
                      r.method.c_str(), static_cast<long long>(n), r.ranks, cores,
                      r.ranks > cores ? "yes" : "no", r.totalMs, r.readMs, r.brickMs, r.compositeMs,
                      one != runs.end() ? one->totalMs / r.totalMs : 0.0,
                      one != runs.end() ? one->brickMs / r.brickMs : 0.0,
                      static_cast<unsigned long long>(r.bytesSent),
                      static_cast<unsigned long long>(r.peakRss),
                      static_cast<unsigned long long>(r.storedVoxels));
        s << line;
    }
    return s.str();
}

const char* kPlotScript =
    R"PY(rows = list(csv.DictReader(open(sys.argv[1])))
fig, (at, am) = plt.subplots(1, 2, figsize=(11, 4.2))
for m in sorted(set(r['method'] for r in rows)):
    rs = sorted((r for r in rows if r['method'] == m), key=lambda r: int(r['ranks']))
    p = [int(r['ranks']) for r in rs]
    at.plot(p, [float(r['total_ms']) for r in rs], 'o-', label=m + ' total')
    at.plot(p, [float(r['brick_ms']) for r in rs], 'x--', label=m + ' slowest brick')
    am.plot(p, [int(r['peak_rss_bytes']) / 2**20 for r in rs], 'o-', label=m)
cores = int(rows[0]['cores']) if rows else 0
ticks = sorted(set(int(r['ranks']) for r in rows))
for a in (at, am):
    a.set_xticks(ticks)
    a.axvline(cores + 0.5, color='grey', ls=':', label='oversubscribed beyond')
    a.set_xlabel('ranks')
at.set_ylabel('ms'); at.set_title('time (slowest rank)')
am.set_ylabel('MiB'); am.set_title('peak resident set of the largest rank')
at.legend(fontsize=7); am.legend(fontsize=7)
fig.suptitle('fsw-bench mpi: smooth uint8 ' + sys.argv[3] + '^3, ' + sys.argv[4] + '^2 image')
fig.tight_layout(); fig.savefig(sys.argv[2], dpi=110)
)PY";

}  // namespace

BenchAction addMpiBench(CLI::App& app) {
    struct Args {
        int64_t n = 256;
        int maxRanks = 4, size = 512, repeat = 2;
        std::string methods = "classic,preintegrated";
        std::string fswMpi = defaultFswMpi();
        std::string json, plot;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "mpi", "Strong scaling of fsw-mpi on this machine, P = 1 .. --max-ranks (mpirun)");
    sub->add_option("--n", a->n, "Volume edge (a smooth n^3 uint8 raw file, written here)")
        ->check(CLI::Range(16, 4096))
        ->capture_default_str();
    sub->add_option("--max-ranks", a->maxRanks, "Largest P")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    sub->add_option("--methods", a->methods, "Comma-separated: classic, preintegrated")
        ->capture_default_str();
    sub->add_option("--size", a->size, "Image width and height")->capture_default_str();
    sub->add_option("--repeat", a->repeat, "Runs per case (the fastest is kept)")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    sub->add_option("--fsw-mpi", a->fswMpi, "The fsw-mpi program")->capture_default_str();
    sub->add_option("--json", a->json, "Write the results as JSON");
    sub->add_option("--plot", a->plot, "Write a PNG (python3-matplotlib)");
    return [a]() {
        std::vector<std::string> methods;
        std::stringstream list(a->methods);
        for (std::string m; std::getline(list, m, ',');) {
            if (m != "classic" && m != "preintegrated")
                throw InputError("--methods: '" + m + "' (expected classic or preintegrated)");
            methods.push_back(m);
        }
        const std::filesystem::path dir =
            std::filesystem::temp_directory_path() / ("fsw_bench_mpi_" + std::to_string(getpid()));
        std::filesystem::create_directories(dir);
        const std::string volume = (dir / "smooth.raw").string();
        {
            const std::vector<uint8_t> v = smoothVolume(a->n);
            std::ofstream(volume, std::ios::binary)
                .write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size()));
        }
        const int cores = int(std::thread::hardware_concurrency());
        std::vector<Run> runs;
        try {
            for (const std::string& m : methods)
                for (int p = 1; p <= a->maxRanks; ++p) {
                    Run best;
                    for (int rep = 0; rep < a->repeat; ++rep) {
                        const Run r = runOnce(a->fswMpi, volume, a->n, m, p, a->size, dir.string());
                        if (rep == 0 || r.totalMs < best.totalMs) best = r;
                    }
                    runs.push_back(best);
                    std::fprintf(stderr, "mpi: %s P=%d total %.0f ms, brick %.0f ms, %.0f MiB\n",
                                 m.c_str(), p, best.totalMs, best.brickMs,
                                 double(best.peakRss) / (1 << 20));
                }
        } catch (...) {
            std::filesystem::remove_all(dir);
            throw;
        }
        std::filesystem::remove_all(dir);
        const std::string csv = csvOf(runs, a->n, cores);
        std::fputs(csv.c_str(), stdout);
        if (!a->json.empty()) {
            nlohmann::json j;
            j["bench"] = "mpi";
            j["n"] = a->n;
            j["image"] = a->size;
            j["cores"] = cores;
            j["load_average"] = loadAverage();
            for (const Run& r : runs)
                j["cases"].push_back({{"method", r.method},
                                      {"ranks", r.ranks},
                                      {"oversubscribed", r.ranks > cores},
                                      {"total_ms", r.totalMs},
                                      {"read_ms", r.readMs},
                                      {"brick_ms", r.brickMs},
                                      {"composite_ms", r.compositeMs},
                                      {"bytes_sent", r.bytesSent},
                                      {"peak_rss_bytes", r.peakRss},
                                      {"stored_voxels", r.storedVoxels}});
            std::ofstream(a->json) << j.dump(2) << "\n";
        }
        if (!a->plot.empty())
            plotPng(a->plot, csv, kPlotScript, {std::to_string(a->n), std::to_string(a->size)});
        return 0;
    };
}

const BenchRegistration kMpiReg("mpi", addMpiBench);

}  // namespace fsw::bench
