// bench_traffic: the cost of the traffic simulation (SUMO plus the ego coupling) per simulated second and per step,
// against the number of vehicles (the city at scale 0.01, 0.1 and 1: about 50, 500 and 5000), at 20 ms and 100 ms
// steps, with libsumo (in-process) and libtraci (a sumo process over TraCI). The scripted ego drives its route in
// every run, so each step includes the ego's placement and the output queries. Prints JSON (and writes it to --out).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/traffic/traffic_simulation.h"
#include "ego_script.h"

using namespace adas;
using namespace adas::traffic;

namespace {

const std::filesystem::path nets = ADAS_BENCH_NETS_DIR;

struct config {
    backend_kind backend;
    double step_s;
    double scale;
};

nlohmann::json measure(const config& c, double warmup_s, double seconds)
{
    traffic_options o;
    o.sumocfg = nets / "city" / "city.sumocfg";
    o.sumo_home = ADAS_SUMO_HOME;
    o.backend = c.backend;
    o.scale = c.scale;
    o.step_length = from_seconds(c.step_s);
    traffic_simulation sim(o);
    ego_script ego(ego_path::load(nets / "city" / "city.ego_path.csv"), ego_script_params{});
    const auto h = o.step_length;
    const auto t_start = std::chrono::steady_clock::now();
    sim.start(at_seconds(0), {ego.x(), ego.y(), ego.yaw(), ego.speed()});
    const double start_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    auto step = [&](int k) {
        const auto& out = sim.outputs();
        ego.step(k * c.step_s, c.step_s, {out.leader_gap, out.leader_speed, out.tls_state, out.tls_dist});
        sim.step(h, {ego.x(), ego.y(), ego.yaw(), ego.speed()});
    };
    const int warm = static_cast<int>(warmup_s / c.step_s + 0.5), steps = static_cast<int>(seconds / c.step_s + 0.5);
    for (int k = 0; k < warm; ++k) step(k);
    long vehicle_sum = 0;
    int vmin = 1 << 30, vmax = 0;
    double worst = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
        const auto s0 = std::chrono::steady_clock::now();
        step(warm + k);
        worst = std::max(worst, std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count());
        const int v = sim.outputs().vehicles;
        vehicle_sum += v;
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j;
    j["backend"] = std::string(to_string(c.backend));
    j["step_s"] = c.step_s;
    j["scale"] = c.scale;
    j["vehicles_mean"] = static_cast<double>(vehicle_sum) / steps;
    j["vehicles_min"] = vmin;
    j["vehicles_max"] = vmax;
    j["steps"] = steps;
    j["simulated_s"] = steps * c.step_s;
    j["wall_s"] = wall;
    j["wall_per_simulated_s"] = wall / (steps * c.step_s);
    j["steps_per_s"] = steps / wall;
    j["ms_per_step"] = 1e3 * wall / steps;
    j["max_ms_per_step"] = 1e3 * worst;
    j["start_s"] = start_wall;
    j["teleports"] = sim.outputs().teleports;
    j["collisions"] = sim.outputs().collisions;
    return j;
}

template <class T, class F>
std::vector<T> list(const std::string& text, F parse)
{
    std::vector<T> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) out.push_back(parse(item));
    return out;
}

} // namespace

int main(int argc, char** argv)
{
    std::string out, backends = "libsumo,libtraci", scales = "0.01,0.1,1", steps = "0.02,0.1";
    double seconds = 10, warmup = 2;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
            return argv[++i];
        };
        if (a == "--out") out = value();
        else if (a == "--seconds") seconds = std::stod(value());
        else if (a == "--warmup") warmup = std::stod(value());
        else if (a == "--backends") backends = value();
        else if (a == "--scales") scales = value();
        else if (a == "--steps") steps = value();
        else {
            std::cout << "usage: bench_traffic [--seconds S] [--warmup S] [--backends libsumo,libtraci]\n"
                         "                     [--scales 0.01,0.1,1] [--steps 0.02,0.1] [--out FILE.json]\n"
                         "Wall time per simulated second and steps/s of the city's traffic (SUMO + ego) against the\n"
                         "vehicle count (scale 0.01, 0.1, 1: about 50, 500, 5000), the step and the backend.\n";
            return a == "--help" || a == "-h" ? 0 : 2;
        }
    }
    nlohmann::json results = nlohmann::json::array();
    for (auto b : list<backend_kind>(backends, [](const std::string& s) { return backend_from_string(s); }))
        for (double step : list<double>(steps, [](const std::string& s) { return std::stod(s); }))
            for (double scale : list<double>(scales, [](const std::string& s) { return std::stod(s); })) {
                const auto r = measure({b, step, scale}, warmup, seconds);
                std::fprintf(stderr, "%-8s step %5.3f s  scale %-5g %6.0f vehicles: %8.1f steps/s %8.2f ms/step  "
                                     "%6.3f s wall per simulated s\n",
                             r["backend"].get<std::string>().c_str(), step, scale, r["vehicles_mean"].get<double>(),
                             r["steps_per_s"].get<double>(), r["ms_per_step"].get<double>(),
                             r["wall_per_simulated_s"].get<double>());
                results.push_back(r);
            }
    nlohmann::json doc;
    doc["benchmark"] = "traffic";
    doc["network"] = "city";
    doc["host_cores"] = std::thread::hardware_concurrency();
    doc["simulated_s_per_run"] = seconds;
    doc["warmup_s"] = warmup;
    doc["results"] = results;
    std::cout << doc.dump(2) << "\n";
    if (!out.empty()) std::ofstream(out) << doc.dump(2) << "\n";
    return 0;
}
