/// libFuzzer target: a VP platform file (JSON, vp/include/adas/vp/platform_config.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "adas/vp/platform_config.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return adas::fuzz::reject_adas_errors([&] {
        (void)adas::vp::parse_platform_config(std::string(adas::fuzz::as_text(data, size)), "fuzz/platform.json");
    });
}
