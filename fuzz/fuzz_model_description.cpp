/// libFuzzer target: modelDescription.xml of an FMU (fmi_master/include/adas/fmi/model_description.h), parsed and
/// validated from text as the FMU importer does after unzipping.
#include <cstddef>
#include <cstdint>

#include "adas/fmi/model_description.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return adas::fuzz::reject_adas_errors([&] {
        const adas::fmi::model_description md =
            adas::fmi::parse_model_description_text(adas::fuzz::as_text(data, size), "fuzz/modelDescription.xml");
        for (const auto& v : md.variables)
            if (md.find(v.name) == nullptr) adas::fuzz::invariant_failed("a parsed variable cannot be found by name");
    });
}
