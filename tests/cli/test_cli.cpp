// The fsw command-line tool: exit codes, error messages, files written.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fsw/backend.hpp"
#include "fsw/image.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"
#include "support/volume_stacks.hpp"

namespace fs = std::filesystem;

namespace {

using Result = fsw::test::CliResult;
using fsw::test::runCli;

fs::path tempDir() {
    return fsw::test::tempDir("fsw-cli-test-");
}

bool littleEndian() {
    const uint16_t one = 1;
    return *reinterpret_cast<const uint8_t*>(&one) == 1;
}

}  // namespace

TEST(Cli, RendersTheBuiltInVolumeAndSaysWhere) {
    const fs::path out = tempDir() / "ml.png";
    const Result r = runCli("render -o " + out.string() + " --size 96x64 --shading");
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

TEST(Cli, BackendAutoSaysWhatItChose) {
    const fs::path out = tempDir() / "auto.png";
    const Result r =
        runCli("render --method classic --backend auto -o " + out.string() + " --size 48x48");
    ASSERT_EQ(r.code, 0) << r.output;
    int gpu = -1;
    const bool opencl = fsw::autoBackend(&gpu) == fsw::Backend::OpenCL;
    EXPECT_NE(
        r.output.find(opencl ? "--backend auto: the OpenCL GPU opencl device " + std::to_string(gpu)
                             : std::string("--backend auto: the CPU (no OpenCL GPU found)")),
        std::string::npos)
        << r.output;
    EXPECT_TRUE(fs::exists(out));
}

TEST(Cli, FourierOptionsRenderAndBadOnesExitTwo) {
    const fs::path out = tempDir() / "fd.exr";
    const std::string common = " --size 64x64 --background none -q -o " + out.string();
    const Result r = runCli(
        "render --method fourier --step 0.5 --zoom 3 --window hann --border 2 "
        "--iso 0.5 --shading" +
        common);
    ASSERT_EQ(r.code, 0) << r.output;
    const fsw::Image a = fsw::readImage(out.string());
    double alpha = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) alpha += a.at(x, y)[3];
    EXPECT_GT(alpha, 64 * 64 * 0.1) << "the iso-surface covers a good part of the image";
    // Double precision is the same image to float rounding (EXR: half floats).
    const Result d = runCli(
        "render --method fourier --step 0.5 --zoom 3 --window hann --border 2 "
        "--iso 0.5 --shading --precision double" +
        common);
    ASSERT_EQ(d.code, 0) << d.output;
    EXPECT_LE(fsw::compareImages(fsw::readImage(out.string()), a).maxError, 2e-3);
    for (const std::string bad : {"--iso 7", "--precision half", "--border -1", "--zoom 100"}) {
        const Result b = runCli("render --method fourier " + bad + common);
        EXPECT_EQ(b.code, 2) << bad << ": " << b.output;
        EXPECT_NE(b.output.find(bad.substr(0, bad.find(' '))), std::string::npos) << b.output;
    }
}

TEST(Cli, SpatialMethodRendersWithTheChosenFilter) {
    const fs::path out = tempDir() / "spatial.exr";
    const std::string common = " --size 48x48 --background none -q --iso 0.5 --shading -o ";
    const Result r = runCli("render --method spatial --filter catmull-rom --step 0.5 --zoom 2" +
                            common + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const fsw::Image a = fsw::readImage(out.string());
    const fs::path fd = tempDir() / "spatial-fd.exr";
    ASSERT_EQ(runCli("render --method fourier --step 0.5 --zoom 2" + common + fd.string()).code, 0);
    const fsw::ImageDiff c = fsw::compareImages(a, fsw::readImage(fd.string()));
    EXPECT_GT(c.rmse, 1e-4) << "a different reconstruction gives a different image";
    EXPECT_LT(c.rmse, 0.1) << "of the same surface";
}

TEST(Cli, HelpExitsZero) {
    EXPECT_EQ(runCli("--help").code, 0);
    const Result r = runCli("render --help");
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
        {"render --magnify -1 -o " + out.string(), "--magnify"},
        {"render --max-memory 12Q -o " + out.string(), "--max-memory"},
        {"render --max-memory -5G -o " + out.string(), "--max-memory"},
        {"render --max-memory 8BB -o " + out.string(), "--max-memory"},
        {"render --max-memory 8iB -o " + out.string(), "--max-memory"},
        // The built-in volume's stacks need more than 1 KiB: refused before allocating.
        {"render --method classic --max-memory 1K -o " + out.string(), "memory budget"},
        {"render --method fourier --max-memory 1K -o " + out.string(), "memory budget"},
        {"render --zoom 0.5 -o " + out.string(), "--zoom"},
        {"render --step 0 -o " + out.string(), "--step"},
        {"render --window foo -o " + out.string(), "--window"},
        {"render --method spatial --filter sinc -o " + out.string(), "sinc"},
        {"render --method classic --filter linear -o " + out.string(), "--filter"},
        {"render --no-such-option", "no-such-option"},
        {"info " + bad.string(), "bad.nrrd"},
        // fsw view refuses before it listens (so these return instead of serving).
        {"view --bind 1.2.3.4.5", "--bind"},
        {"view --bind 127.0.0.1 --port 70000", "--port"},
        {"view --fast fourier", "--fast"},
        {"view --quality nosuch", "--quality"},
        {"view --tf nopreset", "nopreset"},
        {"view /nonexistent/vol.nrrd", "/nonexistent/vol.nrrd"},
        {"view --web-dir /nonexistent/web", "--web-dir"},
    };
    for (const Case& c : cases) {
        const Result r = runCli(c.args);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.mustMention), std::string::npos) << c.args << "\n" << r.output;
    }
    EXPECT_FALSE(fs::exists(out)) << "a failed render left an output file";
}

TEST(Cli, RendersADicomSeriesFolder) {
    const fs::path dir = tempDir() / "dicom-series";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fsw::Volume v =
        fsw::test::quantizedMarschnerLobb(fsw::ScalarType::Int16, 16, {1, 1, 1.5});
    const std::string uid = fsw::test::newUid();
    for (int64_t z = 0; z < 16; ++z)
        fsw::test::writeDicom((dir / ("IM" + std::to_string(z) + ".dcm")).string(),
                              fsw::test::dicomSlice(v, z, {1, 0, 0, 0, 1, 0}, {0, 0, 0}, uid));
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    const fs::path out = tempDir() / "dicom.png";
    const Result r =
        runCli("render " + dir.string() + " --size 48x48 --iso 0 -q -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(fsw::readImage(out.string()).width(), 48);
    const Result i = runCli("info " + dir.string());
    ASSERT_EQ(i.code, 0) << i.output;
    EXPECT_NE(i.output.find("16 x 16 x 16"), std::string::npos) << i.output;
    EXPECT_NE(i.output.find("int16"), std::string::npos) << i.output;
    EXPECT_NE(i.output.find("1.5"), std::string::npos) << i.output;
}

TEST(Cli, InfoAndRenderReadATiffStackFolder) {
    const fs::path dir = tempDir() / "tiff-stack";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fsw::Volume v = fsw::test::quantizedMarschnerLobb(fsw::ScalarType::UInt16, 12);
    for (int64_t z = 0; z < 12; ++z)
        fsw::test::writeTiff((dir / ("slice" + std::to_string(z + 1) + ".tif")).string(),
                             {fsw::test::tiffSlice(v, z)});
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    const Result i = runCli("info " + dir.string());
    ASSERT_EQ(i.code, 0) << i.output;
    EXPECT_NE(i.output.find("12 x 12 x 12"), std::string::npos) << i.output;
    EXPECT_NE(i.output.find("uint16"), std::string::npos) << i.output;
    const fs::path out = tempDir() / "tiff.png";
    const Result r = runCli("render " + dir.string() + " --size 32x32 -q -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    // A folder with neither DICOM nor TIFF files: exit 2 naming the folder.
    const fs::path empty = tempDir() / "empty-folder";
    fs::create_directories(empty);
    const Result e = runCli("info " + empty.string());
    EXPECT_EQ(e.code, 2) << e.output;
    EXPECT_NE(e.output.find(empty.string() + ": a directory holding no DICOM"), std::string::npos)
        << e.output;
}

TEST(CliRealData, InfoPrintsDimsTypeRangeAndHistogram) {
    const std::string nucleon = std::string(FSW_SHARED_DATA_DIR) + "/nucleon-41x41x41-uint8.raw";
    if (!fs::exists(nucleon)) GTEST_SKIP() << "missing " << nucleon;
    const Result r = runCli("info " + nucleon + " --dims 41 41 41 --type uint8");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("41 x 41 x 41"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("uint8"), std::string::npos);
    EXPECT_NE(r.output.find("histogram"), std::string::npos);
    // A raw file with the wrong dims is refused with the size mismatch.
    const Result bad = runCli("info " + nucleon + " --dims 40 41 41");
    EXPECT_EQ(bad.code, 2) << bad.output;
}

// OCL_ICD_VENDORS pointing nowhere makes the ocl-icd loader find no platform at all.
TEST(OpenCLCli, WithoutAnyPlatformDevicesSaysSoAndRenderFailsCleanly) {
    const std::string noPlatform = "OCL_ICD_VENDORS=/nonexistent";
    const Result d = runCli("devices", noPlatform);
    EXPECT_EQ(d.code, 0) << d.output;
    EXPECT_NE(d.output.find("no OpenCL platform found"), std::string::npos) << d.output;

    const fs::path out = tempDir() / "never-opencl.png";
    const Result r = runCli("render --backend opencl --size 16x16 -o " + out.string(), noPlatform);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("no OpenCL platform found"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--backend cpu"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    // Also when the backend comes from the environment.
    const Result e =
        runCli("render --size 16x16 -o " + out.string(), noPlatform + " FSW_BACKEND=opencl");
    EXPECT_EQ(e.code, 2) << e.output;
    // The CPU backend is unaffected.
    const Result c = runCli("render --backend cpu -q --size 16x16 -o " + out.string(), noPlatform);
    EXPECT_EQ(c.code, 0) << c.output;
}

TEST(OpenCLCli, BadBackendOrDeviceExitsTwo) {
    const fs::path out = tempDir() / "never.png";
    const Result b = runCli("render --backend cuda -o " + out.string());
    EXPECT_EQ(b.code, 2) << b.output;
    EXPECT_NE(b.output.find("cuda"), std::string::npos) << b.output;
    const Result e = runCli("render -o " + out.string(), "FSW_BACKEND=cuda");
    EXPECT_EQ(e.code, 2) << e.output;
    EXPECT_NE(e.output.find("FSW_BACKEND"), std::string::npos) << e.output;
    if (fsw::listOpenCLDevices().empty()) return;  // the rest needs a device
    const Result d = runCli("render --backend opencl --device 97 -o " + out.string());
    EXPECT_EQ(d.code, 2) << d.output;
    EXPECT_NE(d.output.find("--device 97"), std::string::npos) << d.output;
    const Result f = runCli("render --backend opencl -o " + out.string(), "FSW_DEVICE=98");
    EXPECT_EQ(f.code, 2) << f.output;
    EXPECT_NE(f.output.find("FSW_DEVICE 98"), std::string::npos) << f.output;
    EXPECT_FALSE(fs::exists(out));
}

TEST(OpenCLCli, ListsDevicesAndRendersOnOpenCL) {
    if (fsw::listOpenCLDevices().empty())
        GTEST_SKIP() << "no OpenCL platform/device in this process (the ICD loader found none)";
    const Result d = runCli("devices");
    ASSERT_EQ(d.code, 0) << d.output;
    EXPECT_NE(d.output.find("[0]"), std::string::npos) << d.output;
    EXPECT_NE(d.output.find(fsw::listOpenCLDevices()[0].name), std::string::npos) << d.output;
    EXPECT_NE(d.output.find("compute units"), std::string::npos) << d.output;
    EXPECT_NE(d.output.find("fp64"), std::string::npos) << d.output;

    const fs::path gpu = tempDir() / "ml-opencl.exr", cpu = tempDir() / "ml-cpu.exr";
    const std::string common = " --size 48x40 --shading --background none -o ";
    const Result g =
        runCli("render --method classic --backend opencl --device 0" + common + gpu.string());
    ASSERT_EQ(g.code, 0) << g.output;
    EXPECT_NE(g.output.find("opencl device 0"), std::string::npos) << g.output;
    const Result c = runCli("render --method classic --backend cpu" + common + cpu.string());
    ASSERT_EQ(c.code, 0) << c.output;
    const fsw::ImageDiff diff =
        fsw::compareImages(fsw::readImage(gpu.string()), fsw::readImage(cpu.string()));
    EXPECT_LE(diff.maxError, 1e-3) << "EXR is half float";
}

// Issue 19: hostile options and files exit 2 with a message naming the flag or file, the
// field and what is accepted.
TEST(Cli, Issue19HostileInputExitsTwoNamingTheOption) {
    const fs::path dir = tempDir();
    const fs::path out = dir / "never.png";
    const fs::path tf = dir / "big.json";
    { std::ofstream(tf) << R"({"points": [{"x": 1e400, "rgb": [1, 1, 1], "alpha": 1}]})"; }
    struct Case {
        std::string args;
        std::vector<std::string> mustMention;
    };
    const std::string o = " -o " + out.string();
    std::vector<Case> cases = {
        {"render --tf /dev/zero" + o, {"/dev/zero", "not a regular file"}},        // row 4
        {"render --threads 100000" + o, {"--threads", "100000", "256"}},           // row 5
        {"render --spacing 1e300 1e300 1e300" + o, {"--spacing", "1e6"}},          // row 7
        {"render --spacing 1e-300 1 1" + o, {"--spacing", "[1e-6, 1e6]"}},         // row 7
        {"render --magnify 1e-300" + o, {"--magnify"}},                            // row 7
        {"render --tf " + tf.string() + o, {"big.json", "points[0].x", "1e400"}},  // row 8
        {"render -o /nonexistent/dir/x.png", {"/nonexistent/dir/x.png", "does not exist"}},
        {"render -o /proc/x.png", {"/proc/x.png", "cannot write"}},  // row 9
        {"render -o " + (dir / (std::string(300, 'n') + ".png")).string(),
         {"cannot write", "File name too long"}},
    };
    for (const char* method : {"classic", "preintegrated", "fourier"})  // row 6
        for (const char* flag : {"--azimuth", "--elevation", "--roll"})
            for (const char* value : {"nan", "inf", "-inf"})
                cases.push_back(
                    {std::string("render --method ") + method + " " + flag + " " + value + o,
                     {flag, "finite"}});
    for (const Case& c : cases) {
        const Result r = runCli(c.args);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        for (const std::string& m : c.mustMention)
            EXPECT_NE(r.output.find(m), std::string::npos) << c.args << "\n" << r.output;
    }
    EXPECT_FALSE(fs::exists(out)) << "a failed render left an output file";
}

// Issue 19 row 11: --size 16384x16384 (the documented maximum) grew to 7 GB; a frame that
// cannot fit the available memory (here ulimit -v: 3 GB of address space) exits 2 before
// allocating, naming --size.
TEST(Cli, Issue19AFrameThatCannotFitExitsTwoNamingTheSize) {
#if defined(FSW_TEST_SANITIZED)
    GTEST_SKIP() << "AddressSanitizer cannot map its shadow memory under ulimit -v";
#endif
    const fs::path out = tempDir() / "never.png";
    for (const char* method : {"classic", "preintegrated", "fourier"}) {
        const std::string cmd = "bash -c 'ulimit -v 3000000; exec " + std::string(FSW_CLI_PATH) +
                                " render --method " + method + " --size 16384x16384 -o " +
                                out.string() + "' 2>&1";
        const auto t0 = std::chrono::steady_clock::now();
        FILE* p = popen(cmd.c_str(), "r");
        ASSERT_NE(p, nullptr);
        std::string output;
        char buf[4096];
        while (std::fgets(buf, sizeof buf, p)) output += buf;
        const int status = pclose(p);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << method << ": " << output;
        EXPECT_NE(output.find("--size"), std::string::npos) << output;
        EXPECT_NE(output.find("16384x16384"), std::string::npos) << output;
        EXPECT_LT(s, 5.0) << method;
        std::printf("[ figures  ] %s: exit %d in %.2f s: %s", method, WEXITSTATUS(status), s,
                    output.c_str());
    }
    EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, FramesComponentsAndNanOnEveryCommandThatReadsAVolume) {
    const fs::path dir = tempDir();
    // A 4D NRRD: three 8^3 float frames, frame f holding f + 1 (frame 1 also a NaN block).
    std::string data;
    for (int f = 0; f < 3; ++f)
        for (int i = 0; i < 512; ++i) {
            float v = float(f + 1) + float(i % 8) * 0.1f;
            if (f == 1 && i < 64) v = std::nanf("");
            data.append(reinterpret_cast<const char*>(&v), 4);
        }
    const fs::path series = dir / "series.nrrd";
    {
        std::ofstream o(series, std::ios::binary);
        o << "NRRD0004\ntype: float\ndimension: 4\nsizes: 8 8 8 3\nendian: "
          << (littleEndian() ? "little" : "big") << "\nencoding: raw\n\n"
          << data;
    }
    const std::string s = series.string();
    // Without --frame: frame 0 and a note saying how many there are.
    Result r = runCli("info " + s);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("has 3 frames; frame 0 was read"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("range:   [1, 1.7]"), std::string::npos) << r.output;
    // --frame 2: no note.
    r = runCli("info " + s + " --frame 2");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("note:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("range:   [3, 3.7]"), std::string::npos) << r.output;
    // Frame 1 holds 64 NaN voxels: a warning with the count, rendered; --nan refuse exits 2.
    r = runCli("info " + s + " --frame 1");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("64 NaN voxels of 512"), std::string::npos) << r.output;
    const fs::path out = dir / "nan.png";
    r = runCli("render " + s + " --frame 1 --size 32x32 -q -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("64 NaN voxels"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out));
    r = runCli("render " + s + " --frame 1 --nan refuse --size 32x32 -o " + out.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("NaN at voxel (0, 0, 0)"), std::string::npos) << r.output;
    // Out of range: exit 2 naming the file, the count and the index; bad --nan values.
    for (const std::string& cmd :
         {"info " + s + " --frame 3", "render " + s + " --frame 3 -o " + out.string(),
          "view " + s + " --frame 3"}) {
        r = runCli(cmd);
        EXPECT_EQ(r.code, 2) << cmd << "\n" << r.output;
        EXPECT_NE(r.output.find("series.nrrd: frame 3 is out of range: the file has 3 frames"),
                  std::string::npos)
            << r.output;
    }
    r = runCli("info " + s + " --component 1");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("component 1"), std::string::npos) << r.output;
    r = runCli("info " + s + " --nan sometimes");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--nan"), std::string::npos) << r.output;
    // Raw files take the new types by --type.
    const fs::path raw = dir / "i32.raw";
    {
        std::ofstream o(raw, std::ios::binary);
        for (int32_t i = 0; i < 27; ++i) {
            const int32_t v = i * 1000000 - 5;
            o.write(reinterpret_cast<const char*>(&v), 4);
        }
    }
    r = runCli("info " + raw.string() + " --dims 3 3 3 --type int32");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("type:    int32"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("range:   [-5, 2.6e+07]"), std::string::npos) << r.output;
}
