// adas-traffic-tool: the SUMO traffic tool behind traffic.fmu (docs/traffic.md). A FIP tool class binding the
// variables of traffic.json to a traffic_simulation; SUMO starts when initialisation ends, because only then are
// the parameters and the ego's first pose known.
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "adas/fip/in_process.h"
#include "adas/fip/tool.h"
#include "adas/traffic/traffic_simulation.h"

namespace {

using namespace adas;
using namespace adas::traffic;

std::vector<std::string> split_words(const std::string& text)
{
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

class traffic_tool final : public fip::tool {
public:
    traffic_tool() : tool("traffic") {}

    void declare(fip::variables& v) override
    {
        v.bind("sumocfg", p_.sumocfg).parameter().description("built-in network (city, country) or a .sumocfg path");
        v.bind("seed", p_.seed).parameter().description("SUMO random seed");
        v.bind("step_length", p_.step_length).parameter().unit("s").description("SUMO step");
        v.bind("scale", p_.scale).parameter().description("fraction of the stress demand (0.1 normal)");
        v.bind("backend", p_.backend).parameter().description("libsumo or libtraci");
        v.bind("gui", p_.gui).parameter().description("run sumo-gui through libtraci");
        v.bind("ego_route", p_.ego_route).parameter().description("edges of the ego's route; empty: route 'ego'");
        v.bind("ego_front_offset", p_.ego_front_offset).parameter().unit("m");
        v.bind("keep_route", p_.keep_route).parameter().description("moveToXY keepRoute");
        v.bind("leader_range", p_.leader_range).parameter().unit("m");
        v.bind("sumo_args", p_.sumo_args).parameter().description("more SUMO options");
        v.bind("vehicle_states_period", p_.vehicle_states_period).parameter().unit("s")
            .description("how often vehicle_states and tls_states are refreshed; 0 never (the live view sets it)");

        v.bind("ego_x", ego_.x).input().unit("m");
        v.bind("ego_y", ego_.y).input().unit("m");
        v.bind("ego_yaw", ego_.yaw).input().unit("rad");
        v.bind("ego_speed", ego_.speed).input().unit("m/s");

        v.bind("leader_gap", out_.leader_gap).output().unit("m");
        v.bind("leader_speed", out_.leader_speed).output().unit("m/s");
        v.bind("speed_limit", out_.speed_limit).output().unit("m/s");
        v.bind("tls_state", out_.tls_state).output();
        v.bind("tls_dist", out_.tls_dist).output().unit("m");
        v.bind("vehicles", out_.vehicles).output();
        v.bind("collisions", out_.collisions).output();
        v.bind("teleports", out_.teleports).output();
        v.bind("mean_speed", out_.mean_speed).output().unit("m/s");
        v.bind("ego_collisions", out_.ego_collisions).output();
        v.bind("route_left", out_.route_left).output().unit("m");
        v.bind("yield_dist", out_.yield_dist).output().unit("m");
        v.bind("vehicle_states", vehicle_states_).local().description("background vehicles for the live view");
        v.bind("tls_states", tls_states_).local().description("every traffic light's state for the live view");
    }

    void instantiate(const fip::instance_info& info) override { resource_dir_ = info.resource_dir; }

    void exit_initialization() override
    {
        traffic_options o;
        std::vector<std::filesystem::path> search;
        if (!resource_dir_.empty()) search.push_back(resource_dir_);
        search.emplace_back(ADAS_SUMO_NETS_DIR);
        o.sumocfg = resolve_sumocfg(p_.sumocfg, search);
        o.seed = p_.seed;
        if (!(p_.step_length > 0))
            throw adas::error("step_length " + std::to_string(p_.step_length) + " s must be positive (e.g. 0.02)");
        o.step_length = from_seconds(p_.step_length);
        // -1: the built-in networks' demand is the stress demand (a tenth is normal traffic); anyone else's is kept
        const bool built_in = p_.sumocfg.find('/') == std::string::npos && !p_.sumocfg.ends_with(".sumocfg");
        scale_ = p_.scale < 0 && p_.scale > -1.5 ? (built_in ? 0.1 : 1.0) : p_.scale;
        built_in_ = built_in;
        if (p_.scale < 0 && !(p_.scale > -1.5))
            throw adas::error("scale " + std::to_string(p_.scale) + " is negative (give the fraction of the demand, "
                              "e.g. 1 as it is, 0.1 a tenth; or -1 for the default)");
        o.scale = scale_;
        o.backend = backend_from_string(p_.backend);
        o.gui = p_.gui;
        o.ego_route = split_words(p_.ego_route);
        o.ego_front_offset = p_.ego_front_offset;
        o.keep_route = p_.keep_route;
        o.leader_range = p_.leader_range;
        o.extra_args = split_words(p_.sumo_args);
        o.sumo_home = ADAS_SUMO_HOME;
        sim_ = std::make_unique<traffic_simulation>(std::move(o));
        sim_->start(time(), ego_);
        out_ = sim_->outputs();
        refresh_vehicle_states(time(), true);
        std::ostringstream what;
        what << "SUMO started: " << sim_->config().file.string() << ", " << to_string(sim_->options().backend)
             << ", seed " << p_.seed << ", scale " << scale_ << ", step " << p_.step_length << " s";
        log_info(what.str());
        // What changes a configuration from elsewhere is said as a warning, so that it shows without --fmu-log.
        for (const auto& note : sim_->notes()) log_warning(note);
        if (scale_ != 1.0) {
            const std::string scaled = "the demand of " + sim_->config().file.string() + " is scaled by " +
                                       number(scale_) + " (traffic.scale; 1 keeps it as it is)";
            if (built_in_) log_info(scaled);
            else log_warning(scaled);
        }
    }

    void step(sim_time, sim_duration h) override
    {
        sim_->step(h, ego_);
        out_ = sim_->outputs();
        refresh_vehicle_states(time(), false);
    }

    void terminate() override
    {
        if (!sim_) return;
        // The run's totals, for the master's log (the same values are the last row of results.csv).
        std::string summary = "SUMO summary: " + std::to_string(out_.teleports) + " teleports, " +
                              std::to_string(out_.collisions) + " collisions (" +
                              std::to_string(out_.ego_collisions) + " of the ego), " + std::to_string(out_.vehicles) +
                              " vehicles at the end, at most " + std::to_string(sim_->peak_vehicles()) +
                              " at once (demand scale " + number(scale_) + ")";
        if (sim_->ego_reinsertions() > 0)
            summary += ", ego re-added " + std::to_string(sim_->ego_reinsertions()) + " times";
        if (out_.teleports > 0 || out_.collisions > 0 || (!built_in_ && scale_ != 1.0)) log_warning(summary);
        else log_info(summary);
        sim_->close();
    }

    /// Back to the state after instantiation: SUMO closed, every variable at its start value.
    void reset() override
    {
        sim_.reset();
        p_ = parameters{};
        ego_ = ego_input{};
        out_ = traffic_outputs{};
        vehicle_states_.clear();
        tls_states_.clear();
        next_states_ = {};
    }

private:
    /// The live view's lists of vehicles and traffic lights, rebuilt only every vehicle_states_period (they cost
    /// SUMO calls per vehicle and per light).
    void refresh_vehicle_states(sim_time now, bool first)
    {
        if (!(p_.vehicle_states_period > 0) || (!first && now < next_states_)) return;
        vehicle_states_ = sim_->vehicle_states();
        tls_states_ = sim_->tls_states();
        next_states_ = now + from_seconds(p_.vehicle_states_period);
    }

    static std::string number(double v)
    {
        std::ostringstream s;
        s << v;
        return s.str();
    }

    std::filesystem::path resource_dir_;
    std::unique_ptr<traffic_simulation> sim_;
    double scale_ = 1.0;     ///< the scale in use (the parameter's -1 resolved)
    bool built_in_ = false;  ///< sumocfg names a built-in network (city, country)

    /// The parameters with their start values (traffic.json says the same).
    struct parameters {
        std::string sumocfg = "city";
        std::int32_t seed = 42;
        double step_length = 0.02;
        double scale = -1;
        std::string backend = "libsumo";
        bool gui = false;
        std::string ego_route;
        double ego_front_offset = 0;
        std::int32_t keep_route = 2;
        double leader_range = 250;
        std::string sumo_args;
        double vehicle_states_period = 0;
    } p_;
    std::string vehicle_states_;
    std::string tls_states_;
    sim_time next_states_{};

    ego_input ego_;
    traffic_outputs out_;
};

} // namespace

// libsumo holds one simulation per process.
ADAS_FIP_TOOL_MODULE(traffic_tool, "traffic", 1)

int main(int argc, char** argv)
{
    traffic_tool tool;
    return adas::fip::serve(tool, argc, argv);
}
