// bench_master: the master's own cost per base step with 1, 4 and 16 trivial in-process FMUs (the `gain` test FMU),
// for Jacobi on 1 and 2 threads and for Gauss-Seidel. Prints JSON (and writes it to --out FILE).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "adas/master/execution.h"
#include "adas/ssp/system_structure.h"
#include "support/test_system.h"

using namespace adas;

namespace {

nlohmann::json measure(int fmus, const std::string& algorithm, unsigned threads, int steps)
{
    test::temp_dir dir;
    test::ssd_builder b;
    b.name = "bench";
    for (int i = 0; i < fmus; ++i) b.component("g" + std::to_string(i), "gain");
    // A ring of connections so every step really moves values between FMUs.
    for (int i = 0; i < fmus && fmus > 1; ++i)
        b.connect("g" + std::to_string(i) + ".y", "g" + std::to_string((i + 1) % fmus) + ".u");
    b.stop = 1e9;
    b.base_step = "0.001";
    auto sys = ssp::load_system_structure(b.write(dir));
    master::execution_options opt;
    opt.algorithm = algorithm;
    opt.threads = threads;
    master::execution ex(sys, opt);
    ex.initialize();
    for (int i = 0; i < steps / 10; ++i) ex.step(); // warm up
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) ex.step();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ex.terminate();
    nlohmann::json j;
    j["fmus"] = fmus;
    j["algorithm"] = algorithm;
    j["threads"] = threads;
    j["steps"] = steps;
    j["wall_s"] = wall;
    j["steps_per_s"] = steps / wall;
    j["us_per_step"] = 1e6 * wall / steps;
    j["us_per_fmu_step"] = 1e6 * wall / steps / fmus;
    return j;
}

} // namespace

int main(int argc, char** argv)
{
    std::string out;
    int steps = 200000;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--steps" && i + 1 < argc) steps = std::stoi(argv[++i]);
        else {
            std::cout << "usage: bench_master [--steps N] [--out FILE.json]\n"
                         "Master overhead per base step with 1, 4, 16 trivial in-process FMUs.\n";
            return a == "--help" || a == "-h" ? 0 : 2;
        }
    }
    nlohmann::json results = nlohmann::json::array();
    for (int n : {1, 4, 16}) {
        for (auto [alg, threads] : {std::pair{"jacobi", 1u}, std::pair{"jacobi", 2u}, std::pair{"gauss-seidel", 1u}}) {
            auto r = measure(n, alg, threads, steps);
            std::fprintf(stderr, "%2d FMUs %-12s %u thread(s): %10.0f steps/s  %7.3f us/step\n", n, alg, threads,
                         r["steps_per_s"].get<double>(), r["us_per_step"].get<double>());
            results.push_back(r);
        }
    }
    nlohmann::json doc;
    doc["benchmark"] = "master";
    doc["host_cores"] = std::thread::hardware_concurrency();
    doc["results"] = results;
    std::cout << doc.dump(2) << "\n";
    if (!out.empty()) std::ofstream(out) << doc.dump(2) << "\n";
    return 0;
}
