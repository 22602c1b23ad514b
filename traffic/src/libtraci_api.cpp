// sumo_api over libtraci: SUMO runs as a child process (sumo or sumo-gui) and is driven over a local TraCI socket.
#include <csignal>

#include <libsumo/libtraci.h>

#define SUMO_NS libtraci
#define SUMO_IMPL libtraci_api
#define SUMO_KIND libtraci
// libtraci keeps one current connection per process; each instance has its own label and selects it per call.
#define SUMO_SELECT(label) libtraci::Simulation::switchConnection(label)
// libtraci retries once a second while SUMO loads (about 1 s for the city at the stress level); a SUMO that quits on
// a bad configuration is only noticed when the retries run out, so keep them few.
#define SUMO_START_RETRIES 20
// TraCI writes to its socket with plain send(): a SUMO process that died (bad configuration, closed GUI) would
// kill the tool with SIGPIPE instead of giving an error.
#define SUMO_BEFORE_START() std::signal(SIGPIPE, SIG_IGN)
#define SUMO_IN_PROCESS 0
#include "sumo_api_impl.inc"

namespace adas::traffic::detail {
std::unique_ptr<sumo_api> make_libtraci_api() { return std::make_unique<libtraci_api>(); }
} // namespace adas::traffic::detail
