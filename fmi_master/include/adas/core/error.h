#pragma once
/// Errors of the whole product: one exception type whose message says what, where and what to do.
#include <stdexcept>
#include <string>

namespace adas {

/// A failure a user can act on; `what()` names the file/line, FMU, function or time involved.
class error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Builds "file:line: message" (line omitted when 0), the form every parser of ours reports.
std::string at_location(const std::string& file, int line, const std::string& message);

} // namespace adas
