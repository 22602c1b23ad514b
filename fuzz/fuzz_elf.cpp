/// libFuzzer target: the firmware ELF loader (vp/include/adas/vp/elf_loader.h) on arbitrary bytes. Invariant: a
/// loaded segment never holds more file bytes than its memory size.
#include <cstddef>
#include <cstdint>
#include <span>

#include "adas/vp/elf_loader.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    return adas::fuzz::reject_adas_errors([&] {
        const adas::vp::elf_image image = adas::vp::parse_elf(std::span<const std::uint8_t>(data, size), "fuzz.elf");
        for (const auto& seg : image.segments)
            if (seg.data.size() > seg.mem_size) adas::fuzz::invariant_failed("segment file image larger than memory size");
    });
}
