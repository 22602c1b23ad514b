// bench_vehicle: the vehicle tool's own cost, without FIP: wall time per simulated second at 1 ms sub-steps for the
// car and the truck, on flat ground (dynamics only) and on the country net (plus the lane camera's ray casts after
// every communication step), with 2 ms communication steps (the scenarios' rate) and 20 ms (sensors read rarely).
// Prints JSON (and writes it to --out FILE); a table on stderr.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/vehicle/vehicle_simulation.h"

using namespace adas;
using namespace adas::vehicle;

namespace {

nlohmann::json measure(const std::string& vehicle, const std::string& net, sim_duration comm_step, double seconds)
{
    simulation_config c;
    c.vehicle = vehicle;
    c.net = net;
    if (!net.empty()) {
        c.start_edge = "main_e0";
        c.start_pos_m = 20;
    }
    c.start_speed_m_s = 15;
    c.start_gear = vehicle == "car" ? 3 : 4;
    vehicle_simulation sim(c);
    simulation_inputs in;
    in.gear_cmd = c.start_gear;
    const std::int64_t steps = static_cast<std::int64_t>(std::llround(seconds / to_seconds(comm_step)));
    const auto t0 = std::chrono::steady_clock::now();
    for (std::int64_t i = 0; i < steps; ++i) {
        // A gentle weave at part throttle: every part of the model works, the car stays on the road.
        const auto& o = sim.outputs();
        in.throttle = std::clamp(0.3 * (20.0 - o.speed_m_s) + 0.2, 0.0, 1.0);
        in.steer_driver_rad = net.empty() ? 0.02 * std::sin(0.5 * to_seconds(sim.elapsed()))
                                          : (o.lane.lane_d_left_m >= 0 && o.lane.lane_d_right_m >= 0
                                                 ? 0.05 * (o.lane.lane_d_left_m - o.lane.lane_d_right_m) + 0.5 * o.lane.veh_road_angle_rad
                                                 : 0.0);
        sim.set_inputs(in);
        sim.step(comm_step);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double simulated = to_seconds(sim.elapsed());
    nlohmann::json j;
    j["vehicle"] = vehicle;
    j["net"] = net.empty() ? "none" : std::filesystem::path(net).filename().string();
    j["sub_step_s"] = 0.001;
    j["comm_step_s"] = to_seconds(comm_step);
    j["simulated_s"] = simulated;
    j["wall_s"] = wall;
    j["wall_ms_per_simulated_s"] = 1e3 * wall / simulated;
    j["real_time_factor"] = wall / simulated;
    j["us_per_sub_step"] = 1e6 * wall / (simulated / 0.001);
    j["end_x_m"] = sim.outputs().x_m; // proof of work (and a sanity check)
    return j;
}

} // namespace

int main(int argc, char** argv)
{
    std::string out, net;
    double seconds = 60;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--seconds" && i + 1 < argc) seconds = std::stod(argv[++i]);
        else if (a == "--net" && i + 1 < argc) net = argv[++i];
        else {
            std::cout << "usage: bench_vehicle [--seconds S] [--net FILE.net.xml] [--out FILE.json]\n"
                         "Wall time per simulated second of the ODE vehicle (1 ms sub-steps), flat and on a net\n"
                         "(default: the country net of this build, build/sumo_nets/country/country.net.xml).\n";
            return a == "--help" || a == "-h" ? 0 : 2;
        }
    }
    if (net.empty()) {
        const std::string built = std::string(ADAS_BENCH_NET_DIR) + "/country/country.net.xml";
        if (std::filesystem::exists(built)) net = built;
        else std::fprintf(stderr, "bench_vehicle: %s not built, measuring flat ground only\n", built.c_str());
    }
    std::vector<std::string> nets = {""};
    if (!net.empty()) nets.push_back(net);
    nlohmann::json results = nlohmann::json::array();
    try {
        for (const std::string vehicle : {"car", "truck"})
            for (const auto& n : nets)
                for (auto step : {std::chrono::milliseconds(2), std::chrono::milliseconds(20)}) {
                    auto r = measure(vehicle, n, step, seconds);
                    std::fprintf(stderr, "%-6s %-18s comm %2d ms: %7.2f ms per simulated s (RTF %.4f), %5.2f us per 1 ms sub-step\n",
                                 vehicle.c_str(), r["net"].get<std::string>().c_str(), static_cast<int>(step.count()),
                                 r["wall_ms_per_simulated_s"].get<double>(), r["real_time_factor"].get<double>(),
                                 r["us_per_sub_step"].get<double>());
                    results.push_back(r);
                }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_vehicle: %s\n", e.what());
        return 1;
    }
    nlohmann::json doc;
    doc["benchmark"] = "vehicle";
    doc["host_cores"] = std::thread::hardware_concurrency();
    doc["results"] = results;
    std::cout << doc.dump(2) << "\n";
    if (!out.empty()) std::ofstream(out) << doc.dump(2) << "\n";
    return 0;
}
