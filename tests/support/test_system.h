#pragma once
// Writes small .ssd files for tests, with components pointing at the in-tree test FMUs.
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "temp_dir.h"

namespace adas::test {

using test_support::temp_dir;

/// Path of a test FMU (zip) built into build/fmus.
inline std::string fmu(const std::string& name) { return std::string(ADAS_TEST_FMU_DIR) + "/" + name + ".fmu"; }

/// Builds an .ssd text.
struct ssd_builder {
    struct comp {
        std::string name, fmu;
        int multiple = 1;
        std::vector<std::pair<std::string, std::string>> reals; // inline Real parameters
        std::vector<std::pair<std::string, std::string>> strings = {}; // inline String parameters
    };
    struct conn {
        std::string from, from_var, to, to_var;
        std::optional<std::pair<double, double>> linear;
    };
    std::string name = "test";
    std::vector<comp> comps;
    std::vector<conn> conns;
    double stop = 1.0;
    std::string base_step = "0.01";

    ssd_builder& component(const std::string& n, const std::string& fmu_name, int multiple = 1,
                           std::vector<std::pair<std::string, std::string>> reals = {})
    {
        comps.push_back({n, fmu(fmu_name), multiple, std::move(reals)});
        return *this;
    }
    ssd_builder& connect(const std::string& a, const std::string& b, std::optional<std::pair<double, double>> lin = {})
    {
        auto da = a.find('.'), db = b.find('.');
        conns.push_back({a.substr(0, da), a.substr(da + 1), b.substr(0, db), b.substr(db + 1), lin});
        return *this;
    }
    std::string text() const
    {
        std::string s =
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<ssd:SystemStructureDescription version=\"1.0\" name=\"" + name + "\"\n"
            "  xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n"
            "  xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n"
            "  xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n"
            "  xmlns:adas=\"https://adas-cosim.org/ssp\">\n"
            "  <ssd:System name=\"" + name + "\">\n    <ssd:Elements>\n";
        for (const auto& c : comps) {
            s += "      <ssd:Component name=\"" + c.name + "\" source=\"" + c.fmu + "\">\n";
            if (!c.reals.empty() || !c.strings.empty()) {
                s += "        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet "
                     "version=\"1.0\" name=\"p\"><ssv:Parameters>\n";
                for (const auto& [k, v] : c.reals)
                    s += "          <ssv:Parameter name=\"" + k + "\"><ssv:Real value=\"" + v + "\"/></ssv:Parameter>\n";
                for (const auto& [k, v] : c.strings)
                    s += "          <ssv:Parameter name=\"" + k + "\"><ssv:String value=\"" + v + "\"/></ssv:Parameter>\n";
                s += "        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>"
                     "</ssd:ParameterBindings>\n";
            }
            if (c.multiple != 1)
                s += "        <ssd:Annotations><ssc:Annotation type=\"org.adas-cosim.component\"><adas:Component "
                     "stepMultiple=\"" + std::to_string(c.multiple) + "\"/></ssc:Annotation></ssd:Annotations>\n";
            s += "      </ssd:Component>\n";
        }
        s += "    </ssd:Elements>\n    <ssd:Connections>\n";
        for (const auto& c : conns) {
            s += "      <ssd:Connection startElement=\"" + c.from + "\" startConnector=\"" + c.from_var +
                 "\" endElement=\"" + c.to + "\" endConnector=\"" + c.to_var + "\"";
            if (c.linear)
                s += "><ssc:LinearTransformation factor=\"" + std::to_string(c.linear->first) + "\" offset=\"" +
                     std::to_string(c.linear->second) + "\"/></ssd:Connection>\n";
            else
                s += "/>\n";
        }
        s += "    </ssd:Connections>\n  </ssd:System>\n"
             "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"" + std::to_string(stop) + "\">\n"
             "    <ssd:Annotations><ssc:Annotation type=\"org.adas-cosim.master\"><adas:Master baseStep=\"" + base_step +
             "\"/></ssc:Annotation></ssd:Annotations>\n"
             "  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n";
        return s;
    }
    std::filesystem::path write(const temp_dir& dir, const std::string& file = "system.ssd") const
    {
        auto p = dir / file;
        std::ofstream(p) << text();
        return p;
    }
};

} // namespace adas::test
