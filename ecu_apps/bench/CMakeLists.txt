# Benchmark firmware (bench/vp). The VP runs bench_compute and bench_mixed for a fixed simulated time. For the
# qemu-system-arm reference, the time per instruction comes from the difference between a long and a _short
# run of the same program, which removes QEMU's start-up time (bench_mixed_long: QEMU stores are fast).
adas_add_firmware(bench_compute SOURCES bench_compute.c LIBRARIES bsp DEFINES ITERATIONS=100000000u)
adas_add_firmware(bench_compute_short SOURCES bench_compute.c LIBRARIES bsp DEFINES ITERATIONS=10000000u)
adas_add_firmware(bench_mixed SOURCES bench_mixed.c LIBRARIES bsp DEFINES ITERATIONS=200000u)
adas_add_firmware(bench_mixed_short SOURCES bench_mixed.c LIBRARIES bsp DEFINES ITERATIONS=20000u)
adas_add_firmware(bench_mixed_long SOURCES bench_mixed.c LIBRARIES bsp DEFINES ITERATIONS=2000000u)
adas_add_firmware(bench_idle SOURCES bench_idle.c LIBRARIES bsp)
adas_add_firmware(bench_mmio SOURCES bench_mmio.c LIBRARIES bsp)
# CAN ping-pong of tests/vp for bench_can: 1000 rounds, no per-round output.
adas_add_firmware(bench_can_ping SOURCES ../tests/can_ping.c LIBRARIES bsp DEFINES ROUNDS=1000 QUIET=1)
adas_add_firmware(bench_can_pong SOURCES ../tests/can_pong.c LIBRARIES bsp DEFINES ROUNDS=1000 QUIET=1)
