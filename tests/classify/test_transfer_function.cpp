// Transfer functions: evaluation, presets, the JSON format and its error messages; the
// classification table built from them.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "classify/classification_lut.hpp"
#include "fsw/error.hpp"
#include "fsw/transfer_function.hpp"
#include "support/temp_dir.hpp"

using namespace fsw;

namespace {

class TransferFunctionFiles : public test::TempDirTest {
  protected:
    TransferFunctionFiles() : TempDirTest("fsw_tf_") {}
};

// Expects an InputError whose message contains every fragment.
template <typename F>
void expectInputError(F&& f, std::initializer_list<std::string> fragments) {
    try {
        f();
        ADD_FAILURE() << "no InputError thrown";
    } catch (const InputError& e) {
        const std::string m = e.what();
        for (const auto& s : fragments)
            EXPECT_NE(m.find(s), std::string::npos) << "'" << s << "' not in: " << m;
    }
}

}  // namespace

TEST(TransferFunction, EvaluatesControlPointsMidpointsAndClamps) {
    TransferFunction tf({{0.2, 1.0, 0.0, 0.0, 0.1}, {0.6, 0.0, 1.0, 0.5, 0.9}});
    auto at = tf.evaluate(0.2);
    EXPECT_DOUBLE_EQ(at[0], 1.0);
    EXPECT_DOUBLE_EQ(at[3], 0.1);
    at = tf.evaluate(0.6);
    EXPECT_DOUBLE_EQ(at[1], 1.0);
    EXPECT_DOUBLE_EQ(at[2], 0.5);
    EXPECT_DOUBLE_EQ(at[3], 0.9);
    at = tf.evaluate(0.4);
    EXPECT_DOUBLE_EQ(at[0], 0.5);
    EXPECT_DOUBLE_EQ(at[1], 0.5);
    EXPECT_DOUBLE_EQ(at[2], 0.25);
    EXPECT_DOUBLE_EQ(at[3], 0.5);
    // Clamped ends.
    EXPECT_DOUBLE_EQ(tf.evaluate(0.0)[3], 0.1);
    EXPECT_DOUBLE_EQ(tf.evaluate(-3.0)[0], 1.0);
    EXPECT_DOUBLE_EQ(tf.evaluate(1.0)[3], 0.9);
    EXPECT_DOUBLE_EQ(tf.evaluate(7.0)[1], 1.0);
    // A single point is a constant.
    TransferFunction one({{0.5, 0.1, 0.2, 0.3, 0.4}});
    EXPECT_DOUBLE_EQ(one.evaluate(0.0)[3], 0.4);
    EXPECT_DOUBLE_EQ(one.evaluate(1.0)[2], 0.3);
}

TEST(TransferFunction, StepAtEqualPositions) {
    TransferFunction tf(
        {{0.0, 0, 0, 0, 0}, {0.5, 0, 0, 0, 0}, {0.5, 1, 1, 1, 1}, {1.0, 1, 1, 1, 1}});
    EXPECT_DOUBLE_EQ(tf.evaluate(0.49)[3], 0.0);
    EXPECT_DOUBLE_EQ(tf.evaluate(0.51)[3], 1.0);
}

TEST(TransferFunction, ConstructorValidatesNamingPointAndField) {
    expectInputError([] { TransferFunction(std::vector<TFPoint>{}); }, {"at least one"});
    expectInputError(
        [] {
            TransferFunction({{0.0, 0, 0, 0, 0}, {1.2, 0, 0, 0, 0}});
        },
        {"point 1", "position", "1.2"});
    expectInputError(
        [] {
            TransferFunction({{0.0, 0, 0, 0, 0}, {0.5, 0, 2, 0, 0}});
        },
        {"point 1", "g", "[0, 1]"});
    expectInputError([] { TransferFunction({{0.0, 0, 0, 0, -0.1}}); }, {"point 0", "alpha"});
    expectInputError(
        [] {
            TransferFunction({{0.6, 0, 0, 0, 0}, {0.5, 0, 0, 0, 0}});
        },
        {"point 1", "position", "sorted"});
}

TEST(TransferFunction, PresetsAreValid) {
    const auto names = TransferFunction::presetNames();
    ASSERT_EQ(names.size(), 5u);
    for (const auto& n : names) {
        const TransferFunction tf = TransferFunction::preset(n);
        ASSERT_FALSE(tf.points().empty()) << n;
        // Re-validate through the constructor.
        EXPECT_NO_THROW(TransferFunction(tf.points())) << n;
        EXPECT_DOUBLE_EQ(tf.points().front().position, 0.0) << n;
        EXPECT_DOUBLE_EQ(tf.points().back().position, 1.0) << n;
    }
    // Shape checks.
    EXPECT_DOUBLE_EQ(TransferFunction::preset("iso-peak").evaluate(0.5)[3], 1.0);
    EXPECT_DOUBLE_EQ(TransferFunction::preset("iso-peak").evaluate(0.47)[3], 0.0);
    EXPECT_DOUBLE_EQ(TransferFunction::preset("ml-iso").evaluate(0.5)[3], 1.0);
    EXPECT_DOUBLE_EQ(TransferFunction::preset("ml-iso").evaluate(0.45)[3], 0.0);
    EXPECT_NEAR(TransferFunction::preset("ml-iso").evaluate(0.5125)[3], 0.5, 1e-12);
    const auto bone = TransferFunction::preset("ct-bone");
    EXPECT_DOUBLE_EQ(bone.evaluate(0.1)[3], 0.0);
    EXPECT_GT(bone.evaluate(0.38)[3], 0.0);
    EXPECT_LT(bone.evaluate(0.38)[3], 0.1);
    EXPECT_GT(bone.evaluate(0.7)[3], 0.8);
    EXPECT_GT(bone.evaluate(0.7)[2], 0.9);
    EXPECT_NEAR(TransferFunction::preset("grey-ramp").evaluate(0.5)[0], 0.5, 1e-12);
    expectInputError([] { TransferFunction::preset("nope"); }, {"nope", "grey-ramp", "ml-iso"});
}

TEST_F(TransferFunctionFiles, JsonRoundTrip) {
    const TransferFunction ref = TransferFunction::preset("ct-bone");
    std::string text = "{\"name\": \"test\", \"points\": [\n";
    for (std::size_t i = 0; i < ref.points().size(); ++i) {
        const TFPoint& p = ref.points()[i];
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "  {\"x\": %.17g, \"rgb\": [%.17g, %.17g, %.17g], \"alpha\": %.17g}%s\n",
                      p.position, p.r, p.g, p.b, p.alpha, i + 1 < ref.points().size() ? "," : "");
        text += buf;
    }
    text += "]}\n";
    const std::string path = write("bone.json", text);
    const TransferFunction tf = TransferFunction::fromJsonFile(path);
    ASSERT_EQ(tf.points().size(), ref.points().size());
    for (std::size_t i = 0; i < ref.points().size(); ++i) {
        EXPECT_DOUBLE_EQ(tf.points()[i].position, ref.points()[i].position);
        EXPECT_DOUBLE_EQ(tf.points()[i].r, ref.points()[i].r);
        EXPECT_DOUBLE_EQ(tf.points()[i].g, ref.points()[i].g);
        EXPECT_DOUBLE_EQ(tf.points()[i].b, ref.points()[i].b);
        EXPECT_DOUBLE_EQ(tf.points()[i].alpha, ref.points()[i].alpha);
    }
    // fromSpec takes the path, and a preset name; "preset" files work too.
    EXPECT_EQ(TransferFunction::fromSpec(path).points().size(), ref.points().size());
    EXPECT_EQ(TransferFunction::fromSpec("iso-peak").points().size(),
              TransferFunction::preset("iso-peak").points().size());
    const std::string pp = write("p.json", "{\"preset\": \"ml-iso\"}");
    EXPECT_DOUBLE_EQ(TransferFunction::fromJsonFile(pp).evaluate(0.5)[3], 1.0);
}

TEST_F(TransferFunctionFiles, DataUnitsAreMappedWithTheVolumeRange) {
    const std::string path = write("ct.json", R"({"units": "data", "points": [
        {"x": 100,  "rgb": [0, 0, 0], "alpha": 0},
        {"x": 300,  "rgb": [1, 1, 1], "alpha": 1}]})");
    // Volume range [100, 500]: 100 -> 0, 300 -> 0.5.
    const TransferFunction tf = TransferFunction::fromJsonFile(path, 100, 500);
    EXPECT_DOUBLE_EQ(tf.evaluate(0.0)[3], 0.0);
    EXPECT_DOUBLE_EQ(tf.evaluate(0.25)[3], 0.5);
    EXPECT_DOUBLE_EQ(tf.evaluate(0.5)[3], 1.0);
    EXPECT_DOUBLE_EQ(tf.evaluate(0.9)[3], 1.0);
    for (const auto& p : tf.points()) {
        EXPECT_GE(p.position, 0.0);
        EXPECT_LE(p.position, 1.0);
    }
    // Points beyond the volume's range are cut at its ends: range [200, 250] -> 200 is 0,
    // 250 is 1; the function there is 0.5 .. 0.75.
    const TransferFunction cut = TransferFunction::fromJsonFile(path, 200, 250);
    EXPECT_DOUBLE_EQ(cut.points().front().position, 0.0);
    EXPECT_DOUBLE_EQ(cut.points().back().position, 1.0);
    EXPECT_NEAR(cut.evaluate(0.0)[3], 0.5, 1e-12);
    EXPECT_NEAR(cut.evaluate(1.0)[3], 0.75, 1e-12);
    EXPECT_NEAR(cut.evaluate(0.5)[3], 0.625, 1e-12);
    // "range" implies data units.
    const TransferFunction r = TransferFunction::fromJsonText(
        R"({"range": [0, 1000], "points": [{"x": 0, "rgb": [0,0,0], "alpha": 0},
                                           {"x": 1000, "rgb": [1,1,1], "alpha": 1}]})",
        "r.json", 0, 2000);
    EXPECT_NEAR(r.evaluate(0.25)[3], 0.5, 1e-12);
    EXPECT_NEAR(r.evaluate(0.75)[3], 1.0, 1e-12);
    // Data units with an empty volume range are refused.
    expectInputError([&] { TransferFunction::fromJsonFile(path, 5, 5); }, {"ct.json", "range"});
}

TEST_F(TransferFunctionFiles, ErrorsNameTheFileAndField) {
    const std::string missing = (dir_ / "missing.json").string();
    expectInputError([&] { TransferFunction::fromJsonFile(missing); },
                     {"missing.json", "not found"});

    const std::string bad = write("bad.json", "{\"points\": [\n  {\"x\": 0.1,, }\n]}");
    expectInputError([&] { TransferFunction::fromJsonFile(bad); },
                     {"bad.json", "malformed JSON", "line 2"});

    const std::string alpha = write("alpha.json", R"({"points": [
        {"x": 0.0, "rgb": [0, 0, 0], "alpha": 0},
        {"x": 0.5, "rgb": [0, 0, 0], "alpha": 0.5},
        {"x": 0.7, "rgb": [1, 1, 1], "alpha": 1.5}]})");
    expectInputError([&] { TransferFunction::fromJsonFile(alpha); },
                     {"alpha.json", "points[2].alpha is 1.5", "[0, 1]"});

    const std::string unsorted = write("unsorted.json", R"({"points": [
        {"x": 0.5, "rgb": [0, 0, 0], "alpha": 0},
        {"x": 0.3, "rgb": [1, 1, 1], "alpha": 1}]})");
    expectInputError([&] { TransferFunction::fromJsonFile(unsorted); },
                     {"unsorted.json", "points[1].x", "sorted"});

    const std::string rgb =
        write("rgb.json", R"({"points": [{"x": 0.5, "rgb": [0, 0], "alpha": 0}]})");
    expectInputError([&] { TransferFunction::fromJsonFile(rgb); }, {"rgb.json", "points[0].rgb"});

    const std::string noAlpha =
        write("noalpha.json", R"({"points": [{"x": 0.5, "rgb": [0, 0, 0]}]})");
    expectInputError([&] { TransferFunction::fromJsonFile(noAlpha); },
                     {"noalpha.json", "points[0].alpha", "missing"});

    const std::string typo = write("typo.json", R"({"point": []})");
    expectInputError([&] { TransferFunction::fromJsonFile(typo); }, {"typo.json", "point"});

    const std::string units = write("units.json", R"({"units": "hu", "points": []})");
    expectInputError([&] { TransferFunction::fromJsonFile(units); }, {"units.json", "units"});

    const std::string empty = write("empty.json", R"({"points": []})");
    expectInputError([&] { TransferFunction::fromJsonFile(empty); }, {"empty.json", "points"});

    const std::string preset = write("preset.json", R"({"preset": "bone"})");
    expectInputError([&] { TransferFunction::fromJsonFile(preset); },
                     {"preset.json", "bone", "ct-bone"});

    expectInputError([] { TransferFunction::fromSpec("no-such-preset"); },
                     {"no-such-preset", "grey-ramp", "ct-bone", "iso-peak", "ml-iso"});
}

// The classification table from kept samples (the renderers' per-frame form, on threads) is the
// table built from the transfer function, bit for bit, with the same interval answers.
TEST(ClassificationLut, FromSamplesEqualsFromTransferFunction) {
    const TransferFunction tf({{0.0, 0.1, 0.2, 0.3, 0.0},
                               {0.25, 0.9, 0.5, 0.1, 0.0},
                               {0.5, 0.2, 0.8, 0.4, 0.7},
                               {0.75, 0.6, 0.1, 0.9, 1.0},
                               {1.0, 0.3, 0.3, 0.3, 0.2}});
    const ClassificationLut::Samples samples = ClassificationLut::sample(tf);
    for (const double d : {0.3, 1.0, 1.73, 4.0})
        for (const int threads : {1, 2, 3}) {
            const ClassificationLut a(tf, d), b(samples, d, threads);
            EXPECT_TRUE(a.table() == b.table()) << d << " " << threads;
            EXPECT_EQ(a.visibleLo(), b.visibleLo());
            EXPECT_EQ(a.visibleHi(), b.visibleHi());
            for (const float lo : {0.0f, 0.1f, 0.24f, 0.3f, 0.9f})
                EXPECT_EQ(a.transparent(lo, lo + 0.05f), b.transparent(lo, lo + 0.05f));
        }
    // The opacity correction is there: a longer distance, a larger opacity.
    const ClassificationLut shortStep(samples, 0.5), longStep(samples, 2.0);
    EXPECT_GT(longStep.table()[std::size_t(2048) * 4 + 3], shortStep.table()[2048 * 4 + 3]);
}

// The per-frame opacity correction by exp(distance log(1 - a)) against its definition
// 1 - (1 - a)^distance (std::pow), premultiplied colour included: within one float ulp per
// channel on every entry of two transfer functions at six distances (with Debian 12's glibc
// all 196608 values are equal).
TEST(ClassificationLut, OpacityCorrectionMatchesPowDefinition) {
    const TransferFunction ramp({{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 1.0}});
    const TransferFunction bands({{0.0, 0.1, 0.2, 0.3, 0.0},
                                  {0.25, 0.9, 0.5, 0.1, 0.0},
                                  {0.5, 0.2, 0.8, 0.4, 0.7},
                                  {0.75, 0.6, 0.1, 0.9, 1.0},
                                  {1.0, 0.3, 0.3, 0.3, 0.2}});
    for (const TransferFunction* tf : {&ramp, &bands})
        for (const double d : {0.3, 0.77, 1.0, 1.41421356, 1.73, 4.0}) {
            const ClassificationLut lut(*tf, d);
            for (int i = 0; i < ClassificationLut::kEntries; ++i) {
                const auto c = tf->evaluate(double(i) / (ClassificationLut::kEntries - 1));
                const double a = std::clamp(c[3], 0.0, 1.0);
                const double ac = a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - a, d);
                const float want[4] = {float(c[0] * ac), float(c[1] * ac), float(c[2] * ac),
                                       float(ac)};
                for (int ch = 0; ch < 4; ++ch) {
                    const float got = lut.table()[std::size_t(i) * 4 + std::size_t(ch)];
                    EXPECT_LE(std::abs(got - want[ch]), std::nextafter(want[ch], 2.0f) - want[ch])
                        << "entry " << i << " channel " << ch << " distance " << d;
                }
            }
        }
}

// Issue 19 row 8: a number beyond double's range was an uncaught nlohmann out_of_range.
TEST_F(TransferFunctionFiles, Issue19NumberOverflowNamesTheFileAndField) {
    const std::string p = write("big.json", R"({"points": [{"x": 0, "rgb": [1, 1, 1], "alpha": 1},)"
                                            R"( {"x": 1, "rgb": [1, 1e400, 1], "alpha": 1}]})");
    expectInputError([&] { TransferFunction::fromJsonFile(p); },
                     {p + ": ", "points[1].rgb[1]", "1e400", "expected finite numbers"});
    expectInputError(
        [&] { TransferFunction::fromJsonText(R"({"points": [{"x": 1e400}]})", "t.json"); },
        {"t.json: ", "points[0].x", "1e400"});
}

// Issue 19 row 4: --tf /dev/zero read without end; non-regular and over-16-MiB files are
// refused before reading.
TEST_F(TransferFunctionFiles, Issue19DevZeroAndHugeFilesAreRefused) {
    expectInputError([&] { TransferFunction::fromJsonFile("/dev/zero"); },
                     {"/dev/zero: ", "not a regular file"});
    expectInputError([&] { TransferFunction::fromSpec("/dev/zero"); },
                     {"/dev/zero: ", "not a regular file"});
    const std::string p = path("huge.json");
    {
        std::ofstream f(p, std::ios::binary);
        f << "{\"points\": [";
        f << std::string((std::size_t(16) << 20) + 10, ' ');
        f << "]}";
    }
    expectInputError([&] { TransferFunction::fromJsonFile(p); }, {p + ": ", "at most 16 MiB"});
}
