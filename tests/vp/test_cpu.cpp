// The CPU wrapper: exact instruction counts whatever the budgets, exception entry, guest faults with their PC.
#include <gtest/gtest.h>

#include <unicorn/unicorn.h>

#include "adas/vp/platform.h"
#include "bsp/bsp.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

TEST(Cpu, TrivialFirmwareExitsThroughTheSystemController)
{
    const auto r = test::run_platform(test::config_of({"exit42"}));
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].state, vecu_state::exited);
    EXPECT_EQ(r[0].exit_code, 42u);
    EXPECT_EQ(r[0].instructions, 4u); // ldr, mov, str, b . (same block as the store)
}

TEST(Cpu, InstructionCountIsExactForAnyQuantum)
{
    // count_loop.S: 12 + 4·100000 (ARM loop) + 4·50000 (Thumb-2 loop) instructions.
    constexpr std::uint64_t expected = 12 + 4 * 100000 + 4 * 50000;
    for (auto q : {sim_duration(1us), sim_duration(7us), sim_duration(100us), sim_duration(1ms), sim_duration(10ms)}) {
        const auto r = test::run_platform(test::config_of({"count_loop"}, q));
        EXPECT_EQ(r[0].state, vecu_state::exited);
        EXPECT_EQ(r[0].instructions, expected) << "quantum " << q.count() << " ns";
        EXPECT_EQ(r[0].idle_cycles, 0u);
        EXPECT_EQ(r[0].local_time, sim_time{expected * 10ns}) << "100 MHz: 10 ns per instruction";
    }
}

TEST(Cpu, ClockSetsTheTimeOfAnInstruction)
{
    auto c = test::config_of({"count_loop"});
    c.vecus[0].cpu.clock_hz = 250'000'000;
    const auto r = test::run_platform(c);
    EXPECT_EQ(r[0].instructions, 600012u);
    EXPECT_EQ(r[0].local_time, sim_time{600012 * 4ns});
}

TEST(Cpu, ExceptionEntrySwitchesModeAndBanksRegisters)
{
    platform p(test::config_of({"exit42"}));
    cpu& c = p.vecus()[0]->core();
    c.write_register(UC_ARM_REG_CPSR, 0x6000'001F); // SYS mode, flags set, interrupts enabled
    c.write_register(UC_ARM_REG_SP, 0x8000);
    c.write_register(UC_ARM_REG_LR, 0x1234);
    c.write_register(UC_ARM_REG_PC, 0x100);
    c.enter_exception(arm_exception::irq, 0x100);
    EXPECT_EQ(c.read_register(UC_ARM_REG_CPSR) & 0x1FFu, 0x192u) << "IRQ mode, I and A set, ARM state";
    EXPECT_EQ(c.read_register(UC_ARM_REG_SPSR), 0x6000'001Fu);
    EXPECT_EQ(c.read_register(UC_ARM_REG_LR), 0x104u) << "LR_irq = next instruction + 4";
    EXPECT_EQ(c.pc(), 0x18u);
    // Back to SYS mode: the banked SP/LR of SYS are untouched.
    c.write_register(UC_ARM_REG_CPSR, 0x6000'001F);
    EXPECT_EQ(c.read_register(UC_ARM_REG_SP), 0x8000u);
    EXPECT_EQ(c.read_register(UC_ARM_REG_LR), 0x1234u);
    // FIQ also masks FIQs; an SVC keeps LR = the preferred return.
    c.enter_exception(arm_exception::fiq, 0x200);
    EXPECT_EQ(c.read_register(UC_ARM_REG_CPSR) & 0x1FFu, 0x1D1u);
    EXPECT_EQ(c.pc(), 0x1Cu);
    c.write_register(UC_ARM_REG_CPSR, 0x1F);
    c.enter_exception(arm_exception::svc, 0x300);
    EXPECT_EQ(c.read_register(UC_ARM_REG_CPSR) & 0x1Fu, 0x13u);
    EXPECT_EQ(c.read_register(UC_ARM_REG_LR), 0x300u);
    EXPECT_EQ(c.pc(), 0x08u);
}

namespace {
struct fault_case {
    const char* firmware;
    const char* kind;
    const char* detail;
    std::uint32_t exit_code; // with on_fault = guest: the BSP handler's
};
} // namespace

TEST(Cpu, GuestFaultsStopTheRunWithTheirPcAndAddress)
{
    for (const fault_case& f : {fault_case{"fault_data", "data abort", "read of unmapped address (4 bytes) 0x20000004", 0},
                                fault_case{"fault_undef", "undefined instruction", "undefined encoding", 0},
                                fault_case{"fault_prefetch", "prefetch abort", "fetch from unmapped address 0x30000000", 0}}) {
        const auto cfg = test::config_of({f.firmware});
        const auto image = load_elf(cfg.vecus[0].firmware);
        const auto r = test::run_platform(cfg);
        EXPECT_EQ(r[0].state, vecu_state::faulted) << f.firmware;
        const std::uint32_t pc = std::string(f.firmware) == "fault_prefetch" ? 0x3000'0000u : image.symbol("fault_insn");
        char expect[96];
        std::snprintf(expect, sizeof expect, "ecu0: %s at PC 0x%08x: ", f.kind, pc);
        EXPECT_NE(r[0].fault.find(expect), std::string::npos) << "want '" << expect << "' in: " << r[0].fault;
        EXPECT_NE(r[0].fault.find(f.detail), std::string::npos) << r[0].fault;
        EXPECT_NE(r[0].fault.find("on_fault"), std::string::npos) << "says what to do: " << r[0].fault;
        EXPECT_NE(r[0].uart.find("about to fault"), std::string::npos);
    }
}

TEST(Cpu, GuestFaultsCanBeDeliveredToTheFirmwaresVectors)
{
    for (const auto& [fw, kind] : {std::pair{"fault_data", BSP_EXC_DATA_ABORT}, std::pair{"fault_undef", BSP_EXC_UNDEFINED},
                                   std::pair{"fault_prefetch", BSP_EXC_PREFETCH_ABORT}}) {
        auto cfg = test::config_of({fw});
        cfg.vecus[0].cpu.on_fault = fault_policy::guest;
        const auto image = load_elf(cfg.vecus[0].firmware);
        const auto r = test::run_platform(cfg);
        EXPECT_EQ(r[0].state, vecu_state::exited) << fw;
        EXPECT_EQ(r[0].exit_code, BSP_EXIT_EXCEPTION(kind)) << fw << ": " << r[0].uart;
        // The BSP's handler reports what the VP put into LR, DFAR/IFAR.
        char pc[32];
        std::snprintf(pc, sizeof pc, "at PC 0x%08x", kind == BSP_EXC_PREFETCH_ABORT ? 0x3000'0000u : image.symbol("fault_insn"));
        EXPECT_NE(r[0].uart.find(pc), std::string::npos) << fw << ": " << r[0].uart;
        if (kind == BSP_EXC_DATA_ABORT) {
            EXPECT_NE(r[0].uart.find("address 0x20000004"), std::string::npos) << r[0].uart;
        }
    }
}

TEST(Cpu, FaultInAMulticycleBlockCountsOnlyTheInstructionsBeforeIt)
{
    // fault_data executes the same instructions up to the fault whatever the quantum.
    const auto a = test::run_platform(test::config_of({"fault_data"}, 3us));
    const auto b = test::run_platform(test::config_of({"fault_data"}, 1ms));
    EXPECT_EQ(a[0].instructions, b[0].instructions);
    EXPECT_EQ(a[0].fault, b[0].fault);
}

TEST(Cpu, RomIsReadOnlyForTheGuest)
{
    auto cfg = test::config_of({"fault_rom"});
    cfg.vecus[0].ram_size = 1u << 20;
    cfg.vecus[0].rom = rom_config{0x0010'0000, 0x1'0000};
    const auto image = load_elf(cfg.vecus[0].firmware);
    const auto r = test::run_platform(cfg);
    EXPECT_EQ(r[0].state, vecu_state::faulted);
    char expect[96];
    std::snprintf(expect, sizeof expect, "data abort at PC 0x%08x: write to read-only address (4 bytes) 0x00100000",
                  image.symbol("fault_insn"));
    EXPECT_NE(r[0].fault.find(expect), std::string::npos) << r[0].fault;
}
