// Runs the fsw command-line tool (FSW_CLI_PATH, a definition of the test build) from a test.
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace fsw::test {

struct CliResult {
    int code;            // the exit status, -1 where the tool did not exit normally
    std::string output;  // stdout + stderr
};

// `env`: "NAME=value ..." assignments for the child only (may be empty).
inline CliResult runCli(const std::string& args, const std::string& env = "") {
    const std::string cmd =
        (env.empty() ? "" : "env " + env + " ") + std::string(FSW_CLI_PATH) + " " + args + " 2>&1";
    CliResult r{-1, ""};
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) r.output += buf;
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace fsw::test
