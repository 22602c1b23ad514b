// fip-mass-tool: the FIP example tool, a controlled point mass (docs/examples-mass.md). A class and a variable
// list, nothing more: the stub library (adas/fip/tool.h) does the protocol, the adapter FMU does FMI.
#include <cstdint>
#include <string>

#include "adas/fip/in_process.h"
#include "adas/fip/tool.h"
#include "mass_dynamics.h"

namespace {

class mass_tool final : public adas::fip::tool {
public:
    mass_tool() : tool("mass") {}

    void declare(adas::fip::variables& v) override
    {
        v.bind("force", force_).input().unit("N").description("force pushing the mass along +x");
        v.bind("mass", mass_).parameter().unit("kg").description("the mass (must be positive)");
        v.bind("damping", damping_).parameter().unit("N.s/m").description("viscous damping coefficient");
        v.bind("x0", x0_).parameter().unit("m").description("position at the start");
        v.bind("v0", v0_).parameter().unit("m/s").description("velocity at the start");
        v.bind("position", state_.position).output().unit("m");
        v.bind("velocity", state_.velocity).output().unit("m/s");
        v.bind("steps", steps_).output().description("steps taken since the start");
        v.bind("moving", moving_).output().description("true while |velocity| >= 1e-6 m/s");
        v.bind("state", state_name_).output().description("rest, forward or backward");
    }

    // The start state follows the parameters, which are set before initialisation ends.
    void enter_initialization() override { start(); }
    void exit_initialization() override { start(); }

    void step(adas::sim_time, adas::sim_duration h) override
    {
        if (!(mass_ > 0))
            throw adas::error("mass must be positive, it is " + std::to_string(mass_) + " kg (set the parameter mass)");
        mass_step(&state_, force_, mass_, damping_, adas::to_seconds(h));
        ++steps_;
        update_flags();
    }

private:
    void start()
    {
        state_ = {x0_, v0_};
        steps_ = 0;
        update_flags();
    }
    void update_flags()
    {
        moving_ = mass_moving(&state_) != 0;
        state_name_ = mass_state_name(&state_);
    }

    double force_ = 0, mass_ = 1, damping_ = 0.5, x0_ = 0, v0_ = 0;
    mass_state state_{0, 0};
    std::int32_t steps_ = 0;
    bool moving_ = false;
    std::string state_name_ = "rest";
};

} // namespace

ADAS_FIP_TOOL_MODULE(mass_tool, "mass", 0)

int main(int argc, char** argv)
{
    mass_tool tool;
    return adas::fip::serve(tool, argc, argv);
}
