// TransferFunction::fromJsonText: the input is the JSON text, read against a normalized volume
// range [0, 1] and a CT-like data range [-1024, 3071] ("units": "data" maps through it); a
// transfer function that parses is evaluated across its range.
#include <string>

#include "fsw/transfer_function.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    for (const auto& range : {std::pair<double, double>{0.0, 1.0}, {-1024.0, 3071.0}}) {
        fsw::fuzz::expectFswErrorsOnly([&] {
            const fsw::TransferFunction tf =
                fsw::TransferFunction::fromJsonText(text, "fuzz.json", range.first, range.second);
            for (int i = -1; i <= 17; ++i) tf.evaluate(i / 16.0);
        });
    }
    return 0;
}
