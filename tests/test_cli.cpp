// The fsw command-line tool: exit codes, error messages, files written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fsw/image.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
    int code;
    std::string output;  // stdout + stderr
};

Result run(const std::string& args) {
    const std::string cmd = std::string(FSW_CLI_PATH) + " " + args + " 2>&1";
    Result r{-1, ""};
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) r.output += buf;
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

fs::path tempDir() {
    const fs::path d = fs::temp_directory_path() / ("fsw-cli-test-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

}  // namespace

TEST(Cli, RendersTheBuiltInVolumeAndSaysWhere) {
    const fs::path out = tempDir() / "ml.png";
    const Result r = run("render -o " + out.string() + " --size 96x64 --shading");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find(out.string()), std::string::npos) << r.output;
    const fsw::Image img = fsw::readImage(out.string());
    EXPECT_EQ(img.width(), 96);
    EXPECT_EQ(img.height(), 64);
    double sum = 0;
    for (float v : img.pixels()) sum += v;
    EXPECT_GT(sum, 96 * 64 * 1.0 + 10)
        << "image is only background";  // alpha 1 everywhere + colour
}

TEST(Cli, HelpExitsZero) {
    EXPECT_EQ(run("--help").code, 0);
    const Result r = run("render --help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.output.find("--azimuth"), std::string::npos);
}

TEST(Cli, BadInputExitsTwoWithAMessageNamingIt) {
    const fs::path dir = tempDir();
    const fs::path out = dir / "never.png";
    struct Case {
        std::string args, mustMention;
    };
    const fs::path bad = dir / "bad.nrrd";
    { std::ofstream(bad) << "garbage, not a nrrd header\n"; }
    const fs::path tf = dir / "tf.json";
    { std::ofstream(tf) << R"({"points": [{"x": 0.5, "rgb": [1, 1, 1], "alpha": 3}]})"; }
    const Case cases[] = {
        {"render /nonexistent/vol.nrrd -o " + out.string(), "/nonexistent/vol.nrrd"},
        {"render " + bad.string() + " -o " + out.string(), "bad.nrrd"},
        {"render --size 0x10 -o " + out.string(), "--size"},
        {"render --method nosuch -o " + out.string(), "nosuch"},
        {"render --tf " + tf.string() + " -o " + out.string(), "alpha"},
        {"render --tf nopreset -o " + out.string(), "nopreset"},
        {"render -o " + (dir / "x.unknownext").string(), "unknownext"},
        {"render --zoom -1 -o " + out.string(), "--zoom"},
        {"render --no-such-option", "no-such-option"},
        {"info " + bad.string(), "bad.nrrd"},
    };
    for (const Case& c : cases) {
        const Result r = run(c.args);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.mustMention), std::string::npos) << c.args << "\n" << r.output;
    }
    EXPECT_FALSE(fs::exists(out)) << "a failed render left an output file";
}

TEST(Cli, InfoPrintsDimsTypeRangeAndHistogram) {
    const std::string nucleon = std::string(FSW_SHARED_DATA_DIR) + "/nucleon-41x41x41-uint8.raw";
    if (!fs::exists(nucleon)) GTEST_SKIP() << "missing " << nucleon;
    const Result r = run("info " + nucleon + " --dims 41 41 41 --type uint8");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("41 x 41 x 41"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("uint8"), std::string::npos);
    EXPECT_NE(r.output.find("histogram"), std::string::npos);
    // A raw file with the wrong dims is refused with the size mismatch.
    const Result bad = run("info " + nucleon + " --dims 40 41 41");
    EXPECT_EQ(bad.code, 2) << bad.output;
}
