/// libFuzzer target: an SSP parameter values file (.ssv), read through a fixed valid .ssd whose component binds it
/// (fmi_master/include/adas/ssp/system_structure.h). The input is written to params.ssv in a scratch directory.
#include <cstddef>
#include <cstdint>

#include "adas/ssp/system_structure.h"
#include "fuzz_support.h"

namespace {

constexpr const char* system_ssd = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="fuzz"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <ssd:System name="fuzz">
    <ssd:Elements>
      <ssd:Component name="a" source="a.fmu">
        <ssd:Connectors>
          <ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="params.ssv"/>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="b.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="params.ssv" prefix="b."/>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
</ssd:SystemStructureDescription>
)";

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const std::filesystem::path ssd = adas::fuzz::write_scratch_file("system.ssd", system_ssd);
    adas::fuzz::write_scratch_file("params.ssv", adas::fuzz::as_text(data, size));
    return adas::fuzz::reject_adas_errors([&] { (void)adas::ssp::load_system_structure(ssd); });
}
