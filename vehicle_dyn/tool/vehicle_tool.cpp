// adas-vehicle-tool: the ODE ego vehicle as a FIP tool (build/fmus/vehicle.fmu through the generic adapter).
// Inputs and outputs are the vehicle row of DESIGN.md §4 plus a few extras; docs/vehicle.md lists them all.
// The vehicle, road and sensors are built when initialisation starts (the parameters are final then) and rebuilt
// at its end if a parameter changed in between.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "adas/fip/in_process.h"
#include "adas/fip/tool.h"
#include "adas/vehicle/vehicle_simulation.h"

namespace {

using namespace adas;
namespace veh = adas::vehicle;

class vehicle_tool final : public fip::tool {
public:
    vehicle_tool() : tool("vehicle") {}

    void declare(fip::variables& v) override
    {
        auto rebuild = [this] { dirty_ = true; };
        auto reweather = [this] {
            if (sim_) sim_->set_weather({precipitation_, visibility_});
        };
        // parameters
        v.bind("vehicle", vehicle_).parameter().on_set(rebuild).description("preset (car, truck) or path of a vehicle .json");
        v.bind("net", net_).parameter().on_set(rebuild).description("SUMO .net.xml path or net name (country, city); empty: flat ground, no lines");
        v.bind("start_edge", start_edge_).parameter().on_set(rebuild).description("start on this edge (empty: start_x/y/yaw)");
        v.bind("start_lane", start_lane_).parameter().on_set(rebuild).description("lane index on start_edge, 0 = rightmost");
        v.bind("start_pos", start_pos_).parameter().on_set(rebuild).unit("m").description("CG this far along the start lane");
        v.bind("start_x", start_x_).parameter().on_set(rebuild).unit("m");
        v.bind("start_y", start_y_).parameter().on_set(rebuild).unit("m");
        v.bind("start_yaw", start_yaw_).parameter().on_set(rebuild).unit("rad");
        v.bind("start_speed", start_speed_).parameter().on_set(rebuild).unit("m/s");
        v.bind("start_gear", start_gear_).parameter().on_set(rebuild).description("-1 R, 0 N, 1..n");
        v.bind("precipitation", precipitation_).parameter().on_set(reweather).unit("mm/h").description("rain rate: lowers the friction");
        v.bind("visibility", visibility_).parameter().on_set(reweather).unit("m").description("the lane camera sees no farther");
        v.bind("surface_friction", surface_friction_).parameter().on_set(rebuild).description("road surface relative to dry asphalt");
        v.bind("sub_step", sub_step_).parameter().on_set(rebuild).unit("s").description("internal step inside each FMU step");
        v.bind("wind_gust", dist_.wind_gust_n).parameter().on_set(rebuild).unit("N");
        v.bind("wind_gust_start", dist_.wind_gust_start_s).parameter().on_set(rebuild).unit("s");
        v.bind("wind_gust_duration", dist_.wind_gust_duration_s).parameter().on_set(rebuild).unit("s");
        v.bind("road_camber", dist_.road_camber_rad).parameter().on_set(rebuild).unit("rad");
        v.bind("split_friction_left", dist_.split_friction_left).parameter().on_set(rebuild);
        v.bind("split_friction_right", dist_.split_friction_right).parameter().on_set(rebuild);
        v.bind("split_friction_start", dist_.split_friction_start_s).parameter().on_set(rebuild).unit("s");
        v.bind("split_friction_duration", dist_.split_friction_duration_s).parameter().on_set(rebuild).unit("s");
        v.bind("trajectory", trajectory_).parameter().on_set(rebuild);
        v.bind("trajectory_vehicle", dist_.trajectory_vehicle).parameter().on_set(rebuild);
        // inputs
        v.bind("throttle", in_.throttle).input();
        v.bind("brake", in_.brake).input();
        v.bind("steer_driver", in_.steer_driver_rad).input().unit("rad").description("road-wheel angle, left positive");
        v.bind("steer_adas", in_.steer_adas_rad).input().unit("rad").description("road-wheel angle from the ADAS");
        v.bind("adas_steer_active", in_.adas_steer_active).input().description("true: steer_adas replaces steer_driver");
        v.bind("gear_cmd", gear_cmd_).input().on_set([this] { gear_cmd_given_ |= gear_cmd_ != 0; })
            .description("-1 R, 0 N, 1..n; 0 before any other value keeps start_gear");
        // outputs (DESIGN.md §4)
        v.bind("x", out_.x_m).output().unit("m");
        v.bind("y", out_.y_m).output().unit("m");
        v.bind("yaw", out_.yaw_rad).output().unit("rad");
        v.bind("speed", out_.speed_m_s).output().unit("m/s");
        v.bind("yaw_rate", out_.yaw_rate_rad_s).output().unit("rad/s");
        v.bind("engine_rpm", out_.engine_rpm).output().unit("1/min");
        v.bind("gear", gear_).output();
        v.bind("clutch_released", out_.clutch_released).output();
        v.bind("lane_d_left", out_.lane.lane_d_left_m).output().unit("m").description("-1: no line seen");
        v.bind("lane_d_right", out_.lane.lane_d_right_m).output().unit("m").description("-1: no line seen");
        v.bind("lane_width", out_.lane.lane_width_m).output().unit("m").description("-1: not both lines seen");
        v.bind("road_width", out_.lane.road_width_m).output().unit("m").description("-1: not both road edges seen");
        v.bind("veh_road_angle", out_.lane.veh_road_angle_rad).output().unit("rad").description("0 when road_angle_valid is false");
        v.bind("seg_rel_yaw", out_.lane.seg_rel_yaw_rad).output().unit("rad").description("0 when road_angle_valid is false");
        v.bind("lane_index", lane_index_).output().description("0 = rightmost lane; -1: right road edge not seen");
        // extras
        v.bind("road_angle_valid", out_.lane.road_angle_valid).output();
        v.bind("on_road", out_.lane.on_road).output();
        v.bind("front_x", out_.front_x_m).output().unit("m");
        v.bind("front_y", out_.front_y_m).output().unit("m");
        v.bind("accel_long", out_.accel_long_m_s2).output().unit("m/s2");
        v.bind("accel_lat", out_.accel_lat_m_s2).output().unit("m/s2");
        v.bind("steer_angle", out_.steer_rad).output().unit("rad");
        v.bind("clutch", out_.clutch).output();
        v.bind("gear_status", gear_status_).output().description("0 ok, 1 not a gear, 2 direction change at speed, 3 would over-rev");
        v.bind("mu", out_.mu).output();
        v.bind("pitch", out_.pitch_rad).output().unit("rad");
        v.bind("roll", out_.roll_rad).output().unit("rad");
        v.bind("z", out_.z_m).output().unit("m").description("CG height, net coordinates");
    }

    void instantiate(const fip::instance_info& info) override { resources_ = info.resource_dir; }

    void enter_initialization() override { build(); }

    void exit_initialization() override
    {
        if (dirty_ || !sim_) build();
    }

    void step(sim_time, sim_duration h) override
    {
        if (!sim_) throw adas::error("step before initialisation");
        // The adapter writes every input's start value (0) first: until another value arrives, gear_cmd 0 means
        // "no command yet", so an unconnected gear_cmd does not shift a start in gear to neutral.
        in_.gear_cmd = gear_cmd_given_ ? gear_cmd_ : start_gear_;
        sim_->set_inputs(in_);
        sim_->step(h);
        publish();
    }

    void reset() override
    {
        sim_.reset();
        set_defaults();
    }

private:
    /// The parameter and input defaults of the variable list (what reset() returns to).
    void set_defaults()
    {
        vehicle_ = "car";
        net_.clear();
        start_edge_.clear();
        start_lane_ = 0;
        start_pos_ = 10;
        start_x_ = start_y_ = start_yaw_ = start_speed_ = 0;
        start_gear_ = 0;
        precipitation_ = 0;
        visibility_ = 1000;
        surface_friction_ = 1;
        sub_step_ = 0.001;
        dist_ = veh::simulation_config{};
        trajectory_.clear();
        in_ = {};
        gear_cmd_ = 0;
        gear_cmd_given_ = false;
        dirty_ = true;
    }

    void build()
    {
        veh::simulation_config c = dist_; // the disturbances and the trajectory's vehicle; the rest below
        c.trajectory = trajectory_;
        c.vehicle = vehicle_;
        c.net = net_;
        c.start_edge = start_edge_;
        c.start_lane = start_lane_;
        c.start_pos_m = start_pos_;
        c.start_x_m = start_x_;
        c.start_y_m = start_y_;
        c.start_yaw_rad = start_yaw_;
        c.start_speed_m_s = start_speed_;
        c.start_gear = start_gear_;
        c.conditions = {precipitation_, visibility_};
        c.surface_friction = surface_friction_;
        c.sub_step = from_seconds(sub_step_);
        if (!resources_.empty()) c.search_dirs.push_back(resources_);
        sim_ = std::make_unique<veh::vehicle_simulation>(c, [this](const std::string& m) { log_warning(m); });
        dirty_ = false;
        log_info("vehicle " + sim_->spec().name + " from " + sim_->vehicle_file().string() +
                 (sim_->net_file().empty() ? std::string(", no net") : ", net " + sim_->net_file().string()));
        publish();
    }

    void publish()
    {
        out_ = sim_->outputs();
        gear_ = out_.gear;
        lane_index_ = out_.lane.lane_index;
        gear_status_ = out_.gear_status;
    }

    std::unique_ptr<veh::vehicle_simulation> sim_;
    std::filesystem::path resources_;
    bool dirty_ = true;
    // parameters
    std::string vehicle_ = "car", net_, start_edge_;
    std::int32_t start_lane_ = 0, start_gear_ = 0;
    double start_pos_ = 10, start_x_ = 0, start_y_ = 0, start_yaw_ = 0, start_speed_ = 0;
    double precipitation_ = 0, visibility_ = 1000, surface_friction_ = 1, sub_step_ = 0.001;
    veh::simulation_config dist_; ///< only its disturbance fields and trajectory_vehicle are used
    std::string trajectory_;
    // inputs
    veh::simulation_inputs in_;
    std::int32_t gear_cmd_ = 0;
    bool gear_cmd_given_ = false; ///< a gear_cmd other than 0 was received
    // outputs
    veh::simulation_outputs out_;
    std::int32_t gear_ = 0, lane_index_ = -1, gear_status_ = 0;
};

} // namespace

ADAS_FIP_TOOL_MODULE(vehicle_tool, "vehicle", 0)

int main(int argc, char** argv)
{
    vehicle_tool tool;
    return adas::fip::serve(tool, argc, argv);
}
