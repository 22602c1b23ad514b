/// libFuzzer target: a vehicle preset (JSON, vehicle_dyn/include/adas/vehicle/vehicle_spec.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "adas/vehicle/vehicle_spec.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return adas::fuzz::reject_adas_errors([&] {
        (void)adas::vehicle::parse_vehicle_spec(std::string(adas::fuzz::as_text(data, size)), "fuzz/vehicle.json");
    });
}
