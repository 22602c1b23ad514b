#include "adas/vp/elf_loader.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "adas/core/error.h"

namespace adas::vp {

namespace {

constexpr std::uint16_t et_exec = 2;
constexpr std::uint16_t em_arm = 40;
constexpr std::uint32_t pt_load = 1;
constexpr std::uint32_t sht_symtab = 2;
constexpr std::size_t ehdr_size = 52, phdr_size = 32, shdr_size = 40, sym_size = 16;

std::string hex(std::uint64_t v)
{
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
    return buf;
}

/// Bounds-checked little-endian reads from the file image.
class reader {
public:
    reader(std::span<const std::uint8_t> b, const std::string& path) : b_(b), path_(path) {}
    [[noreturn]] void fail(const std::string& what) const
    {
        throw error(path_ + ": not a valid ELF32 ARM executable: " + what);
    }
    bool fits(std::uint64_t off, std::uint64_t n) const { return off <= b_.size() && n <= b_.size() - off; }
    void need(std::uint64_t off, std::uint64_t n, const std::string& what) const
    {
        if (!fits(off, n))
            fail(what + " [offset " + hex(off) + ", " + std::to_string(n) + " bytes] extends past the end of the file (" +
                 std::to_string(b_.size()) + " bytes)");
    }
    std::uint16_t u16(std::uint64_t off) const
    {
        std::uint16_t v;
        std::memcpy(&v, b_.data() + off, 2);
        return v;
    }
    std::uint32_t u32(std::uint64_t off) const
    {
        std::uint32_t v;
        std::memcpy(&v, b_.data() + off, 4);
        return v;
    }
    std::span<const std::uint8_t> bytes(std::uint64_t off, std::uint64_t n) const { return b_.subspan(off, n); }
    std::size_t size() const { return b_.size(); }

private:
    std::span<const std::uint8_t> b_;
    const std::string& path_;
};

} // namespace

std::optional<elf_symbol> elf_image::find_symbol(const std::string& name) const
{
    auto it = symbols.find(name);
    if (it == symbols.end()) return std::nullopt;
    return it->second;
}

std::uint32_t elf_image::symbol(const std::string& name) const
{
    auto s = find_symbol(name);
    if (!s) throw error(path + ": no symbol '" + name + "' (was the firmware built with it, and not stripped?)");
    return s->address;
}

elf_image parse_elf(std::span<const std::uint8_t> bytes, const std::string& path)
{
    reader r(bytes, path);
    if (bytes.size() < 4 || std::memcmp(bytes.data(), "\x7F" "ELF", 4) != 0) r.fail("no ELF magic (\\x7fELF) at the start");
    r.need(0, ehdr_size, "the ELF header");
    if (bytes[4] != 1) r.fail("EI_CLASS is " + std::to_string(bytes[4]) + ", expected 1 (32-bit)");
    if (bytes[5] != 1) r.fail("EI_DATA is " + std::to_string(bytes[5]) + ", expected 1 (little endian)");
    if (bytes[6] != 1) r.fail("EI_VERSION is " + std::to_string(bytes[6]) + ", expected 1");
    if (r.u16(16) != et_exec) r.fail("e_type is " + std::to_string(r.u16(16)) + ", expected 2 (ET_EXEC: a linked executable)");
    if (r.u16(18) != em_arm) r.fail("e_machine is " + std::to_string(r.u16(18)) + ", expected 40 (ARM)");

    elf_image img;
    img.path = path;
    img.entry = r.u32(24);
    const std::uint32_t phoff = r.u32(28), shoff = r.u32(32);
    const std::uint16_t phentsize = r.u16(42), phnum = r.u16(44), shentsize = r.u16(46), shnum = r.u16(48),
                        shstrndx = r.u16(50);
    (void)shstrndx;
    if (phnum == 0) r.fail("no program headers (e_phnum = 0): nothing to load");
    if (phentsize != phdr_size) r.fail("e_phentsize is " + std::to_string(phentsize) + ", expected 32");
    r.need(phoff, std::uint64_t{phnum} * phdr_size, "the program header table");

    for (unsigned i = 0; i < phnum; ++i) {
        const std::uint64_t ph = phoff + std::uint64_t{i} * phdr_size;
        if (r.u32(ph) != pt_load) continue;
        const std::uint32_t offset = r.u32(ph + 4), paddr = r.u32(ph + 12), filesz = r.u32(ph + 16), memsz = r.u32(ph + 20),
                            flags = r.u32(ph + 24);
        const std::string what = "program header " + std::to_string(i) + " (PT_LOAD at " + hex(paddr) + ")";
        if (filesz > memsz)
            r.fail(what + ": p_filesz " + std::to_string(filesz) + " is larger than p_memsz " + std::to_string(memsz));
        if (std::uint64_t{paddr} + memsz > (1ull << 32)) r.fail(what + ": ends beyond the 32-bit address space");
        r.need(offset, filesz, what + "'s file image");
        if (memsz == 0) continue;
        elf_segment s;
        s.address = paddr;
        s.mem_size = memsz;
        s.flags = flags;
        auto data = r.bytes(offset, filesz);
        s.data.assign(data.begin(), data.end());
        img.segments.push_back(std::move(s));
    }
    if (img.segments.empty()) r.fail("no PT_LOAD segment with contents");
    for (std::size_t i = 0; i < img.segments.size(); ++i)
        for (std::size_t j = i + 1; j < img.segments.size(); ++j) {
            const auto &a = img.segments[i], &b = img.segments[j];
            if (std::uint64_t{a.address} < std::uint64_t{b.address} + b.mem_size &&
                std::uint64_t{b.address} < std::uint64_t{a.address} + a.mem_size)
                r.fail("segments at " + hex(a.address) + " and " + hex(b.address) + " overlap");
        }

    // Symbols (optional: a stripped file loads, it just has none).
    if (shnum != 0 && shoff != 0) {
        if (shentsize != shdr_size) r.fail("e_shentsize is " + std::to_string(shentsize) + ", expected 40");
        r.need(shoff, std::uint64_t{shnum} * shdr_size, "the section header table");
        for (unsigned i = 0; i < shnum; ++i) {
            const std::uint64_t sh = shoff + std::uint64_t{i} * shdr_size;
            if (r.u32(sh + 4) != sht_symtab) continue;
            const std::uint32_t off = r.u32(sh + 16), size = r.u32(sh + 20), link = r.u32(sh + 24);
            const std::string what = "symbol table (section " + std::to_string(i) + ")";
            r.need(off, size, what);
            if (link >= shnum) r.fail(what + " links to string table section " + std::to_string(link) + " of " + std::to_string(shnum));
            const std::uint64_t str_sh = shoff + std::uint64_t{link} * shdr_size;
            const std::uint32_t str_off = r.u32(str_sh + 16), str_size = r.u32(str_sh + 20);
            r.need(str_off, str_size, "string table of the " + what);
            for (std::uint64_t s = off; s + sym_size <= std::uint64_t{off} + size; s += sym_size) {
                const std::uint32_t name = r.u32(s), value = r.u32(s + 4), sz = r.u32(s + 8);
                const std::uint8_t info = bytes[s + 12];
                const unsigned type = info & 0xF;
                if (name == 0 || (type != 1 && type != 2 && type != 0)) continue; // NOTYPE, OBJECT, FUNC
                if (name >= str_size) r.fail(what + ": a symbol name offset " + std::to_string(name) + " is outside its string table");
                const char* p = reinterpret_cast<const char*>(bytes.data() + str_off + name);
                const std::size_t max = str_size - name;
                const std::size_t len = strnlen(p, max);
                if (len == max) r.fail(what + ": a symbol name is not NUL-terminated inside its string table");
                std::string n(p, len);
                if (n.empty() || n[0] == '$') continue; // ARM mapping symbols ($a, $d, $t)
                elf_symbol sym{type == 2 ? (value & ~1u) : value, sz, type == 2};
                img.symbols.emplace(std::move(n), sym); // first definition wins (locals may repeat)
            }
        }
    }
    return img;
}

elf_image load_elf(const std::filesystem::path& path)
{
    std::ifstream f(path, std::ios::binary);
    if (!f) throw error(path.string() + ": cannot open the firmware file (does it exist? was the firmware built?)");
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return parse_elf(bytes, path.string());
}

} // namespace adas::vp
