// oil-gen: OIL file → os_cfg.h, os_cfg.c and os_cfg-names.json for the vECU's OSEK kernel (docs/osek.md).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>

#include "adas/core/error.h"
#include "adas/osek/oil.h"

namespace {
// Writes only when the content changed, so that unchanged tables do not rebuild the firmware.
void write_if_changed(const std::filesystem::path& p, const std::string& text)
{
    {
        std::ifstream in(p, std::ios::binary);
        if (in) {
            const std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            if (old == text) return;
        }
    }
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw adas::error(p.string() + ": cannot write (check the output directory)");
}
} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"oil-gen — generate the OSEK kernel's configuration tables from an OIL file"};
    std::string oil, out_dir = ".";
    bool check_only = false;
    app.add_option("oil", oil, "The OIL file (OIL 2.5 subset, see docs/osek.md)")->required()->check(CLI::ExistingFile);
    app.add_option("-o,--out-dir", out_dir, "Directory for os_cfg.h, os_cfg.c and os_cfg-names.json");
    app.add_flag("--check", check_only, "Only parse and validate the file");
    CLI11_PARSE(app, argc, argv);
    try {
        const auto cfg = adas::osek::validate(adas::osek::parse_oil_file(oil));
        if (check_only) return 0;
        const auto g = adas::osek::generate(cfg);
        std::filesystem::create_directories(out_dir);
        const std::filesystem::path dir(out_dir);
        write_if_changed(dir / "os_cfg.h", g.header);
        write_if_changed(dir / "os_cfg.c", g.source);
        write_if_changed(dir / "os_cfg-names.json", g.names_json);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
