/// The fuzz tree's copy of adas::vp::sync_strategy_names(): the platform-file parser checks strategy names against
/// it, but the real one lives in vp/src/sync_strategy.cpp with the threads and vECUs that need the whole VP (SystemC,
/// libunicorn). tests/fuzz/test_corpus_replay.cpp checks in the gcc build that both lists are the same.
#include "adas/vp/sync_strategy.h"

namespace adas::vp {

std::vector<std::string> sync_strategy_names() { return {"per-vecu-threads", "single-thread", "adaptive"}; }

} // namespace adas::vp
