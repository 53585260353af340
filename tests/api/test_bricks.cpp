// Sort-last rendering of bricks through the public API (fsw/brick.hpp): slabs of a volume
// rendered apart on the whole volume's slice grid, composited in compositingOrder and warped
// once, against one renderer of the whole volume; and VolumeFile's boxes against readVolume.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fsw/fsw.hpp"
#include "support/temp_dir.hpp"

using namespace fsw;

namespace {

// A smooth volume with a few low frequencies, dims of three different sizes (an axis mixed up
// in a brick's placement moves the image), as uint8 codes or floats.
Volume testVolume(ScalarType type, const Dims& d, const Vec3d& spacing) {
    Volume v(d, type, spacing);
    for (int64_t z = 0; z < d[2]; ++z)
        for (int64_t y = 0; y < d[1]; ++y)
            for (int64_t x = 0; x < d[0]; ++x) {
                const double t = 2 * M_PI / 24;
                const double s = 0.5 + 0.2 * std::sin(t * x) * std::cos(2 * t * y) +
                                 0.25 * std::cos(t * z + 0.3) + 0.05 * std::sin(t * (x + y + z));
                if (type == ScalarType::UInt8)
                    v.bytes()[std::size_t((z * d[1] + y) * d[0] + x)] =
                        uint8_t(std::lround(255 * s));
                else
                    reinterpret_cast<float*>(v.bytes())[std::size_t((z * d[1] + y) * d[0] + x)] =
                        float(s);
            }
    v.updateRange();
    return v;
}

// The view of a brick's stored box inside the whole volume's memory, with the whole range.
VolumeView brickView(const Volume& whole, const Brick& b) {
    const Dims& d = whole.dims();
    const std::size_t at =
        std::size_t((b.stored.begin[2] * d[1] + b.stored.begin[1]) * d[0] + b.stored.begin[0]);
    return VolumeView(whole.bytes() + at * scalarSize(whole.type()), whole.type(), b.stored.size(),
                      denseStrides(d), whole.spacing(),
                      ValueRange{whole.rangeMin(), whole.rangeMax()});
}

// The layers of `parts` slabs composited front to back: the whole intermediate image.
Image compositedLayers(const Volume& whole, int parts, const TransferFunction& tf, const View& view,
                       const RenderOptions& o) {
    const std::vector<Brick> bricks = splitIntoSlabs(whole.dims(), parts, brickGhostLayers());
    std::vector<Image> layers(bricks.size());
    for (std::size_t b = 0; b < bricks.size(); ++b) {
        BrickRenderer r(brickView(whole, bricks[b]), bricks[b], o);
        r.renderLayer(tf, view, layers[b]);
    }
    const std::vector<int> order = compositingOrder(bricks, view, whole.spacing());
    Image acc = layers[std::size_t(order[0])];
    for (std::size_t n = 1; n < order.size(); ++n)
        compositeBehind(acc, layers[std::size_t(order[n])]);
    return acc;
}

double maxDiff(const Image& a, const Image& b) {
    EXPECT_EQ(a.width(), b.width());
    EXPECT_EQ(a.height(), b.height());
    double m = 0;
    for (std::size_t i = 0; i < a.pixels().size() && i < b.pixels().size(); ++i)
        m = std::max(m, double(std::abs(a.pixels()[i] - b.pixels()[i])));
    return m;
}

// Views along each principal axis from both sides, and oblique ones.
std::vector<View> testViews() {
    const double angles[][2] = {{0, 0},    {180, 0}, {90, 10},   {-90, -10}, {20, 80},
                                {10, -80}, {30, 20}, {215, -35}, {135, 50}};
    std::vector<View> views;
    for (const auto& a : angles) {
        View v;
        v.azimuth = a[0];
        v.elevation = a[1];
        v.width = 96;
        v.height = 80;
        views.push_back(v);
    }
    return views;
}

struct Case {
    Method method;
    bool shading;
    ScalarType type;
};

}  // namespace

// Early ray termination off: the slabs' composited layers are the whole intermediate image
// within float rounding (the order of the over operator's sums differs), and so is the warp;
// one brick is the whole renderer bit for bit.
TEST(Bricks, SlabsCompositedInOrderGiveTheWholeVolumesImage) {
    const Case cases[] = {{Method::Classic, false, ScalarType::UInt8},
                          {Method::Classic, true, ScalarType::Float32},
                          {Method::Preintegrated, false, ScalarType::Float32},
                          {Method::Preintegrated, true, ScalarType::UInt8}};
    const TransferFunction tf = TransferFunction::fromSpec("grey-ramp", 0, 1);
    for (const Case& c : cases) {
        const Volume whole = testVolume(c.type, {37, 29, 41}, {1.0, 1.2, 0.9});
        const TransferFunction ctf =
            TransferFunction::fromSpec("grey-ramp", whole.rangeMin(), whole.rangeMax());
        RenderOptions o;
        o.method = c.method;
        o.shading.enabled = c.shading;
        o.ertThreshold = 1;
        o.threads = 2;
        for (const View& view : testViews()) {
            const auto r = makeRenderer(whole, o);
            const Image wholeImage = r->render(ctf, view);
            const Image& wholeInter = r->intermediate();
            for (int parts : {1, 2, 3, 4}) {
                SCOPED_TRACE(std::string(methodName(c.method)) + (c.shading ? " shaded" : "") +
                             " az " + std::to_string(view.azimuth) + " el " +
                             std::to_string(view.elevation) + ", " + std::to_string(parts) +
                             " slabs");
                const Image inter = compositedLayers(whole, parts, ctf, view, o);
                const Image img = warpIntermediate(inter, view, whole.dims(), whole.spacing(), o);
                if (parts == 1) {
                    EXPECT_EQ(maxDiff(inter, wholeInter), 0.0);
                    EXPECT_EQ(maxDiff(img, wholeImage), 0.0);
                } else {
                    EXPECT_LT(maxDiff(inter, wholeInter), 1e-5);
                    EXPECT_LT(maxDiff(img, wholeImage), 1e-5);
                }
            }
        }
    }
    (void)tf;
}

// Early ray termination on: each brick stops its rays by itself, within ertBrickBound (1 - t) of
// the whole renderer's intermediate image, and never below it.
TEST(Bricks, WithEarlyRayTerminationTheLayersStayWithinTheBound) {
    const Volume whole = testVolume(ScalarType::UInt8, {33, 30, 36}, {1, 1, 1});
    for (const char* spec : {"iso-solid", "grey-ramp"})
        for (Method m : {Method::Classic, Method::Preintegrated}) {
            const TransferFunction tf =
                TransferFunction::fromSpec(spec, whole.rangeMin(), whole.rangeMax());
            RenderOptions o;
            o.method = m;
            o.ertThreshold = 0.9;
            o.threads = 2;
            const double bound = ertBrickBound(o.ertThreshold);
            EXPECT_NEAR(bound, 0.1, 1e-15);
            for (const View& view : testViews()) {
                const auto r = makeRenderer(whole, o);
                r->render(tf, view);
                const Image inter = compositedLayers(whole, 3, tf, view, o);
                const std::vector<float>&a = inter.pixels(), &w = r->intermediate().pixels();
                ASSERT_EQ(a.size(), w.size());
                double above = 0, below = 0;
                for (std::size_t i = 0; i < a.size(); ++i) {
                    above = std::max(above, double(a[i] - w[i]));
                    below = std::max(below, double(w[i] - a[i]));
                }
                EXPECT_LE(above, bound + 1e-5)
                    << spec << " " << methodName(m) << " az " << view.azimuth;
                EXPECT_LE(below, 1e-5) << spec << " " << methodName(m) << " az " << view.azimuth;
            }
        }
}

TEST(Bricks, SplitsIntoSlabsThatPartitionTheVolumeWithGhosts) {
    const std::vector<Brick> b = splitIntoSlabs({5, 6, 10}, 3, 3);
    ASSERT_EQ(b.size(), 3u);
    EXPECT_EQ(b[0].owned.begin[2], 0);
    EXPECT_EQ(b[0].owned.end[2], b[1].owned.begin[2]);
    EXPECT_EQ(b[1].owned.end[2], b[2].owned.begin[2]);
    EXPECT_EQ(b[2].owned.end[2], 10);
    EXPECT_EQ(b[0].stored.begin[2], 0);
    EXPECT_EQ(b[1].stored.begin[2], b[1].owned.begin[2] - 3);
    EXPECT_EQ(b[1].stored.end[2], b[1].owned.end[2] + 3);
    EXPECT_EQ(b[2].stored.end[2], 10);
    for (const Brick& x : b) EXPECT_EQ(x.owned.size()[0], 5);
    EXPECT_THROW(splitIntoSlabs({5, 6, 10}, 11, 3), InputError);
    EXPECT_THROW(splitIntoSlabs({5, 6, 10}, 0, 3), InputError);
}

TEST(Bricks, RefusesWhatBricksDoNotDoYetAndBadBoxes) {
    const Volume whole = testVolume(ScalarType::UInt8, {12, 10, 16}, {1, 1, 1});
    const std::vector<Brick> bricks = splitIntoSlabs(whole.dims(), 2, brickGhostLayers());
    const auto message = [&](const Brick& b, const RenderOptions& o, const VolumeView& v) {
        try {
            BrickRenderer r(v, b, o);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    RenderOptions fourier;
    EXPECT_NE(message(bricks[0], fourier, brickView(whole, bricks[0])).find("not yet"),
              std::string::npos);
    RenderOptions opencl;
    opencl.method = Method::Classic;
    opencl.backend = Backend::OpenCL;
    EXPECT_NE(message(bricks[0], opencl, brickView(whole, bricks[0])).find("not yet"),
              std::string::npos);
    RenderOptions classic;
    classic.method = Method::Classic;
    Brick thin = bricks[0];
    thin.stored.end[2] = thin.owned.end[2] + 1;
    EXPECT_NE(message(thin, classic, brickView(whole, thin)).find("lacks ghost layers along z"),
              std::string::npos);
    EXPECT_NE(message(bricks[1], classic, whole).find("expected Brick::stored"), std::string::npos);
    Image a(4, 4), b(4, 5);
    EXPECT_THROW(compositeBehind(a, b), InputError);
    View view;
    EXPECT_THROW(warpIntermediate(a, view, whole.dims(), whole.spacing(), classic), InputError);
}

// Boxes of raw and NRRD files are read in place and equal the same voxels of readVolume;
// a compressed file is read whole at open, with the same boxes.
class BricksFiles : public test::TempDirTest {
  protected:
    BricksFiles() : TempDirTest("fsw_bricks") {}
};

TEST_F(BricksFiles, VolumeFileReadsBoxesInPlaceAsReadVolumeReadsThem) {
    const Volume v = testVolume(ScalarType::Float32, {9, 7, 11}, {1, 2, 3});
    const std::string nrrd = path("v.nrrd"), raw = path("v.raw");
    writeNrrd(nrrd, v);
    writeRaw(raw, v);
    RawLayout layout;
    layout.dims = v.dims();
    layout.type = v.type();
    layout.spacing = v.spacing();
    const Box box{{2, 1, 3}, {8, 7, 9}};
    for (const std::string& path : {nrrd, raw}) {
        const VolumeFile f = VolumeFile::open(path, path == raw ? &layout : nullptr);
        EXPECT_TRUE(f.readsInPlace()) << path;
        EXPECT_EQ(f.dims(), v.dims());
        EXPECT_EQ(f.spacing(), v.spacing());
        const Volume b = f.readBox(box);
        ASSERT_EQ(b.dims(), box.size());
        double lo = 1e9, hi = -1e9;
        for (int64_t z = 0; z < 6; ++z)
            for (int64_t y = 0; y < 6; ++y)
                for (int64_t x = 0; x < 6; ++x) {
                    const double want = v.value(x + 2, y + 1, z + 3);
                    EXPECT_EQ(b.value(x, y, z), want);
                    lo = std::min(lo, want);
                    hi = std::max(hi, want);
                }
        EXPECT_EQ(b.rangeMin(), lo);
        EXPECT_EQ(b.rangeMax(), hi);
        try {
            f.readBox(Box{{0, 0, 0}, {9, 7, 12}});
            ADD_FAILURE() << "a box past the volume was read";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("not within the volume's 9x7x11"),
                      std::string::npos)
                << e.what();
        }
    }
}
