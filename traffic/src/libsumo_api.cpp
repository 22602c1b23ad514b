// sumo_api over libsumo: SUMO runs inside this process.
#include <libsumo/libsumo.h>

#define SUMO_NS libsumo
#define SUMO_IMPL libsumo_api
#define SUMO_KIND libsumo
#define SUMO_SELECT(label) ((void)(label))
#define SUMO_START_RETRIES ::libsumo::DEFAULT_NUM_RETRIES
#define SUMO_BEFORE_START() ((void)0)
#define SUMO_IN_PROCESS 1
#include "sumo_api_impl.inc"

namespace adas::traffic::detail {
std::unique_ptr<sumo_api> make_libsumo_api() { return std::make_unique<libsumo_api>(); }
} // namespace adas::traffic::detail
