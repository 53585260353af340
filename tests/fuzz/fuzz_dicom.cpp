// readDicom (GDCM) of one DICOM file or of a small series in a folder.
//   - An input that starts with 'S' (the series marker) or 'F' is a series: the bytes after the
//     marker, split at each "\nFSW-SLICE\n" (at most three parts, the last taking the rest), are
//     written as slice1.dcm, slice2.dcm, slice3.dcm in a folder of their own; 'S' reads the
//     folder, 'F' reads slice1.dcm (then the files of its folder with its SeriesInstanceUID).
//   - Any other input is one file, volume.dcm, alone in its folder, read by its path.
// (A DICOM file starts with its 128-byte preamble, usually NULs, or with a group 0x0002 or
// 0x0008 element: 'S' and 'F' do not start one.)
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "fsw/volume_io.hpp"
#include "fuzz_common.hpp"

namespace {

constexpr std::string_view kSeparator = "\nFSW-SLICE\n";
constexpr std::size_t kMaxSlices = 3;

void prepare(const std::string& folder) {
    std::error_code ec;
    std::filesystem::remove_all(fsw::fuzz::scratchPath(folder), ec);
    std::filesystem::create_directories(fsw::fuzz::scratchPath(folder));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    if (size > 0 && (data[0] == 'S' || data[0] == 'F')) {
        prepare("series");
        const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
        std::vector<std::string_view> parts;
        std::size_t at = 0;
        while (parts.size() + 1 < kMaxSlices) {
            const std::size_t next = rest.find(kSeparator, at);
            if (next == std::string_view::npos) break;
            parts.push_back(rest.substr(at, next - at));
            at = next + kSeparator.size();
        }
        parts.push_back(rest.substr(at));
        for (std::size_t i = 0; i < parts.size(); ++i)
            fsw::fuzz::writeScratch("series/slice" + std::to_string(i + 1) + ".dcm",
                                    parts[i].data(), parts[i].size());
        const std::string path =
            fsw::fuzz::scratchPath(data[0] == 'S' ? "series" : "series/slice1.dcm");
        fsw::fuzz::expectFswErrorsOnly([&] { fsw::readDicom(path); });
        return 0;
    }
    static const bool once = (prepare("one"), true);
    (void)once;
    const std::string path = fsw::fuzz::writeScratch("one/volume.dcm", data, size);
    fsw::fuzz::expectFswErrorsOnly([&] { fsw::readDicom(path); });
    return 0;
}
