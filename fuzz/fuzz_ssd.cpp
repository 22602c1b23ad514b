/// libFuzzer target: an SSP system structure (.ssd, fmi_master/include/adas/ssp/system_structure.h). The loader reads
/// files only, so the input is written to system.ssd in a scratch directory that also holds a valid params.ssv
/// (a binding `source="params.ssv"` then reaches the .ssv reader too).
#include <cstddef>
#include <cstdint>

#include "adas/ssp/system_structure.h"
#include "fuzz_support.h"

namespace {

constexpr const char* params_ssv = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet version="1.0" name="params" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssv:Parameters>
    <ssv:Parameter name="a.k"><ssv:Real value="0.5"/></ssv:Parameter>
    <ssv:Parameter name="a.n"><ssv:Integer value="3"/></ssv:Parameter>
    <ssv:Parameter name="b.on"><ssv:Boolean value="true"/></ssv:Parameter>
    <ssv:Parameter name="b.s"><ssv:String value="x"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
)";

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const bool ssv_written = (adas::fuzz::write_scratch_file("params.ssv", params_ssv), true);
    (void)ssv_written;
    const auto ssd = adas::fuzz::write_scratch_file("system.ssd", adas::fuzz::as_text(data, size));
    return adas::fuzz::reject_adas_errors([&] {
        const adas::ssp::system_structure s = adas::ssp::load_system_structure(ssd);
        for (const auto& c : s.components)
            if (s.find(c.name) == nullptr) adas::fuzz::invariant_failed("a loaded component cannot be found by name");
    });
}
