#pragma once
/// A small loader for ELF32 little-endian ARM executables (the firmware). Every header, segment, section and
/// string offset is bounds-checked; a malformed file gives an adas::error naming the file and the problem.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace adas::vp {

/// One loadable segment (PT_LOAD): `data` is its file image, the rest of `mem_size` is zero-filled.
struct elf_segment {
    std::uint32_t address = 0;  ///< load (physical) address
    std::uint32_t mem_size = 0;
    std::uint32_t flags = 0;    ///< PF_X = 1, PF_W = 2, PF_R = 4
    std::vector<std::uint8_t> data;
};

/// A symbol of the symbol table (functions and objects).
struct elf_symbol {
    std::uint32_t address = 0;
    std::uint32_t size = 0;
    bool function = false;
};

/// A parsed executable.
struct elf_image {
    std::string path;
    std::uint32_t entry = 0;
    std::vector<elf_segment> segments;
    std::map<std::string, elf_symbol> symbols;
    /// The symbol's address; throws naming the file if it does not exist.
    std::uint32_t symbol(const std::string& name) const;
    std::optional<elf_symbol> find_symbol(const std::string& name) const;
};

/// Parses `bytes` (the contents of `path`, used in messages).
elf_image parse_elf(std::span<const std::uint8_t> bytes, const std::string& path);
/// Reads and parses a file.
elf_image load_elf(const std::filesystem::path& path);

} // namespace adas::vp
