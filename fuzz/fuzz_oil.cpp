/// libFuzzer target: an OSEK OIL file (ecu_apps/osek/tools/oil_gen/include/adas/osek/oil.h) through the whole
/// oil-gen pipeline: parse, validate, and generate the kernel tables.
#include <cstddef>
#include <cstdint>
#include <string>

#include "adas/osek/oil.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return adas::fuzz::reject_adas_errors([&] {
        const adas::osek::oil_file file = adas::osek::parse_oil(std::string(adas::fuzz::as_text(data, size)), "fuzz.oil");
        const adas::osek::oil_config config = adas::osek::validate(file);
        (void)adas::osek::generate(config);
    });
}
