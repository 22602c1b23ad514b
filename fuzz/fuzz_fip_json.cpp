/// libFuzzer target: resources/fip.json of a FIP tool FMU (fip/adapter/tool_config.h), read by the generic adapter at
/// fmi2Instantiate: variables, launch command, transport, time-outs. The loader reads `<resources>/fip.json`, so
/// the input is written there in a scratch directory.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "tool_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    adas::fuzz::write_scratch_file("fip.json", adas::fuzz::as_text(data, size));
    return adas::fuzz::reject_adas_errors([&] { (void)adas::fip::adapter::load_tool_config(adas::fuzz::scratch_dir()); });
}
