/// libFuzzer target: a drive log of the driver FMU's record/replay (driver/include/adas/driver/drive_log.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "adas/driver/drive_log.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return adas::fuzz::reject_adas_errors([&] {
        (void)adas::driver::parse_drive_log(std::string(adas::fuzz::as_text(data, size)), "fuzz.log");
    });
}
