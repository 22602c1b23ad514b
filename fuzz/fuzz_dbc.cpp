/// libFuzzer target: a CAN database (DBC, vp/include/adas/vp/dbc.h), then every signal of it packed into and
/// unpacked from a frame whose bytes come from the input. Invariant: writing back the raw bits just read leaves
/// the frame unchanged.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "adas/vp/dbc.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    namespace dbc = adas::vp::dbc;
    return adas::fuzz::reject_adas_errors([&] {
        const dbc::database db = dbc::parse(adas::fuzz::as_text(data, size), "fuzz.dbc");
        dbc::frame_data frame{};
        std::copy_n(data, std::min(size, frame.size()), frame.begin());
        for (const dbc::message& m : db.messages) {
            for (const dbc::signal& s : m.signals) {
                const std::uint64_t raw = dbc::extract_raw(s, frame);
                dbc::frame_data copy = frame;
                dbc::insert_raw(s, raw, copy);
                if (copy != frame) adas::fuzz::invariant_failed("insert_raw(extract_raw()) changed the frame");
                (void)s.physical_of(raw);
                (void)s.raw_of(s.initial_value());
                (void)s.occupied_bits();
                dbc::pack(s, dbc::unpack(s, frame), copy);
            }
        }
    });
}
