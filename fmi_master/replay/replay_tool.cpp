// adas-replay-tool (replay.fmu): re-simulation of recorded data (docs/resim.md). Plays back, row by row, the inputs
// the ADAS functions saw in a recorded run (results.csv: the vehicle's lane camera and powertrain, the driver's
// throttle and LKA selection) so that an ADAS component — the model in the loop or firmware on the VP — computes
// its outputs from them again, open loop; the recorded outputs are played along for comparison.
//
// Timing: doStep(t, h) sets the outputs to the row recorded at t + h, the values the recorded ADAS component had
// as inputs for its step from t + h; so with the same step the component sees exactly what it saw then.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "adas/core/csv_line.h"
#include "adas/core/error.h"
#include "adas/fip/in_process.h"
#include "adas/fip/tool.h"

namespace {

class replay_tool final : public adas::fip::tool {
public:
    replay_tool() : tool("replay") {}

    void declare(adas::fip::variables& v) override
    {
        v.bind("recording", recording_).parameter();
        v.bind("vehicle", vehicle_).parameter();
        v.bind("driver", driver_).parameter();
        v.bind("adas", adas_).parameter();
        for (auto& s : reals_) v.bind(s.name, s.value).output();
        v.bind("clutch_released", clutch_released_).output();
        v.bind("lka_mode", lka_mode_).output();
        v.bind("lane_select", lane_select_).output();
        v.bind("rec_adas_steer_active", rec_active_).output();
        v.bind("rec_gear_cmd", rec_gear_cmd_).output();
        v.bind("rec_time", rec_time_).output().unit("s");
    }

    void exit_initialization() override
    {
        load();
        play(start_);
    }

    void setup(adas::sim_time start, std::optional<adas::sim_time>) override { start_ = adas::to_seconds(start.time_since_epoch()); }

    void step(adas::sim_time t, adas::sim_duration h) override { play(adas::to_seconds(t.time_since_epoch() + h)); }

private:
    struct real_signal {
        std::string name, column_of; ///< output name; "vehicle", "driver" or "adas": whose column it plays
        double value = 0;
        long column = -1;
    };

    std::string column_name(const std::string& who, const std::string& signal) const
    {
        return (who == "vehicle" ? vehicle_ : who == "driver" ? driver_ : adas_) + "." + signal;
    }

    void load()
    {
        if (recording_.empty()) throw adas::error("the parameter 'recording' is empty: give the results.csv of a run");
        std::ifstream in(recording_);
        if (!in) throw adas::error(recording_ + ": cannot read the recording (a results.csv of adas-cosim run)");
        std::string line;
        if (!std::getline(in, line)) throw adas::error(recording_ + ": empty file");
        const auto head = split(line);
        auto find = [&](const std::string& name) -> long {
            for (std::size_t i = 0; i < head.size(); ++i)
                if (head[i] == name) return static_cast<long>(i);
            return -1;
        };
        if (adas_.empty())
            for (const auto& h : head)
                if (h.size() > 11 && h.compare(h.size() - 11, 11, ".steer_adas") == 0) adas_ = h.substr(0, h.size() - 11);
        if (adas_.empty())
            throw adas::error(recording_ + ": no column <component>.steer_adas: not the results.csv of a run with an "
                              "ADAS component (set the parameter 'adas')");
        std::string missing;
        auto need = [&](const std::string& who, const std::string& signal) {
            const long c = find(column_name(who, signal));
            if (c < 0) missing += (missing.empty() ? "" : ", ") + column_name(who, signal);
            return c;
        };
        for (auto& s : reals_) s.column = need(s.column_of, s.name == "rec_steer_adas" ? "steer_adas" : s.name);
        clutch_col_ = need("vehicle", "clutch_released");
        lka_mode_col_ = need("driver", "lka_mode");
        lane_select_col_ = need("driver", "lane_select");
        active_col_ = need("adas", "adas_steer_active");
        gear_cmd_col_ = need("adas", "gear_cmd");
        if (!missing.empty())
            throw adas::error(recording_ + ": the recording has no column " + missing +
                              " (record the ADAS inputs: the default records every output; check the component names "
                              "with the parameters vehicle, driver, adas)");
        rows_.clear();
        times_.clear();
        std::size_t n = 1;
        while (std::getline(in, line)) {
            ++n;
            if (line.empty()) continue;
            const auto cells = split(line);
            if (cells.size() != head.size())
                throw adas::error(recording_ + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) +
                                  " cells, the header has " + std::to_string(head.size()));
            std::vector<double> row(cells.size());
            for (std::size_t i = 0; i < cells.size(); ++i) {
                const auto& c = cells[i];
                char* end = nullptr;
                row[i] = c == "true" ? 1.0 : c == "false" ? 0.0 : std::strtod(c.c_str(), &end);
                if (c != "true" && c != "false" && (end == c.c_str() || *end))
                    row[i] = std::nan(""); // a String column: not played
            }
            times_.push_back(row[0]);
            rows_.push_back(std::move(row));
        }
        if (rows_.empty()) throw adas::error(recording_ + ": no rows");
        next_ = 0;
        warned_end_ = false;
    }

    /// The outputs of the last row recorded at or before `t` (rows are in time order; t only grows).
    void play(double t)
    {
        while (next_ + 1 < rows_.size() && times_[next_ + 1] <= t + 1e-9) ++next_;
        if (t > times_.back() + 1e-9 && !warned_end_) {
            log_warning("the recording ends at t = " + std::to_string(times_.back()) + " s: its last row is held");
            warned_end_ = true;
        }
        const auto& row = rows_[next_];
        for (auto& s : reals_) s.value = row[static_cast<std::size_t>(s.column)];
        clutch_released_ = row[static_cast<std::size_t>(clutch_col_)] != 0;
        lka_mode_ = static_cast<std::int32_t>(std::lround(row[static_cast<std::size_t>(lka_mode_col_)]));
        lane_select_ = static_cast<std::int32_t>(std::lround(row[static_cast<std::size_t>(lane_select_col_)]));
        rec_active_ = row[static_cast<std::size_t>(active_col_)] != 0;
        rec_gear_cmd_ = static_cast<std::int32_t>(std::lround(row[static_cast<std::size_t>(gear_cmd_col_)]));
        rec_time_ = times_[next_];
    }

    static std::vector<std::string> split(const std::string& line) { return adas::split_csv_line(line); }

    std::string recording_, vehicle_ = "vehicle", driver_ = "driver", adas_;
    std::vector<real_signal> reals_{{"lane_d_left", "vehicle"},    {"lane_d_right", "vehicle"}, {"lane_width", "vehicle"},
                                    {"road_width", "vehicle"},     {"veh_road_angle", "vehicle"},
                                    {"seg_rel_yaw", "vehicle"},    {"engine_rpm", "vehicle"},   {"throttle", "driver"},
                                    {"rec_steer_adas", "adas"}};
    bool clutch_released_ = false, rec_active_ = false;
    std::int32_t lka_mode_ = 0, lane_select_ = 0, rec_gear_cmd_ = 0;
    double rec_time_ = 0, start_ = 0;
    long clutch_col_ = -1, lka_mode_col_ = -1, lane_select_col_ = -1, active_col_ = -1, gear_cmd_col_ = -1;
    std::vector<std::vector<double>> rows_;
    std::vector<double> times_;
    std::size_t next_ = 0;
    bool warned_end_ = false;
};

} // namespace

ADAS_FIP_TOOL_MODULE(replay_tool, "replay", 0)

int main(int argc, char** argv)
{
    replay_tool tool;
    return adas::fip::serve(tool, argc, argv);
}
