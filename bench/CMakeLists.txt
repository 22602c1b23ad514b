# Benchmarks: run on demand (scripts/bench.sh), never as tests. Each writes JSON.
add_subdirectory(master)
