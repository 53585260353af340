// VolumeFile (fsw/brick.hpp): a file opened for its boxes, then boxes read in place (or out of
// the volume read whole). The input's first byte picks the format (NRRD, NIfTI, MetaImage),
// the next six the box's corners (x, y, z begin, then end; 255 stands for the dims), the rest
// is the file. Only fsw errors may come out; a box read must have the box's dims.
#include <cstdlib>

#include "fsw/brick.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    if (size < 7) return 0;
    static const char* kNames[] = {"volume.nrrd", "volume.nii", "volume.mha"};
    const std::string path = fsw::fuzz::writeScratch(kNames[data[0] % 3], data + 7, size - 7);
    fsw::fuzz::expectFswErrorsOnly([&] {
        const fsw::VolumeFile f = fsw::VolumeFile::open(path);
        fsw::Box box;
        for (int a = 0; a < 3; ++a) {
            const int64_t n = f.dims()[std::size_t(a)];
            box.begin[std::size_t(a)] = std::min<int64_t>(data[1 + a], n);
            box.end[std::size_t(a)] = data[4 + a] == 255 ? n : int64_t(data[4 + a]);
        }
        const fsw::Volume v = f.readBox(box);
        if (v.dims() != box.size()) std::abort();
    });
    return 0;
}
