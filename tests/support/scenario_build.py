"""Helpers of the python end-to-end tests (tests/determinism, tests/stress): the options naming this build's
adas-cosim, FMUs and firmware, the repo's scenarios and the SCD platform rewritten to use them, and adas-cosim run
with its output shown when it fails."""
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]


def add_build_options(ap):
    """--cosim, --fmu-dir and --firmware-dir, all required: CTest passes this build's."""
    ap.add_argument("--cosim", required=True, help="build/bin/adas-cosim")
    ap.add_argument("--fmu-dir", required=True, help="build/fmus")
    ap.add_argument("--firmware-dir", required=True, help="build/firmware")


def scenario_for_build(name, fmu_dir, dest_dir):
    """scenarios/<name>.ssd with its FMUs taken from fmu_dir, written into dest_dir; returns the new path."""
    ssd = (ROOT / "scenarios" / f"{name}.ssd").read_text()
    if "../build/fmus/" not in ssd:
        raise SystemExit(f"scenarios/{name}.ssd names no ../build/fmus/ FMU: the test no longer matches it")
    out = pathlib.Path(dest_dir) / f"{name}.ssd"
    out.write_text(ssd.replace("../build/fmus/", str(fmu_dir).rstrip("/") + "/"))
    return out


def scd_platform_for_build(firmware_dir, trace_dir, dest):
    """ecu_apps/sc/scd/platform.json with this build's firmware and its task traces in trace_dir, written to dest
    (under adas-cosim run the traces go into the run's --out whatever trace_dir is)."""
    return sc_platform_for_build("scd", firmware_dir, trace_dir, dest)


def sc_platform_for_build(sc, firmware_dir, trace_dir, dest):
    """ecu_apps/sc/<sc>/platform.json with this build's firmware and its task traces in trace_dir, written to dest."""
    platform = (ROOT / "ecu_apps" / "sc" / sc / "platform.json").read_text()
    platform = platform.replace("../../../build/firmware/", str(firmware_dir).rstrip("/") + "/")
    platform = platform.replace("../../../build/", str(trace_dir) + "/")
    pathlib.Path(dest).write_text(platform)
    return pathlib.Path(dest)


def run_cosim(cmd):
    """Runs adas-cosim from the repo root; prints the command and its output if it fails. True if it exited 0."""
    r = subprocess.run([str(c) for c in cmd], cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        print(" ".join(str(c) for c in cmd), r.stdout, r.stderr, sep="\n")
    return r.returncode == 0


def check(cond, what, failures):
    """Prints "ok" or "FAIL" and what was checked; a failure is added to `failures`."""
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        failures.append(what)
