// fsw-bench subcommands register themselves: each bench file defines
//   const BenchRegistration reg("name", addXBench);
// where addXBench adds the CLI11 subcommand "name" and returns the action that runs it.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>

namespace fsw::bench {

using BenchAction = std::function<int()>;
using BenchAdder = BenchAction (*)(CLI::App& app);

// Every registered subcommand, by name.
std::map<std::string, BenchAdder>& benchRegistry();

struct BenchRegistration {
    BenchRegistration(const char* name, BenchAdder add) { benchRegistry()[name] = add; }
};

}  // namespace fsw::bench
