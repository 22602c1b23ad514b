// The instruction decoding the CPU wrapper relies on: Thumb-2 instruction counting, WFI recognition, and finding
// which load/store of a block faulted (libunicorn 2.0.1 only says "somewhere in this block").
#include <gtest/gtest.h>

#include "adas/vp/arm_insn.h"

using namespace adas::vp::arm;

namespace {
constexpr std::uint32_t ldr_r0_r1 = 0xE591'0000;      // ldr r0, [r1]
constexpr std::uint32_t ldr_r2_r1 = 0xE591'2000;      // ldr r2, [r1]
constexpr std::uint32_t ldr_r4_r1 = 0xE591'4000;      // ldr r4, [r1]
constexpr std::uint32_t ldr_r2_r1_4 = 0xE591'2004;    // ldr r2, [r1, #4]
constexpr std::uint32_t add_r1_4k = 0xE281'1A01;      // add r1, r1, #0x1000
constexpr std::uint32_t ldm_r1_wb = 0xE8B1'0078;      // ldm r1!, {r3-r6}
constexpr std::uint32_t str_r3_r1 = 0xE581'3000;      // str r3, [r1]
constexpr std::uint32_t ldrne_r0_r1 = 0x1591'0000;    // ldrne r0, [r1]
constexpr std::uint32_t mov_r0_r0 = 0xE1A0'0000;      // nop (mov r0, r0)

reg_file regs_with(std::uint32_t r1, std::uint32_t cpsr = 0x1D3)
{
    reg_file r;
    r.r[1] = r1;
    r.r[13] = 0x8000;
    r.cpsr = cpsr;
    return r;
}
/// RAM below 0x10000, nothing above.
bool low_ram(std::uint32_t a) { return a < 0x1'0000; }
} // namespace

TEST(ArmInsn, CountsThumbInstructionsOfMixedWidth)
{
    // movs r6,#0 (16) | movw r7,#50000 (32) | adds r6,#1 (16) | add.w r2,r2,r6 (32) | bx lr (16)
    const std::uint16_t code[] = {0x2600, 0xF24C, 0x3750, 0x3601, 0xEB02, 0x0206, 0x4770};
    EXPECT_EQ(count_insns(reinterpret_cast<const std::uint8_t*>(code), sizeof code, true), 5u);
    EXPECT_EQ(count_insns(reinterpret_cast<const std::uint8_t*>(code), 12, false), 3u);
}

TEST(ArmInsn, RecognisesWaitForInterrupt)
{
    EXPECT_TRUE(is_arm_wait(0xE320'F003));  // wfi
    EXPECT_TRUE(is_arm_wait(0xE320'F002));  // wfe
    EXPECT_FALSE(is_arm_wait(0xE320'F000)); // nop
    EXPECT_TRUE(is_thumb_wait(0xBF30));
    EXPECT_TRUE(is_thumb_wait(0xF3AF, 0x8003)); // wfi.w
    EXPECT_FALSE(is_thumb_wait(0xBF00));
}

TEST(ArmInsn, DecodesLoadStoreAddresses)
{
    reg_file r = regs_with(0x1000);
    r.r[0] = 0x2000;
    auto a = decode_access(ldr_r2_r1_4, 0x100, r);
    ASSERT_TRUE(a);
    EXPECT_EQ(a->address, 0x1004u);
    EXPECT_EQ(a->size, 4u);
    EXPECT_TRUE(a->read);
    a = decode_access(0xE1C0'20D8, 0x100, r); // ldrd r2, r3, [r0, #8]
    ASSERT_TRUE(a);
    EXPECT_EQ(a->address, 0x2008u);
    EXPECT_EQ(a->size, 8u);
    a = decode_access(0xE92D'4010, 0x100, r); // push {r4, lr}
    ASSERT_TRUE(a);
    EXPECT_EQ(a->address, 0x8000u - 8);
    EXPECT_EQ(a->size, 8u);
    EXPECT_TRUE(a->write);
    a = decode_access(0xED90'0B04, 0x100, r); // vldr d0, [r0, #16]
    ASSERT_TRUE(a);
    EXPECT_EQ(a->address, 0x2010u);
    EXPECT_EQ(a->size, 8u);
    a = decode_access(0xE59F'0008, 0x100, r); // ldr r0, [pc, #8]: PC reads as the instruction + 8
    ASSERT_TRUE(a);
    EXPECT_EQ(a->address, 0x110u);
    EXPECT_FALSE(decode_access(mov_r0_r0, 0x100, r));
    EXPECT_FALSE(decode_access(ldrne_r0_r1, 0x100, regs_with(0x1000, 0x4000'01D3))) << "NE fails when Z is set";
}

TEST(ArmInsn, FaultingAccessIsTheOnlyCandidate)
{
    const std::uint32_t block[] = {mov_r0_r0, ldr_r0_r1, ldr_r2_r1_4, mov_r0_r0};
    EXPECT_EQ(find_faulting_access(block, 0x100, regs_with(0x1'FFFC), 0x2'0000, false, low_ram), 2u);
    EXPECT_EQ(find_faulting_access(block, 0x100, regs_with(0x2'0000), 0x2'0000, false, low_ram), 1u);
    EXPECT_FALSE(find_faulting_access(block, 0x100, regs_with(0x2'0000), 0x2'0000, true, low_ram)) << "no store here";
}

TEST(ArmInsn, AnEarlierAccessWithTheSameUnchangedAddressWouldHaveFaultedFirst)
{
    // ldr r2,[r1] faulted; ldr r4,[r1] after it computes the same address but cannot be the one.
    const std::uint32_t block[] = {ldr_r2_r1, ldr_r4_r1};
    EXPECT_EQ(find_faulting_access(block, 0x100, regs_with(0x2'0000), 0x2'0000, false, low_ram), 0u);
}

TEST(ArmInsn, BaseRegisterUpdatesAreRolledBack)
{
    // ldr r0,[r1]; add r1,#0x1000; ldr r2,[r1] with r1 = 0x10000 now: the first load read 0xF000 (RAM) and
    // the third faulted. Had the first one faulted, the add would not have run and 0x10000 is where it read.
    const std::uint32_t block[] = {ldr_r0_r1, add_r1_4k, ldr_r2_r1};
    EXPECT_EQ(find_faulting_access(block, 0x100, regs_with(0x1'0000), 0x1'0000, false, low_ram), 2u);
    // Same code at 0x30000: 0x2F000 is not RAM either, so the first load must have faulted.
    EXPECT_EQ(find_faulting_access(block, 0x100, regs_with(0x3'0000), 0x3'0000, false, low_ram), 0u);
}

TEST(ArmInsn, WritebackOfACopyLoopIsRolledBack)
{
    // A memcpy-style loop running off the end of RAM: the second ldm faulted after the first advanced r1.
    const std::uint32_t block[] = {ldm_r1_wb, ldm_r1_wb, str_r3_r1};
    EXPECT_EQ(find_faulting_access(block, 0x100, regs_with(0x1'0000), 0x1'0000, false, low_ram), 1u);
}

TEST(ArmInsn, ConditionsThatFailDoNotAccess)
{
    const std::uint32_t block[] = {ldrne_r0_r1, ldr_r2_r1_4};
    const auto z_set = regs_with(0x2'0000, 0x4000'01D3);
    EXPECT_EQ(find_faulting_access(block, 0x100, z_set, 0x2'0004, false, low_ram), 1u);
    EXPECT_FALSE(find_faulting_access(block, 0x100, z_set, 0x2'0000, false, low_ram));
}
