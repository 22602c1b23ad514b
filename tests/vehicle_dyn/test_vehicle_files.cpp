// Vehicle files: the presets, finding them by name, and clear errors for bad files (file, field, what to do).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"
#include "support/test_system.h"
#include "vehicle_test_support.h"

using namespace adas;
using namespace adas::vehicle;
using nlohmann::json;

namespace {

json preset_json(const std::string& name)
{
    std::ifstream in(resolve_vehicle_file(name));
    return json::parse(in);
}

/// The message of the adas::error that loading `doc` (written to a temporary file) throws.
std::string error_of(const json& doc)
{
    adas::test::temp_dir dir;
    const auto file = dir / "bad_vehicle.json";
    std::ofstream(file) << doc.dump(2);
    try {
        load_vehicle_spec(file);
    } catch (const adas::error& e) {
        return e.what();
    }
    return "(no error)";
}

json car_with(const std::function<void(json&)>& change)
{
    json j = preset_json("car");
    change(j);
    return j;
}

} // namespace

TEST(VehicleFiles, PresetsLoadByName)
{
    const auto car = load_vehicle_spec(resolve_vehicle_file("car"));
    EXPECT_EQ(car.name, "car");
    EXPECT_EQ(car.forward_gears(), 6);
    EXPECT_EQ(car.driven, driven_axle::front);
    EXPECT_DOUBLE_EQ(car.mass_kg, 1350);
    const auto truck = load_vehicle_spec(resolve_vehicle_file("truck"));
    EXPECT_EQ(truck.name, "truck");
    EXPECT_EQ(truck.driven, driven_axle::rear);
    EXPECT_EQ(truck.sumo_vclass, "truck");
    ASSERT_TRUE(truck.max_speed_m_s.has_value());
    EXPECT_GT(truck.mass_kg, 5 * car.mass_kg);
    // Found in the build tree (copied there), not only in the sources.
    EXPECT_NE(resolve_vehicle_file("car").string().find("share/adas/vehicles"), std::string::npos);
}

TEST(VehicleFiles, PathsAndSearchDirectories)
{
    adas::test::temp_dir dir;
    json j = preset_json("car");
    j["name"] = "heavy_car";
    j["body"]["mass_kg"] = 1800;
    std::ofstream(dir / "heavy_car.json") << j.dump();
    EXPECT_EQ(load_vehicle_spec(resolve_vehicle_file((dir / "heavy_car.json").string())).mass_kg, 1800);
    // A preset name is also looked up in extra directories (the FMU's resources/).
    EXPECT_EQ(resolve_vehicle_file("heavy_car", {dir.path()}), dir / "heavy_car.json");
    try {
        resolve_vehicle_file("bus");
        FAIL();
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("vehicle preset 'bus' not found"), std::string::npos) << m;
        EXPECT_NE(m.find("bus.json"), std::string::npos) << m; // says where it looked
        EXPECT_NE(m.find("car"), std::string::npos) << m;      // and what exists
    }
    EXPECT_THROW(resolve_vehicle_file("/nonexistent/x.json"), adas::error);
}

TEST(VehicleFiles, SyntaxErrorsGiveFileAndLine)
{
    adas::test::temp_dir dir;
    std::ofstream(dir / "syntax.json") << "{\n  \"name\": \"x\",\n  \"body\": {,\n}\n";
    try {
        load_vehicle_spec(dir / "syntax.json");
        FAIL();
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("syntax.json:3:"), std::string::npos) << m;
        EXPECT_NE(m.find("not valid JSON"), std::string::npos) << m;
    }
}

// Found by fuzz_vehicle_json (docs/fuzzing.md): a number beyond double's range made nlohmann::json throw its
// out_of_range, which escaped the parser instead of an adas::error.
TEST(VehicleFiles, ANumberTooLargeForADoubleIsAnErrorWithItsLine)
{
    try {
        parse_vehicle_spec("{\n  \"name\": \"x\",\n  \"mass_kg\": -2e999\n}\n", "big.json");
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_STREQ(e.what(), "big.json:3: not valid JSON: [json.exception.out_of_range.406] number overflow parsing "
                               "'-2e999' (numbers must fit a double)");
    }
}

TEST(VehicleFiles, BadFieldsAreNamed)
{
    auto expect = [](const json& doc, const std::string& field, const std::string& what) {
        const std::string m = error_of(doc);
        SCOPED_TRACE(field);
        EXPECT_NE(m.find("bad_vehicle.json: " + field + ":"), std::string::npos) << m;
        EXPECT_NE(m.find(what), std::string::npos) << m;
        EXPECT_NE(m.find("("), std::string::npos) << "says what to do: " << m;
    };
    expect(car_with([](json& j) { j["body"].erase("mass_kg"); }), "body.mass_kg", "is missing");
    expect(car_with([](json& j) { j["body"]["mass_kg"] = "heavy"; }), "body.mass_kg", "must be a number");
    expect(car_with([](json& j) { j["body"]["mass_kg"] = -5; }), "body.mass_kg", "out of range");
    expect(car_with([](json& j) { j["tyres"]["mu_dri"] = 1.0; }), "tyres.mu_dri", "is not a known field");
    expect(car_with([](json& j) { j["axles"]["driven"] = "middle"; }), "axles.driven", "is not an axle");
    expect(car_with([](json& j) { j["axles"]["cg_to_front_axle_m"] = 3.0; }), "axles.cg_to_front_axle_m", "wheelbase");
    expect(car_with([](json& j) { j["engine"]["torque_curve"][2]["rpm"] = 1000; }), "engine.torque_curve[2].rpm",
           "is not above the previous point");
    expect(car_with([](json& j) { 
        j["engine"]["torque_curve"].erase(8);
        j["engine"]["torque_curve"].erase(7);
    }), "engine.torque_curve", "rev_limit_rpm");
    expect(car_with([](json& j) { j["gearbox"]["forward_ratios"][3] = 2.5; }), "gearbox.forward_ratios[3]", "not below gear 3");
    expect(car_with([](json& j) { j["gearbox"]["forward_ratios"] = json::array({3, 2, 1.5, 1.2, 1, 0.9, 0.8}); }),
           "gearbox.forward_ratios", "has 7 entries");
    expect(car_with([](json& j) { j["clutch"]["launch_rpm"] = 500; }), "clutch.launch_rpm", "outside idle_rpm");
    expect(car_with([](json& j) { j["tyres"]["shape_c"] = 2.5; }), "tyres.shape_c", "out of range");
}

TEST(VehicleFiles, SuspensionThatCannotCarryTheLoadIsRefused)
{
    adas::test::temp_dir dir;
    const auto file = dir / "soft.json";
    std::ofstream(file) << car_with([](json& j) { j["suspension"]["spring_n_per_m"] = 5000; }).dump();
    simulation_config c;
    c.vehicle = file.string();
    try {
        vehicle_simulation sim(c);
        FAIL();
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("soft.json: suspension.spring_n_per_m"), std::string::npos) << m;
        EXPECT_NE(m.find("stiffen the spring"), std::string::npos) << m;
    }
}

TEST(VehicleFiles, AModifiedVehicleDrivesDifferently)
{
    // Component dimensions are configurable: a heavier car accelerates more slowly.
    adas::test::temp_dir dir;
    std::ofstream(dir / "heavy.json") << car_with([](json& j) {
        j["body"]["mass_kg"] = 2700;
        j["suspension"]["spring_n_per_m"] = 70000;
    }).dump();
    auto speed_after = [](const std::string& vehicle) {
        vehicle_simulation sim(vehicle::test::flat(vehicle, 10, 2));
        vehicle::test::run(sim, 3, [](simulation_inputs& in) {
            in.gear_cmd = 2;
            in.throttle = 1;
        });
        return sim.outputs().speed_m_s;
    };
    const double normal = speed_after("car"), heavy = speed_after((dir / "heavy.json").string());
    EXPECT_LT(heavy - 10, 0.6 * (normal - 10));
}
