// fsw-bench scale: how time and memory grow with the volume. For n = 128, 256, 512, 1024 (--min
// to --max) and each method, a smooth n^3 uint8 volume is filled in a child process's own
// buffer, a renderer made over a VolumeView of it, and two frames rendered: the first image
// (preprocessing included) and a second view of the same principal axis (the frame alone).
// Each case runs in a fork of its own so that its peak resident set (VmHWM) is its own; the
// rise of the peak over the filled buffer, per voxel, is the renderer's cost over the input
// (B/voxel). A case the library refuses (its memory estimate) is reported with the message; a
// child killed (the OOM killer) as such. CSV on stdout, --json FILE, --plot FILE.png (log-log
// time and memory against voxels, with O(n^3) and O(n^3 log n) lines).
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "commands.hpp"
#include "fsw/error.hpp"
#include "fsw/renderer.hpp"
#include "plot.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {

// The process's peak resident set in bytes (VmHWM), 0 when unknown.
uint64_t peakResident() {
    return uint64_t(peakRssMb() * 1024.0 * 1024.0);
}

struct Case {
    int n = 0;
    std::string method;   // classic, preintegrated, fourier or fourier-shaded
    uint64_t budget = 0;  // RenderOptions::memoryBudget (0: what is available)
};

struct Result {
    Case c;
    std::string status = "ok";  // ok, refused, failed
    std::string message;
    double firstMs = 0, preprocessMs = 0, frameMs = 0;
    uint64_t input = 0, rise = 0, rendererBytes = 0;
};

// The case in this process: returns its figures (status refused on an fsw InputError).
Result runCase(const Case& c, int size) {
    Result r;
    r.c = c;
    const int64_t n = c.n;
    const std::vector<uint8_t> buffer = smoothVolume(n);
    r.input = buffer.size();
    const uint64_t before = peakResident();
    try {
        Timer first;
        const VolumeView view(buffer.data(), ScalarType::UInt8, {n, n, n});
        RenderOptions o;
        o.method = parseMethod(c.method == "fourier-shaded" ? "fourier" : c.method);
        o.shading.enabled = c.method == "fourier-shaded";
        o.memoryBudget = c.budget;
        std::unique_ptr<Renderer> renderer = makeRenderer(view, o);
        View v;
        v.azimuth = 30;
        v.elevation = 20;
        v.width = v.height = size;
        const TransferFunction tf = TransferFunction::preset("grey-ramp");
        RenderStats stats;
        Image img;
        renderer->render(tf, v, img, &stats);
        r.firstMs = first.ms();
        r.preprocessMs = stats.preprocessMs;
        v.azimuth = 35;  // the same principal axis
        Timer frame;
        renderer->render(tf, v, img, &stats);
        r.frameMs = frame.ms();
        r.rendererBytes = renderer->memoryBytes();
    } catch (const InputError& e) {
        r.status = "refused";
        r.message = e.what();
    }
    r.rise = peakResident() - before;
    return r;
}

std::string jsonEscape(const std::string& s) {
    std::string o;
    for (char ch : s) {
        if (ch == '"' || ch == '\\') {
            o += '\\';
            o += ch;
        } else if (static_cast<unsigned char>(ch) < 0x20) {
            o += ' ';  // control characters (tabs, newlines) as spaces
        } else {
            o += ch;
        }
    }
    return o;
}

// One line: status, message (tabs and newlines made spaces), then the figures.
std::string serialize(const Result& r) {
    std::string message = r.message;
    for (char& ch : message)
        if (ch == '\t' || ch == '\n' || ch == '\r') ch = ' ';
    std::ostringstream s;
    s.precision(17);
    s << r.status << '\t' << message << '\t' << r.firstMs << '\t' << r.preprocessMs << '\t'
      << r.frameMs << '\t' << r.input << '\t' << r.rise << '\t' << r.rendererBytes;
    return s.str();
}

Result deserialize(const Case& c, const std::string& line) {
    Result r;
    r.c = c;
    std::istringstream s(line);
    std::string field;
    std::getline(s, r.status, '\t');
    std::getline(s, r.message, '\t');
    s >> r.firstMs >> r.preprocessMs >> r.frameMs >> r.input >> r.rise >> r.rendererBytes;
    return r;
}

// Runs the case in a fork, its result back through a pipe.
Result runForked(const Case& c, int size) {
    int fd[2];
    if (pipe(fd) != 0) throw Error("fsw-bench scale: pipe() failed");
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        throw Error("fsw-bench scale: fork() failed");
    }
    if (pid == 0) {
        close(fd[0]);
        std::string line;
        try {
            line = serialize(runCase(c, size));
        } catch (const std::exception& e) {
            Result f;
            f.status = "failed";
            f.message = e.what();
            line = serialize(f);
        }
        line += '\n';
        ssize_t off = 0;
        while (off < ssize_t(line.size())) {
            const ssize_t w = write(fd[1], line.data() + off, line.size() - std::size_t(off));
            if (w <= 0) break;
            off += w;
        }
        _exit(0);
    }
    close(fd[1]);
    std::string line;
    char buf[4096];
    ssize_t got;
    while ((got = read(fd[0], buf, sizeof buf)) > 0) line.append(buf, std::size_t(got));
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!line.empty() && line.back() == '\n') line.pop_back();
    if (WIFSIGNALED(status) || line.empty()) {
        Result f;
        f.c = c;
        f.status = "failed";
        f.message = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                        : "no result";
        return f;
    }
    return deserialize(c, line);
}

double perVoxel(const Result& r) {
    return double(r.rise) / double(uint64_t(r.c.n) * uint64_t(r.c.n) * uint64_t(r.c.n));
}

std::string csvOf(const std::vector<Result>& results) {
    std::ostringstream s;
    s << "method,n,voxels,status,first_image_ms,preprocess_ms,frame_ms,peak_rise_bytes,"
         "bytes_per_voxel,renderer_bytes,budget_bytes\n";
    for (const Result& r : results) {
        char line[512];
        std::snprintf(line, sizeof line, "%s,%d,%llu,%s,%.1f,%.1f,%.1f,%llu,%.2f,%llu,%llu\n",
                      r.c.method.c_str(), r.c.n,
                      static_cast<unsigned long long>(uint64_t(r.c.n) * r.c.n * r.c.n),
                      r.status.c_str(), r.firstMs, r.preprocessMs, r.frameMs,
                      static_cast<unsigned long long>(r.rise), perVoxel(r),
                      static_cast<unsigned long long>(r.rendererBytes),
                      static_cast<unsigned long long>(r.c.budget));
        s << line;
    }
    return s.str();
}

void writeJson(const std::string& path, const std::vector<Result>& results, int size) {
    std::ofstream out(path);
    if (!out) throw Error("fsw-bench scale: cannot write " + path);
    out << "{\"bench\": \"scale\", \"image\": " << size << ", \"cases\": [\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
        const Result& r = results[i];
        char line[1024];
        std::snprintf(
            line, sizeof line,
            "  {\"method\": \"%s\", \"n\": %d, \"status\": \"%s\", \"message\": \"%s\", "
            "\"first_image_ms\": %.1f, \"preprocess_ms\": %.1f, \"frame_ms\": %.1f, "
            "\"input_bytes\": %llu, \"peak_rise_bytes\": %llu, "
            "\"bytes_per_voxel\": %.3f, \"renderer_bytes\": %llu, \"budget_bytes\": %llu}%s\n",
            r.c.method.c_str(), r.c.n, r.status.c_str(), jsonEscape(r.message).c_str(), r.firstMs,
            r.preprocessMs, r.frameMs, static_cast<unsigned long long>(r.input),
            static_cast<unsigned long long>(r.rise), perVoxel(r),
            static_cast<unsigned long long>(r.rendererBytes),
            static_cast<unsigned long long>(r.c.budget), i + 1 < results.size() ? "," : "");
        out << line;
    }
    out << "]}\n";
}

const char* kPlotScript =
    R"PY(rows = [r for r in csv.DictReader(open(sys.argv[1])) if r['status'] == 'ok']
fig, (at, am) = plt.subplots(1, 2, figsize=(11, 4.2))
methods = sorted(set(r['method'] for r in rows))
import math
for m in methods:
    rs = sorted((r for r in rows if r['method'] == m), key=lambda r: int(r['voxels']))
    v = [int(r['voxels']) for r in rs]
    at.loglog(v, [float(r['first_image_ms']) / 1000 for r in rs], 'o-', label=m + ' first image')
    at.loglog(v, [float(r['frame_ms']) / 1000 for r in rs], 'x--', label=m + ' frame')
    am.loglog(v, [int(r['peak_rise_bytes']) / 2**20 for r in rs], 'o-', label=m)
if rows:
    v0 = min(int(r['voxels']) for r in rows)
    v1 = max(int(r['voxels']) for r in rows)
    t0 = min(float(r['frame_ms']) for r in rows) / 1000
    xs = [v0, v1]
    at.loglog(xs, [t0, t0 * v1 / v0], 'k:', label='O(n^3)')
    at.loglog(xs, [t0, t0 * v1 * math.log(v1) / (v0 * math.log(v0))], 'k-.', label='O(n^3 log n)')
    m0 = min(int(r['peak_rise_bytes']) for r in rows) / 2**20
    am.loglog(xs, [m0, m0 * v1 / v0], 'k:', label='O(n^3)')
at.set_xlabel('voxels'); at.set_ylabel('seconds'); at.set_title('time')
am.set_xlabel('voxels'); am.set_ylabel('peak rise (MiB)'); am.set_title('memory over the input')
at.legend(fontsize=6); am.legend(fontsize=7)
fig.suptitle('fsw-bench scale: smooth uint8 n^3, ' + sys.argv[3] + 'x' + sys.argv[3] + ' image')
fig.tight_layout(); fig.savefig(sys.argv[2], dpi=110)
)PY";

}  // namespace

BenchAction addScaleBench(CLI::App& app) {
    struct Args {
        int min = 128, max = 512;
        std::string methods = "classic,preintegrated,fourier,fourier-shaded";
        int size = 512;
        double budgetGib = 0;
        std::string json, plot;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "scale", "Time and peak memory against volume size (n = 128 .. --max), one fork a case");
    sub->add_option("--min", a->min, "Smallest edge n (doubled up to --max)")
        ->check(CLI::Range(16, 4096))
        ->capture_default_str();
    sub->add_option("--max", a->max, "Largest edge n (128, 256, 512, 1024, ...)")
        ->check(CLI::Range(128, 4096))
        ->capture_default_str();
    sub->add_option("--methods", a->methods,
                    "Comma-separated: classic, preintegrated, fourier, fourier-shaded")
        ->capture_default_str();
    sub->add_option("--size", a->size, "Image width and height")->capture_default_str();
    sub->add_option("--max-memory-gib", a->budgetGib,
                    "RenderOptions::memoryBudget in GiB for every case (0: what is available)")
        ->check(CLI::Range(0.0, 1e6))
        ->capture_default_str();
    sub->add_option("--json", a->json, "Write the results as JSON");
    sub->add_option("--plot", a->plot, "Write a log-log PNG (python3-matplotlib)");
    return [a]() {
        std::vector<std::string> methods;
        std::stringstream list(a->methods);
        for (std::string m; std::getline(list, m, ',');) {
            if (m != "classic" && m != "preintegrated" && m != "fourier" && m != "fourier-shaded")
                throw InputError("--methods: '" + m +
                                 "' (expected classic, preintegrated, fourier or fourier-shaded)");
            methods.push_back(m);
        }
        std::vector<Result> results;
        for (int n = a->min; n <= a->max; n *= 2)
            for (const std::string& m : methods) {
                const uint64_t budget = uint64_t(a->budgetGib * 1024.0 * 1024.0 * 1024.0);
                results.push_back(runForked({n, m, budget}, a->size));
                const Result& r = results.back();
                std::fprintf(stderr,
                             "scale: %s n=%d %s %.0f ms first, %.0f ms frame, %.2f B/voxel %s\n",
                             m.c_str(), n, r.status.c_str(), r.firstMs, r.frameMs, perVoxel(r),
                             r.message.c_str());
            }
        const std::string csv = csvOf(results);
        std::fputs(csv.c_str(), stdout);
        if (!a->json.empty()) writeJson(a->json, results, a->size);
        if (!a->plot.empty()) plotPng(a->plot, csv, kPlotScript, {std::to_string(a->size)});
        for (const Result& r : results)
            if (r.status == "failed") return 1;
        return 0;
    };
}

const BenchRegistration kScaleReg("scale", addScaleBench);

}  // namespace fsw::bench
