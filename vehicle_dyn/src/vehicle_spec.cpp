#include "adas/vehicle/vehicle_spec.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"
#include "adas/core/line_index.h"

namespace adas::vehicle {

namespace {

using nlohmann::json;

std::string number_text(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

/// Reads one JSON object strictly: every field it is asked for is checked for type and range, and finish() rejects
/// the fields nobody asked for (a misspelt key must not silently fall back to a default).
class object_reader {
public:
    object_reader(const json& obj, std::string path, const std::string& file) : obj_(obj), path_(std::move(path)), file_(file)
    {
        if (!obj_.is_object()) fail(path_, "must be an object { ... }", "see docs/vehicle.md \"Vehicle files\"");
    }

    [[noreturn]] void fail(const std::string& field, const std::string& what, const std::string& todo) const
    {
        throw adas::error(file_ + ": " + (field.empty() ? std::string("top level") : field) + ": " + what + " (" + todo + ")");
    }

    std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    bool has(const std::string& key) const { return obj_.contains(key); }
    /// Marks an optional key as known without reading it.
    void allow(const std::string& key) { seen_.insert(key); }

    const json& get(const std::string& key)
    {
        seen_.insert(key);
        if (!obj_.contains(key)) fail(field(key), "is missing", "add it; see vehicle_dyn/vehicles/car.json for an example");
        return obj_.at(key);
    }

    double number(const std::string& key, double min, double max, bool min_exclusive = false)
    {
        const json& v = get(key);
        if (!v.is_number()) fail(field(key), "must be a number, not " + std::string(v.type_name()), "write e.g. " + field(key) + ": 1.5");
        return check_range(key, v.get<double>(), min, max, min_exclusive);
    }

    double number_or(const std::string& key, double fallback, double min, double max, bool min_exclusive = false)
    {
        if (!has(key)) {
            seen_.insert(key);
            return fallback;
        }
        return number(key, min, max, min_exclusive);
    }

    double check_range(const std::string& key, double x, double min, double max, bool min_exclusive) const
    {
        if (!std::isfinite(x) || x < min || x > max || (min_exclusive && x == min)) {
            const std::string lo = (min_exclusive ? "> " : ">= ") + number_text(min);
            fail(field(key), number_text(x) + " is out of range", "use a value " + lo + " and <= " + number_text(max));
        }
        return x;
    }

    std::string text(const std::string& key)
    {
        const json& v = get(key);
        if (!v.is_string()) fail(field(key), "must be a string", "write it in quotes");
        return v.get<std::string>();
    }

    std::string text_or(const std::string& key, const std::string& fallback)
    {
        if (!has(key)) {
            seen_.insert(key);
            return fallback;
        }
        return text(key);
    }

    object_reader object(const std::string& key) { return object_reader(get(key), field(key), file_); }

    const json& array(const std::string& key, std::size_t min_size, std::size_t max_size)
    {
        const json& v = get(key);
        if (!v.is_array()) fail(field(key), "must be an array [ ... ]", "see vehicle_dyn/vehicles/car.json");
        if (v.size() < min_size || v.size() > max_size)
            fail(field(key), "has " + std::to_string(v.size()) + " entries",
                 "give " + std::to_string(min_size) + " to " + std::to_string(max_size));
        return v;
    }

    /// Rejects unknown keys; call after reading everything.
    void finish() const
    {
        for (const auto& [key, value] : obj_.items()) {
            (void)value;
            if (seen_.count(key)) continue;
            std::string known;
            for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
            fail(field(key), "is not a known field", "check the spelling; known here: " + known);
        }
    }

private:
    const json& obj_;
    std::string path_;
    const std::string& file_;
    std::set<std::string> seen_;
};

constexpr double inf = 1e300;

vehicle_spec read_spec(const json& doc, const std::filesystem::path& origin)
{
    const std::string file = origin.string();
    vehicle_spec s;
    s.file = origin;
    object_reader top(doc, "", file);
    s.name = top.text("name");
    s.description = top.text_or("description", "");
    s.sumo_vclass = top.text_or("sumo_vclass", "passenger");

    {
        auto b = top.object("body");
        s.mass_kg = b.number("mass_kg", 0, 1e6, true);
        auto in = b.object("inertia_kg_m2");
        s.inertia_roll_kg_m2 = in.number("roll", 0, 1e8, true);
        s.inertia_pitch_kg_m2 = in.number("pitch", 0, 1e8, true);
        s.inertia_yaw_kg_m2 = in.number("yaw", 0, 1e8, true);
        in.finish();
        s.length_m = b.number("length_m", 0, 50, true);
        s.width_m = b.number("width_m", 0, 5, true);
        s.height_m = b.number("height_m", 0, 6, true);
        s.cg_height_m = b.number("cg_height_m", 0, 5, true);
        s.front_overhang_m = b.number("front_overhang_m", 0, 10);
        s.drag_coefficient = b.number("drag_coefficient", 0, 3);
        s.frontal_area_m2 = b.number("frontal_area_m2", 0, 30);
        b.finish();
    }
    {
        auto a = top.object("axles");
        s.wheelbase_m = a.number("wheelbase_m", 0, 20, true);
        s.cg_to_front_axle_m = a.number("cg_to_front_axle_m", 0, 20, true);
        if (s.cg_to_front_axle_m >= s.wheelbase_m)
            a.fail(a.field("cg_to_front_axle_m"), number_text(s.cg_to_front_axle_m) + " is not less than wheelbase_m " +
                   number_text(s.wheelbase_m), "the centre of gravity must lie between the axles");
        s.track_front_m = a.number("track_front_m", 0, 5, true);
        s.track_rear_m = a.number("track_rear_m", 0, 5, true);
        const std::string d = a.text("driven");
        if (d == "front") s.driven = driven_axle::front;
        else if (d == "rear") s.driven = driven_axle::rear;
        else a.fail(a.field("driven"), "\"" + d + "\" is not an axle", "write \"front\" or \"rear\"");
        a.finish();
    }
    {
        auto su = top.object("suspension");
        s.spring_n_per_m = su.number("spring_n_per_m", 0, 1e8, true);
        s.damper_n_s_per_m = su.number("damper_n_s_per_m", 0, 1e7);
        s.travel_m = su.number("travel_m", 0.01, 2);
        s.anti_roll_n_per_m = su.number_or("anti_roll_n_per_m", 0, 0, 1e8);
        su.finish();
    }
    {
        auto st = top.object("steering");
        s.max_steer_rad = st.number("max_angle_rad", 0, 1.2, true);
        s.max_steer_rate_rad_s = st.number("max_rate_rad_s", 0, 100, true);
        s.ackermann = st.number_or("ackermann", 1.0, 0, 1);
        st.finish();
    }
    {
        auto br = top.object("brakes");
        s.max_brake_torque_nm = br.number("max_torque_nm", 0, 1e7);
        s.brake_front_share = br.number("front_share", 0, 1);
        br.finish();
    }
    if (top.has("max_speed_m_s")) s.max_speed_m_s = top.number("max_speed_m_s", 0, 200, true);
    top.allow("max_speed_m_s");
    {
        auto t = top.object("tyres");
        s.tyre.radius_m = t.number("radius_m", 0.05, 3);
        s.tyre.wheel_inertia_kg_m2 = t.number("wheel_inertia_kg_m2", 0, 1e3, true);
        s.tyre.mu_dry = t.number("mu_dry", 0, 3, true);
        s.tyre.load_sensitivity = t.number_or("load_sensitivity", 0.1, 0, 0.5);
        s.tyre.peak_slip_ratio = t.number("peak_slip_ratio", 0.005, 1);
        s.tyre.peak_slip_angle_rad = t.number("peak_slip_angle_rad", 0.005, 0.7);
        s.tyre.shape_c = t.number("shape_c", 1.0, 2.0, true);
        if (s.tyre.shape_c >= 2.0) t.fail(t.field("shape_c"), "must be below 2", "typical values are 1.3 .. 1.7");
        s.tyre.curvature_e = t.number("curvature_e", -5, 0.95);
        s.tyre.rolling_resistance = t.number("rolling_resistance", 0, 0.2);
        s.tyre.low_speed_m_s = t.number_or("low_speed_m_s", 0.5, 0.05, 5);
        t.finish();
    }
    {
        auto e = top.object("engine");
        s.engine.idle_rpm = e.number("idle_rpm", 100, 5000);
        s.engine.rev_limit_rpm = e.number("rev_limit_rpm", 200, 30000);
        if (s.engine.rev_limit_rpm <= s.engine.idle_rpm * 1.2)
            e.fail(e.field("rev_limit_rpm"), number_text(s.engine.rev_limit_rpm) + " is too close to idle_rpm " +
                   number_text(s.engine.idle_rpm), "the rev limit must be well above idle");
        s.engine.inertia_kg_m2 = e.number("inertia_kg_m2", 0, 100, true);
        s.engine.drag_idle_nm = e.number("drag_idle_nm", 0, 1e5);
        s.engine.drag_rev_limit_nm = e.number("drag_rev_limit_nm", 0, 1e5);
        const json& curve = e.array("torque_curve", 2, 100);
        for (std::size_t i = 0; i < curve.size(); ++i) {
            const std::string where = e.field("torque_curve") + "[" + std::to_string(i) + "]";
            object_reader p(curve[i], where, file);
            torque_point tp;
            tp.rpm = p.number("rpm", 0, 30000);
            tp.torque_nm = p.number("torque_nm", 0, 1e5);
            p.finish();
            if (!s.engine.torque_curve.empty() && tp.rpm <= s.engine.torque_curve.back().rpm)
                p.fail(where + ".rpm", number_text(tp.rpm) + " is not above the previous point's " +
                       number_text(s.engine.torque_curve.back().rpm), "list the points by rising rpm");
            s.engine.torque_curve.push_back(tp);
        }
        if (s.engine.torque_curve.front().rpm > s.engine.idle_rpm || s.engine.torque_curve.back().rpm < s.engine.rev_limit_rpm)
            e.fail(e.field("torque_curve"), "covers " + number_text(s.engine.torque_curve.front().rpm) + " .. " +
                   number_text(s.engine.torque_curve.back().rpm) + " rpm",
                   "give points from idle_rpm (" + number_text(s.engine.idle_rpm) + ") up to rev_limit_rpm (" +
                   number_text(s.engine.rev_limit_rpm) + ")");
        e.finish();
    }
    {
        auto c = top.object("clutch");
        s.clutch.max_torque_nm = c.number("max_torque_nm", 0, 1e6, true);
        s.clutch.open_s = c.number("open_s", 0.001, 10);
        s.clutch.close_s = c.number("close_s", 0.001, 10);
        s.clutch.launch_rpm = c.number("launch_rpm", 0, 30000);
        if (s.clutch.launch_rpm <= s.engine.idle_rpm || s.clutch.launch_rpm >= s.engine.rev_limit_rpm)
            c.fail(c.field("launch_rpm"), number_text(s.clutch.launch_rpm) + " is outside idle_rpm .. rev_limit_rpm",
                   "choose an engine speed between idle and the rev limit, e.g. where the torque is high");
        c.finish();
    }
    {
        auto g = top.object("gearbox");
        const json& fw = g.array("forward_ratios", 1, 6);
        for (std::size_t i = 0; i < fw.size(); ++i) {
            const std::string where = g.field("forward_ratios") + "[" + std::to_string(i) + "]";
            if (!fw[i].is_number()) g.fail(where, "must be a number", "write the ratio of gear " + std::to_string(i + 1));
            const double r = fw[i].get<double>();
            if (!(r > 0) || r > 50) g.fail(where, number_text(r) + " is out of range", "a gear ratio is > 0 and <= 50");
            if (!s.gearbox.forward_ratios.empty() && r >= s.gearbox.forward_ratios.back())
                g.fail(where, "gear " + std::to_string(i + 1) + " ratio " + number_text(r) + " is not below gear " +
                       std::to_string(i) + "'s " + number_text(s.gearbox.forward_ratios.back()),
                       "list the ratios from 1st gear (largest) to top gear (smallest)");
            s.gearbox.forward_ratios.push_back(r);
        }
        s.gearbox.reverse_ratio = g.number("reverse_ratio", 0, 50, true);
        s.gearbox.final_drive = g.number("final_drive", 0, 50, true);
        s.gearbox.efficiency = g.number("efficiency", 0, 1, true);
        s.gearbox.shift_s = g.number("shift_s", 0.001, 10);
        s.gearbox.max_direction_change_m_s = g.number_or("max_direction_change_m_s", 1.0, 0, 10);
        g.finish();
    }
    {
        auto cam = top.object("camera");
        s.camera.x_from_cg_m = cam.number("x_from_cg_m", -20, 20);
        s.camera.preview_m = cam.number("preview_m", 0.5, 100);
        s.camera.range_m = cam.number("range_m", 1, 1000);
        cam.finish();
    }
    top.finish();
    return s;
}

} // namespace

vehicle_spec parse_vehicle_spec(const std::string& text, const std::filesystem::path& origin)
{
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::parse_error& e) {
        const line_index lines(text);
        const int line = lines.line_of(static_cast<std::ptrdiff_t>(e.byte) - 1);
        std::string what = e.what();
        // nlohmann's text starts with "[json.exception.parse_error.101] parse error at line 3, column 5: "
        if (auto p = what.find(": "); p != std::string::npos && what.rfind("[json.exception", 0) == 0) what = what.substr(p + 2);
        throw adas::error(at_location(origin.string(), line, "not valid JSON: " + what + " (fix the syntax)"));
    } catch (const json::out_of_range& e) {
        // A number beyond double's range ("number overflow parsing '1e400'"); nlohmann gives no position, so the
        // line is that of the first occurrence of the number's text.
        const std::string what = e.what();
        const auto open = what.find('\''), close = what.rfind('\'');
        const auto at = open < close ? text.find(what.substr(open + 1, close - open - 1)) : std::string::npos;
        const line_index lines(text);
        throw adas::error(at_location(origin.string(), at == std::string::npos ? 0 : lines.line_of(static_cast<std::ptrdiff_t>(at)),
                                      "not valid JSON: " + what + " (numbers must fit a double)"));
    }
    return read_spec(doc, origin);
}

vehicle_spec load_vehicle_spec(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw adas::error(file.string() + ": cannot open the vehicle file (check the path, or give a preset name such as car or truck)");
    std::stringstream text;
    text << in.rdbuf();
    return parse_vehicle_spec(text.str(), file);
}

std::vector<std::filesystem::path> vehicle_search_path(const std::vector<std::filesystem::path>& extra)
{
    std::vector<std::filesystem::path> dirs;
    if (const char* env = std::getenv("ADAS_VEHICLE_PATH")) {
        std::string list = env;
        std::size_t start = 0;
        while (start <= list.size()) {
            const std::size_t colon = list.find(':', start);
            const std::string item = list.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
            if (!item.empty()) dirs.emplace_back(item);
            if (colon == std::string::npos) break;
            start = colon + 1;
        }
    }
    for (const auto& d : extra) dirs.push_back(d);
#ifdef ADAS_VEHICLE_PRESET_DIR
    dirs.emplace_back(ADAS_VEHICLE_PRESET_DIR);
#endif
#ifdef ADAS_VEHICLE_SOURCE_PRESET_DIR
    dirs.emplace_back(ADAS_VEHICLE_SOURCE_PRESET_DIR);
#endif
    return dirs;
}

std::filesystem::path resolve_vehicle_file(const std::string& name_or_path, const std::vector<std::filesystem::path>& extra_dirs)
{
    namespace fs = std::filesystem;
    if (name_or_path.empty())
        throw adas::error("vehicle: no vehicle file or preset given (set the parameter 'vehicle' to car, truck or a .json path)");
    const bool is_path = name_or_path.find('/') != std::string::npos ||
                         (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".json");
    std::string tried;
    if (is_path) {
        fs::path p(name_or_path);
        if (fs::is_regular_file(p)) return p;
        tried = p.string();
        if (p.is_relative())
            for (const auto& d : extra_dirs) {
                if (fs::is_regular_file(d / p)) return d / p;
                tried += ", " + (d / p).string();
            }
        throw adas::error("vehicle file '" + name_or_path + "' not found (tried " + tried +
                          "; give an existing .json path or a preset name such as car or truck)");
    }
    for (const auto& d : vehicle_search_path(extra_dirs)) {
        const fs::path p = d / (name_or_path + ".json");
        if (fs::is_regular_file(p)) return p;
        tried += (tried.empty() ? "" : ", ") + p.string();
    }
    throw adas::error("vehicle preset '" + name_or_path + "' not found (tried " + (tried.empty() ? "nothing" : tried) +
                      "; the presets are car and truck, or give a path to a vehicle .json file)");
}

} // namespace adas::vehicle
