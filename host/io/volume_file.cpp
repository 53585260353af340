// fsw::VolumeFile (fsw/brick.hpp): boxes of a volume file, read in place where the samples lie
// uncompressed in one data file (raw, NRRD raw encoding, NIfTI .nii unscaled, MetaImage not
// compressed), else copied out of the volume read whole at open.
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>

#include "fsw/brick.hpp"
#include "fsw/error.hpp"
#include "io/in_place.hpp"
#include "io/io_util.hpp"

namespace fsw {

struct VolumeFile::Impl {
    std::string path;
    std::optional<io::InPlaceLayout> layout;  // read in place
    Volume whole;                             // read at open otherwise
    Dims dims{0, 0, 0};
    ScalarType type = ScalarType::UInt8;
    Vec3d spacing{1, 1, 1};
    ReadInfo info;
    ReadOptions options;
};

namespace {

std::string boxString(const Box& b) {
    std::ostringstream s;
    s << "[" << b.begin[0] << ", " << b.end[0] << ") x [" << b.begin[1] << ", " << b.end[1]
      << ") x [" << b.begin[2] << ", " << b.end[2] << ")";
    return s.str();
}

void checkBox(const std::string& path, const Box& box, const Dims& dims) {
    bool ok = !box.empty();
    for (std::size_t a = 0; a < 3; ++a) ok = ok && box.begin[a] >= 0 && box.end[a] <= dims[a];
    if (!ok)
        io::fail(path, "box " + boxString(box) + " is empty or not within the volume's " +
                           io::dimsString(dims) + " voxels");
}

// The box's samples of an in-place layout into v (dense, x fastest), native byte order: for
// each z, one read of the span of elements its rows cover, then the box's elements from it.
void readInPlace(const io::InPlaceLayout& L, const Box& box, Volume& v) {
    const std::size_t elem = scalarSize(L.type);
    const Dims n = box.size();
    const auto element = [&](int64_t x, int64_t y, int64_t z) {
        return L.base + x * L.strides[0] + y * L.strides[1] + z * L.strides[2];
    };
    std::vector<uint8_t> span;
    uint8_t* dst = v.bytes();
    for (int64_t z = box.begin[2]; z < box.end[2]; ++z) {
        const int64_t first = element(box.begin[0], box.begin[1], z);
        const int64_t last = element(box.end[0] - 1, box.end[1] - 1, z);
        const std::size_t count = std::size_t(last - first + 1);
        const bool dense = L.strides[0] == 1 && (n[1] == 1 || L.strides[1] == n[0]);
        uint8_t* into = dst;
        if (!dense) {
            span.resize(count * elem);
            into = span.data();
        }
        io::readExact(L.dataPath, L.offset + uint64_t(first) * elem, into, count * elem);
        if (!dense) {
            for (int64_t y = 0; y < n[1]; ++y)
                for (int64_t x = 0; x < n[0]; ++x) {
                    const int64_t e = element(box.begin[0] + x, box.begin[1] + y, z) - first;
                    std::memcpy(dst + std::size_t(y * n[0] + x) * elem,
                                span.data() + std::size_t(e) * elem, elem);
                }
        }
        dst += std::size_t(n[0] * n[1]) * elem;
    }
    io::toNative(v.bytes(), std::size_t(v.voxelCount()), elem, L.endian);
}

// The range of the box's finite samples; NaN kept (Inf refused, NaN too under Refuse).
void setFiniteRange(Volume& v, const std::string& path, const Box& box, NanPolicy nan) {
    try {
        const VolumeView view(v.bytes(), v.type(), v.dims(), denseStrides(v.dims()), v.spacing(),
                              std::nullopt, nan);
        const ValueRange r = view.range();
        v.setRange(r.lo, r.hi);
    } catch (const InputError& e) {
        io::fail(path,
                 "box " + boxString(box) + ": " + e.what() + " (voxel indices within the box)");
    }
}

}  // namespace

VolumeFile::VolumeFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VolumeFile::VolumeFile(VolumeFile&&) noexcept = default;
VolumeFile& VolumeFile::operator=(VolumeFile&&) noexcept = default;
VolumeFile::~VolumeFile() = default;

VolumeFile VolumeFile::open(const std::string& path, const RawLayout* raw,
                            const ReadOptions& options) {
    auto m = std::make_unique<Impl>();
    m->path = path;
    m->options = options;
    // readVolume's order of formats: a folder, then by extension, then raw with a layout.
    std::error_code ec;
    const bool folder = std::filesystem::is_directory(path, ec);
    const auto is = [&](const char* suffix) { return !folder && io::hasSuffix(path, suffix); };
    if (is(".nrrd") || is(".nhdr"))
        m->layout = io::nrrdInPlace(path, options);
    else if (is(".nii") || is(".nii.gz"))
        m->layout = io::niftiInPlace(path, options);
    else if (is(".mhd") || is(".mha"))
        m->layout = io::metaImageInPlace(path, options);
    else if (!folder && raw && !is(".den") && !io::isTiffFile(path))
        m->layout = io::rawInPlace(path, *raw, options);
    if (m->layout) {
        m->dims = m->layout->dims;
        m->type = m->layout->type;
        m->spacing = m->layout->spacing;
        m->info = m->layout->info;
    } else {
        m->whole = readVolume(path, raw, options, &m->info);
        m->dims = m->whole.dims();
        m->type = m->whole.type();
        m->spacing = m->whole.spacing();
    }
    return VolumeFile(std::move(m));
}

const std::string& VolumeFile::path() const {
    return impl_->path;
}
const Dims& VolumeFile::dims() const {
    return impl_->dims;
}
ScalarType VolumeFile::type() const {
    return impl_->type;
}
const Vec3d& VolumeFile::spacing() const {
    return impl_->spacing;
}
bool VolumeFile::readsInPlace() const {
    return impl_->layout.has_value();
}
const ReadInfo& VolumeFile::info() const {
    return impl_->info;
}

Volume VolumeFile::readBox(const Box& box) const {
    const Impl& m = *impl_;
    checkBox(m.path, box, m.dims);
    Volume v(box.size(), m.type, m.spacing);
    if (m.layout) {
        readInPlace(*m.layout, box, v);
        setFiniteRange(v, m.path, box, m.options.nan);
        return v;
    }
    // Read whole at open (NaN already filled by the reader's policy).
    const std::size_t elem = scalarSize(m.type);
    const Dims n = box.size();
    const Dims& d = m.dims;
    for (int64_t z = 0; z < n[2]; ++z)
        for (int64_t y = 0; y < n[1]; ++y) {
            const std::size_t from =
                std::size_t(((box.begin[2] + z) * d[1] + box.begin[1] + y) * d[0] + box.begin[0]);
            std::memcpy(v.bytes() + std::size_t((z * n[1] + y) * n[0]) * elem,
                        m.whole.bytes() + from * elem, std::size_t(n[0]) * elem);
        }
    setFiniteRange(v, m.path, box, NanPolicy::Transparent);
    return v;
}

}  // namespace fsw
