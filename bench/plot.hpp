// PNG plots for fsw-bench with python3-matplotlib: the data goes to a temporary CSV, a
// python script (given by the caller, run after the matplotlib/Agg preamble) draws it. When
// python3 or matplotlib is missing, a note on stderr and no PNG (not an error).
#pragma once
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "fsw/error.hpp"

namespace fsw::bench {

inline std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The python3 on PATH first; Debian's python3-matplotlib lives under /usr/bin/python3, which
// a PATH python (pyenv, venv) may hide. Empty when neither imports matplotlib.
inline std::string matplotlibPython() {
    for (const char* candidate : {"python3", "/usr/bin/python3"}) {
        const std::string probe =
            std::string(candidate) + " -c 'import matplotlib' >/dev/null 2>&1";
        if (std::system(probe.c_str()) == 0) return candidate;
    }
    return {};
}

// Writes `csv` to a temporary file and runs `script` as
//   python3 - CSV PNG ARGS...   (sys.argv[1] = CSV path, sys.argv[2] = PNG, then ARGS)
// with `csv`, `sys`, `matplotlib` (Agg) and `plt` imported. Returns false, after a note on
// stderr, when python3-matplotlib is missing; throws Error when the script fails. Pass the
// script as a raw string with a delimiter, R"PY(...)PY": python often holds `)"`.
inline bool plotPng(const std::string& png, const std::string& csv, const std::string& script,
                    const std::vector<std::string>& args = {}) {
    if (png.empty()) return false;
    const std::string python = matplotlibPython();
    if (python.empty()) {
        std::fprintf(stderr, "fsw-bench: python3-matplotlib not available: no plot written (%s)\n",
                     png.c_str());
        return false;
    }
    char csvPath[] = "/tmp/fsw-bench-plot-XXXXXX.csv";
    const int fd = mkstemps(csvPath, 4);
    if (fd < 0) throw Error("cannot create a temporary file for the plot data");
    close(fd);
    {
        std::ofstream f(csvPath);
        f << csv;
    }
    std::string cmd = python + " - " + shellQuote(csvPath) + " " + shellQuote(png);
    for (const std::string& a : args) cmd += " " + shellQuote(a);
    cmd +=
        " <<'FSW_PLOT_EOF'\nimport csv, sys\nimport matplotlib\nmatplotlib.use(\"Agg\")\n"
        "import matplotlib.pyplot as plt\n" +
        script + "\nFSW_PLOT_EOF";
    const int rc = std::system(cmd.c_str());
    std::remove(csvPath);
    if (rc != 0) throw Error("the plot script failed (exit status " + std::to_string(rc) + ")");
    std::fprintf(stderr, "wrote %s\n", png.c_str());
    return true;
}

}  // namespace fsw::bench
