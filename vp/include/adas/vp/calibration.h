#pragma once
/// Calibration of firmware without rebuilding it (docs/calibration.md): the firmware lists its calibratable
/// parameters in a table (section .calibration_table, between the symbols __calibration_table_start and
/// __calibration_table_end; ecu_apps/adas/include/adas_apps/calibration.h writes it), each entry naming a value in
/// section .calibration with its type, range and unit — what an A2L file describes for a real ECU. The VP reads the
/// table from the ELF image and writes new values into the image before it is loaded, so the firmware starts with
/// them.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "adas/vp/elf_loader.h"

namespace adas::vp {

/// One calibratable parameter of a firmware image.
struct calibration_entry {
    enum class kind { f64, i32 };
    std::string name;
    std::uint32_t address = 0; ///< of the value
    kind type = kind::f64;
    double min = 0, max = 0;   ///< the range a new value must lie in
    std::string unit, description;
    double value = 0;          ///< in the image
};

/// The parameters `image` declares, in table order; empty when it has no table. Throws naming the file when the
/// table is malformed (an entry pointing outside the image, an unknown type).
std::vector<calibration_entry> read_calibration(const elf_image& image);

/// Writes `values` (name → value) into `image`'s data, checking each against the table: an unknown name (the known
/// ones are listed), a value outside its range or a fraction for an integer is an error naming `who` (the vECU),
/// the file and the parameter.
void apply_calibration(elf_image& image, const std::map<std::string, double>& values, const std::string& who);

/// "name=value" pairs separated by spaces, commas or semicolons, each optionally "vecu.name=value"; returns
/// vecu (empty: unqualified) → name → value. Throws on a malformed pair or value.
std::map<std::string, std::map<std::string, double>> parse_calibration_list(const std::string& text);

/// The table as text: name, type, value, range, unit, description (vp-run --calibration).
std::string calibration_table_text(const std::vector<calibration_entry>& entries);

} // namespace adas::vp
