#pragma once
/// Command-line checks whose messages say what to write: CLI11's PositiveNumber answers 0 with a range ending
/// in a 300-digit number.
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

namespace adas::cli {

/// A whole number ≥ `min`, e.g. `--decimate N`.
inline CLI::Validator whole_at_least(long long min)
{
    return CLI::Validator(
        [min](std::string& text) -> std::string {
            char* end = nullptr;
            const long long v = std::strtoll(text.c_str(), &end, 10);
            if (end == text.c_str() || *end != '\0' || v < min)
                return "'" + text + "' is not a whole number >= " + std::to_string(min);
            return {};
        },
        "N>=" + std::to_string(min));
}

/// A number > 0, e.g. `--speed X`.
inline CLI::Validator positive()
{
    return CLI::Validator(
        [](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (end == text.c_str() || *end != '\0' || !(v > 0) || v > 1e300)
                return "'" + text + "' is not a number greater than 0";
            return {};
        },
        "X>0");
}

} // namespace adas::cli
