// The ELF32 ARM loader: real firmware, and a synthetic image corrupted field by field.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "adas/core/error.h"
#include "adas/vp/elf_loader.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;

namespace {

void put16(std::vector<std::uint8_t>& b, std::size_t off, std::uint16_t v) { std::memcpy(b.data() + off, &v, 2); }
void put32(std::vector<std::uint8_t>& b, std::size_t off, std::uint32_t v) { std::memcpy(b.data() + off, &v, 4); }

/// A minimal valid executable: ELF header, one PT_LOAD of 16 bytes at 0x1000, a symbol table with "main".
/// Layout: [0,52) header, [52,84) phdr, [84,100) code, [100,132) symtab (2 entries), [132,144) strtab,
/// [144,264) three section headers (null, symtab, strtab).
std::vector<std::uint8_t> good_elf()
{
    std::vector<std::uint8_t> b(264, 0);
    std::memcpy(b.data(), "\x7F" "ELF", 4);
    b[4] = 1; // 32-bit
    b[5] = 1; // little endian
    b[6] = 1;
    put16(b, 16, 2);   // ET_EXEC
    put16(b, 18, 40);  // EM_ARM
    put32(b, 20, 1);
    put32(b, 24, 0x1000); // entry
    put32(b, 28, 52);     // phoff
    put32(b, 32, 144);    // shoff
    put16(b, 40, 52);
    put16(b, 42, 32); // phentsize
    put16(b, 44, 1);  // phnum
    put16(b, 46, 40); // shentsize
    put16(b, 48, 3);  // shnum
    put16(b, 50, 2);
    // PT_LOAD
    put32(b, 52, 1);
    put32(b, 56, 84);     // offset
    put32(b, 60, 0x1000); // vaddr
    put32(b, 64, 0x1000); // paddr
    put32(b, 68, 16);     // filesz
    put32(b, 72, 32);     // memsz (16 bytes of .bss)
    put32(b, 76, 5);      // R+X
    for (int i = 0; i < 16; ++i) b[84 + i] = static_cast<std::uint8_t>(0xA0 + i);
    // symtab: null symbol, then "main" = 0x1001 (Thumb function: bit 0 dropped), size 8
    put32(b, 116, 1);
    put32(b, 120, 0x1001);
    put32(b, 124, 8);
    b[128] = 0x12; // GLOBAL FUNC
    std::memcpy(b.data() + 132, "\0main\0\0\0\0\0\0\0", 12);
    // section 1: symtab
    put32(b, 184 + 4, 2);   // SHT_SYMTAB
    put32(b, 184 + 16, 100); // offset
    put32(b, 184 + 20, 32);  // size
    put32(b, 184 + 24, 2);   // link → strtab
    // section 2: strtab
    put32(b, 224 + 4, 3);
    put32(b, 224 + 16, 132);
    put32(b, 224 + 20, 12);
    return b;
}

std::string error_of(const std::vector<std::uint8_t>& b)
{
    try {
        parse_elf(b, "fw.elf");
    } catch (const adas::error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(ElfLoader, ParsesTheSyntheticImage)
{
    const auto img = parse_elf(good_elf(), "fw.elf");
    EXPECT_EQ(img.entry, 0x1000u);
    ASSERT_EQ(img.segments.size(), 1u);
    EXPECT_EQ(img.segments[0].address, 0x1000u);
    EXPECT_EQ(img.segments[0].mem_size, 32u);
    ASSERT_EQ(img.segments[0].data.size(), 16u);
    EXPECT_EQ(img.segments[0].data[3], 0xA3);
    EXPECT_EQ(img.symbol("main"), 0x1000u);
    EXPECT_TRUE(img.symbols.at("main").function);
    EXPECT_THROW(img.symbol("nope"), adas::error);
}

TEST(ElfLoader, ParsesRealFirmware)
{
    const auto img = load_elf(test::firmware("int_arith"));
    EXPECT_EQ(img.entry, 0u); // _vectors
    EXPECT_EQ(img.symbol("_vectors"), 0u);
    EXPECT_NE(img.find_symbol("main"), std::nullopt);
    EXPECT_GE(img.segments.size(), 1u);
    // The BSP's linker script: written data starts on its own 4 KiB page.
    EXPECT_EQ(img.symbol("__data_start") % 4096, 0u);
    EXPECT_GE(img.symbol("__data_start"), img.symbol("__exidx_end"));
}

TEST(ElfLoader, RejectsMalformedFilesWithAClearMessage)
{
    struct bad_case {
        const char* expect;
        std::function<void(std::vector<std::uint8_t>&)> corrupt;
    };
    const std::vector<bad_case> cases = {
        {"no ELF magic", [](auto& b) { b[1] = 'X'; }},
        {"the ELF header [offset 0x0, 52 bytes] extends past the end of the file", [](auto& b) { b.resize(40); }},
        {"EI_CLASS is 2, expected 1 (32-bit)", [](auto& b) { b[4] = 2; }},
        {"EI_DATA is 2, expected 1 (little endian)", [](auto& b) { b[5] = 2; }},
        {"e_type is 1, expected 2 (ET_EXEC", [](auto& b) { put16(b, 16, 1); }},
        {"e_machine is 62, expected 40 (ARM)", [](auto& b) { put16(b, 18, 62); }},
        {"no program headers", [](auto& b) { put16(b, 44, 0); }},
        {"e_phentsize is 56, expected 32", [](auto& b) { put16(b, 42, 56); }},
        {"the program header table [offset 0xfffffff0, 32 bytes] extends past the end", [](auto& b) { put32(b, 28, 0xFFFFFFF0u); }},
        {"program header 0 (PT_LOAD at 0x1000): p_filesz 64 is larger than p_memsz 32", [](auto& b) { put32(b, 68, 64); }},
        {"program header 0 (PT_LOAD at 0x1000)'s file image [offset 0x1000", [](auto& b) { put32(b, 56, 0x1000); }},
        {"ends beyond the 32-bit address space", [](auto& b) { put32(b, 64, 0xFFFFFFF0u); }},
        {"the section header table [offset 0x90, 200 bytes] extends past the end", [](auto& b) { put16(b, 48, 5); }},
        {"links to string table section 9 of 3", [](auto& b) { put32(b, 184 + 24, 9); }},
        {"a symbol name offset 99 is outside its string table", [](auto& b) { put32(b, 116, 99); }},
        {"symbol table (section 1) [offset 0x64, 4096 bytes] extends past the end", [](auto& b) { put32(b, 184 + 20, 4096); }},
    };
    for (const auto& c : cases) {
        auto b = good_elf();
        c.corrupt(b);
        const std::string msg = error_of(b);
        EXPECT_NE(msg.find("fw.elf: not a valid ELF32 ARM executable: "), std::string::npos) << msg;
        EXPECT_NE(msg.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << msg;
    }
}

TEST(ElfLoader, RejectsOverlappingSegments)
{
    auto b = good_elf();
    // A second PT_LOAD overlapping the first: append it after the section headers and point phoff there.
    std::vector<std::uint8_t> ph(64, 0);
    std::memcpy(ph.data(), b.data() + 52, 32);
    std::memcpy(ph.data() + 32, b.data() + 52, 32);
    put32(ph, 32 + 12, 0x1008);
    const std::size_t off = b.size();
    b.insert(b.end(), ph.begin(), ph.end());
    put32(b, 28, static_cast<std::uint32_t>(off));
    put16(b, 44, 2);
    EXPECT_NE(error_of(b).find("segments at 0x1000 and 0x1008 overlap"), std::string::npos) << error_of(b);
}

TEST(ElfLoader, MissingFileAndFirmwareTooBigForRam)
{
    try {
        load_elf("/nonexistent/fw.elf");
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/fw.elf: cannot open"), std::string::npos) << e.what();
    }
    // The loader's image does not fit into a 4 KiB RAM: the vECU says what to change.
    auto c = test::config_of({"int_arith"});
    c.vecus[0].ram_size = 4096;
    try {
        platform p(c);
        FAIL() << "loaded into 4 KiB";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("int_arith.elf: segment at 0x00000000"), std::string::npos) << m;
        EXPECT_NE(m.find("does not fit into ecu0's RAM"), std::string::npos) << m;
        EXPECT_NE(m.find("raise \"ram_size\""), std::string::npos) << m;
    }
}
