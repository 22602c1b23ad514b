#include "adas/traffic/sumo_api.h"

#include "adas/core/error.h"

namespace adas::traffic {

namespace detail {
std::unique_ptr<sumo_api> make_libsumo_api();
std::unique_ptr<sumo_api> make_libtraci_api();
} // namespace detail

std::string_view to_string(backend_kind k) noexcept
{
    return k == backend_kind::libsumo ? "libsumo" : "libtraci";
}

backend_kind backend_from_string(std::string_view text)
{
    if (text == "libsumo") return backend_kind::libsumo;
    if (text == "libtraci" || text == "traci") return backend_kind::libtraci;
    throw adas::error("unknown SUMO backend '" + std::string(text) +
                      "' (use libsumo: SUMO inside the tool, or libtraci: a sumo/sumo-gui process)");
}

std::unique_ptr<sumo_api> make_sumo_api(backend_kind kind)
{
    return kind == backend_kind::libsumo ? detail::make_libsumo_api() : detail::make_libtraci_api();
}

} // namespace adas::traffic
