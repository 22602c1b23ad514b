#pragma once
/// The cells of one line of a comma-separated file as adas-cosim writes them (results.csv: no quoting, no commas
/// inside cells), for the readers of recordings (replay.fmu, trajectories, adas-cosim resim).
#include <sstream>
#include <string>
#include <vector>

namespace adas {

inline std::vector<std::string> split_csv_line(const std::string& line)
{
    std::vector<std::string> out;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) out.push_back(cell);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}

} // namespace adas
