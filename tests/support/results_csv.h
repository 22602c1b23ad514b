#pragma once
// Reading what adas-cosim wrote, and running the project's scenarios against this build's FMUs.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace adas::test {

/// results.csv as columns by name ("time", "vehicle.speed", ...); values parsed as doubles (booleans 0/1).
inline std::map<std::string, std::vector<double>> read_columns(const std::filesystem::path& file)
{
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    {
        std::stringstream h(line);
        std::string n;
        while (std::getline(h, n, ',')) names.push_back(n);
    }
    std::map<std::string, std::vector<double>> cols;
    while (std::getline(in, line)) {
        std::stringstream r(line);
        std::string v;
        for (std::size_t i = 0; std::getline(r, v, ','); ++i)
            if (i < names.size()) cols[names[i]].push_back(v == "true" ? 1.0 : v == "false" ? 0.0 : std::strtod(v.c_str(), nullptr));
    }
    return cols;
}

/// The whole file as text (for byte-for-byte comparisons).
inline std::string read_text(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Copies `source` (an .ssd of the project's scenarios/) into `dir` with its "../build/fmus/" component sources
/// pointing at `fmu_dir` (this build's FMUs, wherever the build directory is) and returns the copy's path.
inline std::filesystem::path scenario_for_build(const std::filesystem::path& source, const std::filesystem::path& dir,
                                                const std::string& fmu_dir)
{
    std::string text = read_text(source);
    const std::string from = "../build/fmus/", to = fmu_dir + "/";
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    const auto out = dir / source.filename();
    std::ofstream(out) << text;
    return out;
}

/// Copies ecu_apps/sc/<sc>/platform.json of the source tree `source_dir` into `dir` with the firmware paths pointing
/// at `firmware_dir` (this build's firmware) and the OSEK task traces (SCB, SCD) written into `dir`; returns the
/// copy's path (for --param vp.platform=...).
inline std::filesystem::path platform_for_build(const std::string& sc, const std::filesystem::path& dir,
                                                const std::string& source_dir, const std::string& firmware_dir)
{
    std::string text = read_text(std::filesystem::path(source_dir) / "ecu_apps/sc" / sc / "platform.json");
    if (text.empty()) return {};
    auto replace_all = [&text](const std::string& from, const std::string& to) {
        for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
            text.replace(at, from.size(), to);
    };
    replace_all("../../../build/firmware/", firmware_dir + "/");
    replace_all("../../../build/", dir.string() + "/");
    const auto copy = dir / (sc + "_platform.json");
    std::ofstream(copy) << text;
    return copy;
}

} // namespace adas::test
