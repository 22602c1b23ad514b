/// libFuzzer target: a manoeuvre file of the driver model (driver/include/adas/driver/manoeuvre.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "adas/driver/manoeuvre.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return adas::fuzz::reject_adas_errors([&] {
        (void)adas::driver::parse_manoeuvres(std::string(adas::fuzz::as_text(data, size)), "fuzz.manoeuvres");
    });
}
