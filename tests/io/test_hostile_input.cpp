// Hostile input to the volume readers (issue 19): each refused with an InputError naming the
// file, the field and what is accepted, before anything large is allocated.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nifti/nifti1.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"
#include "io/io_util.hpp"
#include "support/file_bytes.hpp"
#include "support/temp_dir.hpp"

using namespace fsw;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

class HostileInput : public test::TempDirTest {
  protected:
    HostileInput() : TempDirTest("fsw_hostile_io_") {}
};

using test::writeFile;

using test::gzip;
using test::zlib;

void expectInputError(const std::function<void()>& fn, const std::vector<std::string>& parts) {
    try {
        fn();
        ADD_FAILURE() << "no InputError thrown (expected one mentioning '" << parts.at(0) << "')";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        for (const std::string& p : parts) EXPECT_THAT(msg, HasSubstr(p));
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
}

// A uint8 NIfTI-1 file of dims d whose data is `data`.
std::string nifti(const Dims& d, const std::string& data, float voxOffset = 352) {
    nifti_1_header h;
    std::memset(&h, 0, sizeof h);
    h.sizeof_hdr = 348;
    h.dim[0] = 3;
    for (int a = 0; a < 3; ++a) h.dim[a + 1] = short(d[a]);
    for (int a = 4; a < 8; ++a) h.dim[a] = 1;
    h.datatype = DT_UINT8;
    h.bitpix = 8;
    for (int a = 0; a < 4; ++a) h.pixdim[a] = 1;
    h.vox_offset = voxOffset;
    std::memcpy(h.magic, "n+1\0", 4);
    return std::string(reinterpret_cast<const char*>(&h), sizeof h) + std::string(4, '\0') + data;
}

// Runs fn in a child process; its wall time, and the rise of the child's peak RSS
// (VmHWM, reset at the start) over its RSS at the start; ok when fn returned true.
struct ChildRun {
    bool ok;
    double seconds;
    long peakRiseBytes;
};
long statusKiB(const char* field) {
    std::ifstream f("/proc/self/status");
    for (std::string line; std::getline(f, line);)
        if (line.rfind(field, 0) == 0) return std::atol(line.c_str() + std::strlen(field));
    return -1;
}
ChildRun inChild(const std::function<bool()>& fn) {
    int fds[2];
    if (pipe(fds) != 0) return {false, 0, 0};
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        alarm(60);
        close(fds[0]);
        const long start = statusKiB("VmRSS:");
        { std::ofstream("/proc/self/clear_refs") << "5"; }  // resets VmHWM to the current RSS
        const bool ok = fn();
        const long result[2] = {ok ? 1L : 0L, (statusKiB("VmHWM:") - start) * 1024L};
        if (write(fds[1], result, sizeof result) != sizeof result) _exit(2);
        _exit(0);
    }
    close(fds[1]);
    long result[2] = {0, 0};
    const bool got = read(fds[0], result, sizeof result) == sizeof result;
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {got && result[0] == 1, s, result[1]};
}

bool refusedWith(const std::string& path, const std::string& word) {
    try {
        readVolume(path);
    } catch (const InputError& e) {
        return std::string(e.what()).find(word) != std::string::npos;
    } catch (...) {
    }
    return false;
}

}  // namespace

// Row 1: Teem scans each ascii token into a fixed buffer (a stack overflow past ~1,100
// characters); long tokens are refused before Teem sees the data.
TEST_F(HostileInput, Issue19NrrdAsciiLongTokenIsRefused) {
    for (const char* enc : {"ascii", "txt", "text"}) {
        std::string data(1200, '7');
        data = "1 2 3 " + data + " 5 6 7 8\n";
        const std::string name = std::string("long-") + enc + ".nrrd";
        writeFile(path(name), std::string("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n") +
                                  "encoding: " + enc + "\n\n" + data);
        expectInputError([&] { readVolume(path(name)); },
                         {name + ": ", "ascii", "longer than 256 characters"});
    }
    // Commas do not end a token for Teem's scanf("%s").
    std::string commas;
    for (int i = 0; i < 600; ++i) commas += "1,";
    writeFile(path("commas.nrrd"),
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
              "encoding: ascii\n\n" +
                  commas + "\n");
    expectInputError([&] { readVolume(path("commas.nrrd")); },
                     {"commas.nrrd: ", "longer than 256 characters"});
    // Detached ascii data is checked too.
    writeFile(path("long.raw"), std::string(5000, '1'));
    writeFile(path("long.nhdr"),
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
              "encoding: ascii\ndata file: long.raw\n");
    expectInputError([&] { readVolume(path("long.nhdr")); },
                     {"long.nhdr: ", "long.raw", "longer than 256"});
    // Ordinary ascii still reads.
    writeFile(path("ok.nrrd"),
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
              "encoding: ascii\n\n1 2 3 4\n5 6 7 250\n");
    const Volume v = readVolume(path("ok.nrrd"));
    EXPECT_EQ(v.valueAt(0), 1);
    EXPECT_EQ(v.valueAt(7), 250);
}

// Row 2: vox_offset of 3.4e38 overflowed uint64 and read the samples from byte 0.
TEST_F(HostileInput, Issue19NiftiHugeVoxOffsetIsRefused) {
    const std::string data(16 * 16 * 16, '\x05');
    for (const float off : {3.4e38f, 1.9e19f, 1e15f}) {
        writeFile(path("off.nii"), nifti({16, 16, 16}, data, off));
        expectInputError([&] { readVolume(path("off.nii")); }, {"off.nii: ", "vox_offset"});
        writeFile(path("off.nii.gz"), gzip(nifti({16, 16, 16}, data, off)));
        expectInputError([&] { readVolume(path("off.nii.gz")); }, {"off.nii.gz: ", "vox_offset"});
    }
    // 348..351 overlap the extension flag: refused, as the message says (>= 352).
    for (const float off : {348.f, 351.f}) {
        writeFile(path("small.nii"), nifti({16, 16, 16}, data, off));
        expectInputError([&] { readVolume(path("small.nii")); },
                         {"small.nii: ", "vox_offset is " + std::to_string(int(off)), "352"});
    }
}

// Row 3: tiny compressed files declaring 1600^3 uint8 were inflated into a 4 GiB volume
// before the stream proved it had the data.
TEST_F(HostileInput, Issue19TinyCompressedFileDeclaringAHugeVolumeIsRefusedAtOnce) {
    const std::string some(4000, '\0');
    writeFile(path("bomb.nrrd"),
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1600 1600 1600\nencoding: gzip\n\n" +
                  gzip(some));
    writeFile(path("bomb.nii.gz"), gzip(nifti({1600, 1600, 1600}, some)));
    writeFile(path("bomb.mha"),
              "ObjectType = Image\nNDims = 3\nDimSize = 1600 1600 1600\nElementType = "
              "MET_UCHAR\nCompressedData = True\nElementDataFile = LOCAL\n" +
                  zlib(some));
    for (const char* name : {"bomb.nrrd", "bomb.nii.gz", "bomb.mha"}) {
        const std::string p = path(name);
        EXPECT_LT(fs::file_size(p), 1000u) << name;
        const ChildRun r = inChild([&] { return refusedWith(p, "truncated"); });
        EXPECT_TRUE(r.ok) << name << ": not refused as truncated";
        EXPECT_LT(r.seconds, 1.0) << name;
        EXPECT_LT(r.peakRiseBytes, 32L << 20) << name;
        std::printf("[ figures  ] %s: refused in %.3f s, peak RSS rise %.1f MiB\n", name, r.seconds,
                    double(r.peakRiseBytes) / (1 << 20));
    }
}

// Memory before data: a stream long enough for deflate's 1032:1 bound but ending early (1 MiB
// of incompressible bytes, declaring 1024^3 = 1 GiB) touches only what it decoded: the
// volume's storage is zero pages until written (fsw/volume.hpp). Before: 1.2 GB and 1.9 s.
TEST_F(HostileInput, Issue19ShortStreamWithinTheRatioBoundTouchesOnlyWhatItDecoded) {
    std::string noise(std::size_t(1) << 20, '\0');
    uint32_t x = 12345;
    for (char& c : noise) {
        x = x * 1664525u + 1013904223u;
        c = char(x >> 24);
    }
    writeFile(path("short.nrrd"),
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n" +
                  gzip(noise));
    writeFile(path("short.nii.gz"), gzip(nifti({1024, 1024, 1024}, noise)));
    writeFile(path("short.mha"),
              "ObjectType = Image\nNDims = 3\nDimSize = 1024 1024 1024\nElementType = "
              "MET_UCHAR\nCompressedData = True\nElementDataFile = LOCAL\n" +
                  zlib(noise));
    for (const char* name : {"short.nrrd", "short.nii.gz", "short.mha"}) {
        const std::string p = path(name);
        EXPECT_GT(fs::file_size(p) * 1032, uint64_t(1) << 30) << name << ": within the bound";
        const ChildRun r = inChild([&] { return refusedWith(p, "truncated"); });
        EXPECT_TRUE(r.ok) << name << ": not refused as truncated";
#ifndef FSW_TEST_SANITIZED  // AddressSanitizer's allocator and shadow pages change both
        EXPECT_LT(r.seconds, 1.0) << name;
        EXPECT_LT(r.peakRiseBytes, 32L << 20) << name;
#endif
        std::printf("[ figures  ] %s: refused in %.3f s, peak RSS rise %.1f MiB\n", name, r.seconds,
                    double(r.peakRiseBytes) / (1 << 20));
    }
}

// Row 10: dim[3] = 8 over 16^3 voxels of data was read silently.
TEST_F(HostileInput, Issue19NiftiDataLongerThanTheHeaderIsRefused) {
    const std::string data(16 * 16 * 16, '\x05');
    writeFile(path("long.nii"), nifti({16, 16, 8}, data));
    expectInputError([&] { readVolume(path("long.nii")); },
                     {"long.nii: ", "longer than the header", "2400", "4448"});
    writeFile(path("long.nii.gz"), gzip(nifti({16, 16, 8}, data)));
    expectInputError([&] { readVolume(path("long.nii.gz")); },
                     {"long.nii.gz: ", "longer than the header", "2048", "16x16x8"});
    // The exact size still reads.
    writeFile(path("ok.nii.gz"), gzip(nifti({16, 16, 16}, data)));
    EXPECT_EQ(readVolume(path("ok.nii.gz")).dims(), (Dims{16, 16, 16}));
}

// Smaller rows: duplicate MetaImage keys; /dev/zero as a data file.
TEST_F(HostileInput, Issue19DuplicateMetaImageKeyIsRefused) {
    writeFile(path("dup.mha"),
              "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nDimSize = 4 4 4\nElementType = "
              "MET_UCHAR\nElementDataFile = LOCAL\n" +
                  std::string(8, '\0'));
    expectInputError([&] { readVolume(path("dup.mha")); },
                     {"dup.mha: ", "duplicate key 'DimSize'", "line 4"});
}

TEST_F(HostileInput, Issue19DevZeroAsDataFileIsNotAFile) {
    writeFile(path("zero.mhd"),
              "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
              "ElementDataFile = /dev/zero\n");
    expectInputError([&] { readVolume(path("zero.mhd")); },
                     {"zero.mhd: ", "/dev/zero", "not a regular file"});
    writeFile(path("zero.nhdr"),
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
              "encoding: raw\ndata file: /dev/zero\n");
    expectInputError([&] { readVolume(path("zero.nhdr")); },
                     {"zero.nhdr: ", "/dev/zero", "not a regular file"});
    expectInputError([&] { readVolume("/dev/zero"); }, {"/dev/zero", "not a regular file"});
}

// Found by fuzzing (tests/fuzz, harness nrrd; the input is tests/fuzz/regressions/nrrd/): a
// first line that starts with a NRRD magic but holds more passed fsw's magic check, and Teem,
// not taking it for NRRD, read the file with its plain-text format reader, which leaked on the
// malformed line. The magic must now be the whole first line, one Teem reads as NRRD.
TEST_F(HostileInput, FuzzNrrdMagicLineWithTrailingTextIsRefused) {
    const std::string rest =
        "type: short\ndimension: 3\nsizes: 4 3 2\nencoding: gzip\n"
        "endian: little\n\n" +
        gzip(std::string(48, '\x01'));
    writeFile(path("magic-text.nrrd"), "NRRD0004nanfsw nuzz seed\n" + rest);
    expectInputError([&] { readVolume(path("magic-text.nrrd")); },
                     {"magic-text.nrrd: ", "bad magic 'NRRD0004nanfsw n'", "alone on the first"});
    for (const char* magic : {"NRRD0004 ", "NRRD0007", "NRRD0009"}) {
        writeFile(path("magic.nrrd"), std::string(magic) + "\n" + rest);
        expectInputError([&] { readVolume(path("magic.nrrd")); }, {"magic.nrrd: ", "bad magic"});
    }
    // Every magic Teem reads, with or without a carriage return, still reads.
    for (const char* magic : {"NRRD0001", "NRRD0004\r", "NRRD0006"}) {
        writeFile(path("ok.nrrd"), std::string(magic) + "\n" + rest);
        EXPECT_EQ(readVolume(path("ok.nrrd")).dims(), (Dims{4, 3, 2})) << magic;
    }
}

// Found by fuzzing (harnesses nrrd_detached and nrrd; tests/fuzz/regressions/): a
// "data file: LIST" or a per-axis field (kinds, sizes, ...) before "dimension" made Teem fail
// ("don't yet have a valid dimension") and leak what it had begun to parse. Refused before
// Teem sees it.
TEST_F(HostileInput, FuzzNrrdPerAxisFieldOrFileListBeforeDimensionIsRefused) {
    writeFile(path("data.raw"), std::string(8, '\x03'));
    for (const char* list : {"LIST", "LIST 3", "list 2"}) {
        writeFile(path("list.nhdr"), std::string("NRRD0004\ntype: uchar\ndata file: ") + list +
                                         "\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                                         "data.raw\n");
        expectInputError([&] { readVolume(path("list.nhdr")); },
                         {"list.nhdr: ", "line 3", "comes before the 'dimension' field"});
    }
    for (const char* field : {"kinds: domain domain domain", "sizes: 2 2 2", "spacings: 1 1 1",
                              "space directions: (1,0,0) (0,1,0) (0,0,1)", "centers: cell"}) {
        writeFile(path("axis.nrrd"), std::string("NRRD0004\n") + field +
                                         "\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n"
                                         "encoding: raw\n\n" +
                                         std::string(8, '\x03'));
        expectInputError([&] { readVolume(path("axis.nrrd")); },
                         {"axis.nrrd: ", "line 2", "comes before the 'dimension' field"});
    }
    // After the dimension, a list and the per-axis fields still read.
    writeFile(path("list.nhdr"),
              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nkinds: domain domain domain\n"
              "encoding: raw\ndata file: LIST 3\ndata.raw\n");
    const Volume v = readVolume(path("list.nhdr"));
    EXPECT_EQ(v.dims(), (Dims{2, 2, 2}));
    EXPECT_EQ(v.valueAt(7), 3);
}

// Found by fuzzing (harness nrrd_detached; tests/fuzz/regressions/nrrd_detached/): when the
// last name of a "data file: LIST" ended the header file without a newline, Teem read past
// its line buffer (a heap overflow under AddressSanitizer, for about one name length in
// four). Refused before Teem sees it; the same list ended by a newline reads.
TEST_F(HostileInput, FuzzNrrdFileListWithoutFinalNewlineIsRefused) {
    writeFile(path("a.raw"), std::string(4, '\x01'));
    writeFile(path("b.raw"), std::string(4, '\x02'));
    const std::string head =
        "NRRD0004\n# \ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: LIST\n";
    for (int n = 1; n <= 70; ++n) {
        writeFile(path("list.nhdr"), head + "a.raw\n" + std::string(std::size_t(n), 'b'));
        expectInputError([&] { readVolume(path("list.nhdr")); },
                         {"list.nhdr: ", "do not end with a newline"});
    }
    writeFile(path("list.nhdr"), head + "a.raw\nb.raw\n");
    const Volume v = readVolume(path("list.nhdr"));
    EXPECT_EQ(v.valueAt(0), 1);
    EXPECT_EQ(v.valueAt(7), 2);
}
