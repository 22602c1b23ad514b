// The peripheral models as SystemC/TLM units: driven through b_transport with annotated times, asserting
// register values, IRQ lines and event times. Also the register bank's tagging and the memory map.
#include <gtest/gtest.h>

#include <chrono>

#include "adas/vp/can_controller.h"
#include "adas/vp/memory_map.h"
#include "adas/vp/router.h"
#include "adas/vp/sysctrl.h"
#include "adas/vp/timer_sp804.h"
#include "adas/vp/uart_pl011.h"
#include "adas/vp/vic_pl190.h"
#include "bsp/memory_map.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

namespace {

sim_time at(sim_duration d) { return sim_time{d}; }

/// A fresh kernel, a vECU context and a driver bound to one peripheral.
class PeripheralTest : public ::testing::Test {
protected:
    void SetUp() override { prepare_kernel(); }
    template <class P>
    void attach(P& target)
    {
        driver = std::make_unique<test::tlm_driver>("driver", ctx);
        driver->out.bind(target.in);
        sc_core::sc_start(sc_core::SC_ZERO_TIME); // elaboration: resolves the bindings
    }
    vecu_context ctx{"ecu0"};
    std::unique_ptr<test::tlm_driver> driver;
};

} // namespace

TEST(MemoryMap, BspHeaderAgreesWithTheVp)
{
    namespace mm = memory_map;
    EXPECT_EQ(SYSCTRL_BASE, mm::sysctrl_base);
    EXPECT_EQ(CAN0_BASE, mm::can0_base);
    EXPECT_EQ(VIC_BASE, mm::vic_base);
    EXPECT_EQ(TIMER01_BASE, mm::timer01_base);
    EXPECT_EQ(TIMER23_BASE, mm::timer23_base);
    EXPECT_EQ(UART0_BASE, mm::uart0_base);
    EXPECT_EQ(IRQ_TIMER01, mm::irq_timer01);
    EXPECT_EQ(IRQ_TIMER23, mm::irq_timer23);
    EXPECT_EQ(IRQ_UART0, mm::irq_uart0);
    EXPECT_EQ(IRQ_CAN0, mm::irq_can0);
    EXPECT_EQ(TIMCLK_HZ, mm::timclk_hz);
    EXPECT_EQ(SYSCTRL_ID_VALUE, sysctrl::id_value);
}

TEST(MemoryMap, BspCanRegistersAgreeWithTheVp)
{
    prepare_kernel();
    vecu_context ctx("ecu0");
    can_controller c("can0", ctx);
    EXPECT_EQ(CAN_ID_VALUE, can_controller::magic);
    EXPECT_EQ(CAN_ID, c.id.offset());
    EXPECT_EQ(CAN_CTRL, c.ctrl.offset());
    EXPECT_EQ(CAN_STATUS, c.status.offset());
    EXPECT_EQ(CAN_INT_STATUS, c.int_status.offset());
    EXPECT_EQ(CAN_INT_ENABLE, c.int_enable.offset());
    EXPECT_EQ(CAN_INT_CLEAR, c.int_clear.offset());
    EXPECT_EQ(CAN_INT_MASKED, c.int_masked.offset());
    EXPECT_EQ(CAN_TX_COUNT, c.tx_count.offset());
    EXPECT_EQ(CAN_RX_COUNT, c.rx_count.offset());
    EXPECT_EQ(CAN_RX_DROPPED, c.rx_dropped.offset());
    EXPECT_EQ(CAN_RX_FILTERED, c.rx_filtered.offset());
    const can_controller::mailbox* mbs[] = {&c.mb0, &c.mb1, &c.mb2};
    for (unsigned n = 0; n < CAN_MAILBOXES; ++n) {
        EXPECT_EQ(CAN_MB(n) + CAN_MB_ID, mbs[n]->frame_id.offset());
        EXPECT_EQ(CAN_MB(n) + CAN_MB_DLC, mbs[n]->dlc.offset());
        EXPECT_EQ(CAN_MB(n) + CAN_MB_DATA_LO, mbs[n]->data_lo.offset());
        EXPECT_EQ(CAN_MB(n) + CAN_MB_DATA_HI, mbs[n]->data_hi.offset());
        EXPECT_EQ(CAN_MB(n) + CAN_MB_CMD, mbs[n]->cmd.offset());
        EXPECT_EQ(CAN_MB(n) + CAN_MB_STATUS, mbs[n]->status.offset());
        EXPECT_EQ(CAN_MB(n) + CAN_MB_TS_LO, mbs[n]->ts_lo.offset());
        EXPECT_EQ(CAN_MB(n) + CAN_MB_TS_HI, mbs[n]->ts_hi.offset());
    }
    EXPECT_EQ(CAN_RX_ID, c.rx_id.offset());
    EXPECT_EQ(CAN_RX_DLC, c.rx_dlc.offset());
    EXPECT_EQ(CAN_RX_DATA_LO, c.rx_data_lo.offset());
    EXPECT_EQ(CAN_RX_DATA_HI, c.rx_data_hi.offset());
    EXPECT_EQ(CAN_RX_TS_LO, c.rx_ts_lo.offset());
    EXPECT_EQ(CAN_RX_TS_HI, c.rx_ts_hi.offset());
    EXPECT_EQ(CAN_RX_POP, c.rx_pop.offset());
    const can_controller::filter* fs[] = {&c.flt0, &c.flt1, &c.flt2, &c.flt3};
    for (unsigned n = 0; n < CAN_FILTERS; ++n) {
        EXPECT_EQ(CAN_FILTER(n) + CAN_FILTER_ID, fs[n]->id.offset());
        EXPECT_EQ(CAN_FILTER(n) + CAN_FILTER_MASK, fs[n]->mask.offset());
        EXPECT_EQ(CAN_FILTER(n) + CAN_FILTER_CTRL, fs[n]->ctrl.offset());
    }
    EXPECT_EQ(CAN_MAILBOXES, can_controller::mailboxes);
    EXPECT_EQ(CAN_RX_FIFO_DEPTH, can_controller::rx_fifo_depth);
    EXPECT_EQ(CAN_FILTERS, can_controller::filters);
    EXPECT_EQ(CAN_CTRL_ENABLE, can_controller::ctrl_enable);
    EXPECT_EQ(CAN_CTRL_LOOPBACK, can_controller::ctrl_loopback);
    EXPECT_EQ(CAN_STATUS_RX_PENDING, can_controller::status_rx_pending);
    EXPECT_EQ(CAN_STATUS_RX_OVERFLOW, can_controller::status_rx_overflow);
    EXPECT_EQ(CAN_STATUS_TX_BUSY, can_controller::status_tx_busy);
    EXPECT_EQ(CAN_STATUS_RX_LEVEL(5u << can_controller::status_rx_level_shift), 5u);
    EXPECT_EQ(CAN_INT_TX_DONE(0), can_controller::int_tx_done0);
    EXPECT_EQ(CAN_INT_RX_PENDING, can_controller::int_rx_pending);
    EXPECT_EQ(CAN_INT_RX_OVERFLOW, can_controller::int_rx_overflow);
    EXPECT_EQ(CAN_INT_ERROR, can_controller::int_error);
    EXPECT_EQ(CAN_ID_IDE, can_controller::id_ide);
    EXPECT_EQ(CAN_ID_RTR, can_controller::id_rtr);
    EXPECT_EQ(CAN_CMD_REQUEST, can_controller::cmd_request);
    EXPECT_EQ(CAN_CMD_ABORT, can_controller::cmd_abort);
    EXPECT_EQ(CAN_MB_PENDING, can_controller::mb_pending);
    EXPECT_EQ(CAN_MB_DONE, can_controller::mb_done);
    EXPECT_EQ(CAN_MB_ABORTED, can_controller::mb_aborted);
    EXPECT_EQ(CAN_MB_ERROR, can_controller::mb_error);
}

TEST_F(PeripheralTest, UnimplementedOffsetsAndBitsAreLoggedOnce)
{
    uart_pl011 uart("uart0", ctx);
    attach(uart);
    EXPECT_EQ(driver->read(0x100), 0u); // nothing there
    driver->read(0x100);
    driver->write(0x048, 0x3); // DMACR: DMA not modelled
    driver->write(0x018, 0x1); // FR is read-only
    const std::string log = ctx.log_history();
    EXPECT_NE(log.find("read of unimplemented offset 0x100 returns 0"), std::string::npos) << log;
    EXPECT_EQ(log.find("0x100"), log.rfind("0x100")) << "logged twice:\n" << log;
    EXPECT_NE(log.find("DMACR sets unimplemented bits 0x00000003"), std::string::npos) << log;
    EXPECT_NE(log.find("read-only register FR"), std::string::npos) << log;
    EXPECT_NE(log.find("ecu0.uart0: warning"), std::string::npos) << log;
}

TEST_F(PeripheralTest, Pl011TransmitsBytesAndRaisesItsInterrupts)
{
    uart_pl011 uart("uart0", ctx);
    irq_input line;
    uart.irq.bind(line);
    attach(uart);
    EXPECT_EQ(driver->read(0xFE0), 0x11u); // PrimeCell IDs
    EXPECT_EQ(driver->read(0xFF0), 0x0Du);
    EXPECT_EQ(driver->read(0x018) & 0x90u, 0x90u); // TXFE | RXFE
    driver->write(0x030, 0x301);                   // UARTEN | TXE | RXE
    for (char c : std::string("hi\n")) driver->write(0x000, static_cast<unsigned char>(c), at(1us), 1);
    EXPECT_EQ(uart.take_output(), "hi\n");
    EXPECT_FALSE(line.level());
    driver->write(0x038, uart_pl011::int_tx); // TX interrupt enabled: the FIFO is empty
    EXPECT_TRUE(line.level());
    driver->write(0x044, uart_pl011::int_tx); // ICR
    EXPECT_FALSE(line.level());
    // Receive: RXIM, a byte arrives, the firmware reads it.
    driver->write(0x038, uart_pl011::int_rx);
    uart.receive("ok");
    EXPECT_TRUE(line.level());
    EXPECT_EQ(driver->read(0x018) & 0x10u, 0u); // RXFE clear
    EXPECT_EQ(driver->read(0x000), static_cast<std::uint32_t>('o'));
    EXPECT_EQ(driver->read(0x000), static_cast<std::uint32_t>('k'));
    EXPECT_FALSE(line.level());
    EXPECT_EQ(driver->read(0x000), 0u);
}

TEST_F(PeripheralTest, Pl190PrioritiesMaskLowerRequestsUntilEndOfService)
{
    vic_pl190 vic("vic", ctx);
    irq_input irq, fiq;
    vic.irq.bind(irq);
    vic.fiq.bind(fiq);
    attach(vic);
    EXPECT_EQ(driver->read(0xFE0), 0x90u);
    driver->write(0x100, 0xA000); // slot 0: source 5 (high)
    driver->write(0x200, 0x20 | 5);
    driver->write(0x104, 0xB000); // slot 1: source 4 (low)
    driver->write(0x204, 0x20 | 4);
    driver->write(0x034, 0xD000); // default vector
    driver->write(0x010, (1u << 4) | (1u << 5) | (1u << 9));

    vic.source[4].drive(true);
    EXPECT_TRUE(irq.level());
    EXPECT_EQ(driver->read(0x000), 1u << 4);  // IRQSTATUS
    EXPECT_EQ(driver->read(0x030), 0xB000u);  // acknowledge the low one
    EXPECT_EQ(vic.current_priority(), 1u);
    EXPECT_FALSE(irq.level()) << "the low priority is in service: masked";
    vic.source[5].drive(true);
    EXPECT_TRUE(irq.level()) << "a higher priority preempts";
    EXPECT_EQ(driver->read(0x030), 0xA000u);
    EXPECT_EQ(vic.current_priority(), 0u);
    EXPECT_FALSE(irq.level());
    vic.source[5].drive(false);
    driver->write(0x030, 0); // end of the high one: back to the low one's level
    EXPECT_EQ(vic.current_priority(), 1u);
    EXPECT_FALSE(irq.level()) << "source 4 is still in service";
    driver->write(0x030, 0);
    EXPECT_EQ(vic.current_priority(), 17u);
    EXPECT_TRUE(irq.level()) << "source 4 is still asserted";
    vic.source[4].drive(false);
    EXPECT_FALSE(irq.level());

    // A source without a vector slot uses the default vector.
    vic.source[9].drive(true);
    EXPECT_EQ(driver->read(0x030), 0xD000u);
    EXPECT_EQ(vic.current_priority(), 16u);
    driver->write(0x030, 0);
    vic.source[9].drive(false);

    // Software interrupts and FIQ selection.
    driver->write(0x018, 1u << 5); // SOFTINT
    EXPECT_TRUE(irq.level());
    EXPECT_EQ(driver->read(0x008), 1u << 5); // RAWINTR
    driver->write(0x01C, 1u << 5);
    EXPECT_FALSE(irq.level());
    driver->write(0x00C, 1u << 4); // source 4 → FIQ
    vic.source[4].drive(true);
    EXPECT_TRUE(fiq.level());
    EXPECT_FALSE(irq.level());
    EXPECT_EQ(driver->read(0x004), 1u << 4); // FIQSTATUS
    driver->write(0x014, 1u << 4);           // INTENCLEAR
    EXPECT_FALSE(fiq.level());
}

TEST_F(PeripheralTest, Sp804PeriodicTimerExpiresAtExactTimes)
{
    timer_sp804 timer("timer01", ctx, 1'000'000);
    irq_input line;
    timer.irq.bind(line);
    attach(timer);
    EXPECT_EQ(driver->read(0xFE0), 0x04u);
    EXPECT_EQ(driver->read(0x08), 0x20u); // control reset value: IntEnable
    const sim_time t0 = at(5us);
    driver->write(0x00, 1000, t0);       // Load: 1000 ticks = 1 ms
    driver->write(0x08, 0xE2, t0);       // enable, periodic, IntEnable, 32-bit
    EXPECT_EQ(ctx.events().next(), t0 + 1ms);
    EXPECT_EQ(driver->read(0x04, t0 + 250us), 750u); // lazily computed counter
    EXPECT_EQ(driver->read(0x04, t0 + 250500ns), 750u);
    ctx.events().run_due(t0 + 1ms);
    EXPECT_TRUE(line.level());
    EXPECT_EQ(driver->read(0x10, t0 + 1ms), 1u); // RIS
    EXPECT_EQ(driver->read(0x14, t0 + 1ms), 1u); // MIS
    driver->write(0x0C, 1, t0 + 1ms + 3us);      // IntClr
    EXPECT_FALSE(line.level());
    EXPECT_EQ(ctx.events().next(), t0 + 2ms) << "periodic: reloads without drift";
    EXPECT_EQ(driver->read(0x04, t0 + 1500us), 500u);
    // BGLoad changes the next period only.
    driver->write(0x18, 100, t0 + 1600us);
    EXPECT_EQ(ctx.events().next(), t0 + 2ms);
    ctx.events().run_due(t0 + 2ms);
    EXPECT_EQ(ctx.events().next(), t0 + 2100us);
    // Disabling freezes the counter.
    driver->write(0x08, 0x62, t0 + 2050us);
    EXPECT_FALSE(ctx.events().next().has_value());
    EXPECT_EQ(driver->read(0x04, t0 + 5ms), 50u);
}

TEST_F(PeripheralTest, Sp804OneShotPrescaleAnd16BitModes)
{
    timer_sp804 timer("timer23", ctx, 1'000'000);
    irq_input line;
    timer.irq.bind(line);
    attach(timer);
    // Timer 2 (offset 0x20): one-shot, prescale 16, 32-bit: 10 ticks of 16 µs.
    driver->write(0x20, 10, at(0us));
    driver->write(0x28, 0x80 | 0x20 | 0x04 | 0x02 | 0x01, at(0us));
    EXPECT_EQ(ctx.events().next(), at(160us));
    ctx.events().run_due(at(160us));
    EXPECT_TRUE(line.level());
    EXPECT_FALSE(ctx.events().next().has_value()) << "one-shot stops at zero";
    EXPECT_EQ(driver->read(0x24, at(1ms)), 0u);
    driver->write(0x2C, 1, at(1ms));
    EXPECT_FALSE(line.level());
    // Timer 1: free-running 16-bit wraps to 0xFFFF; with interrupts masked the line stays low.
    driver->write(0x00, 3, at(1ms));
    driver->write(0x08, 0x80, at(1ms)); // enable, free-running, 16-bit, no IntEnable
    EXPECT_EQ(ctx.events().next(), at(1003us));
    ctx.events().run_due(at(1003us));
    EXPECT_FALSE(line.level());
    EXPECT_EQ(driver->read(0x10, at(1003us)), 1u);
    EXPECT_EQ(driver->read(0x04, at(1004us)), 0xFFFEu);
    EXPECT_EQ(ctx.events().next(), at(1003us) + 65535us);
}

TEST_F(PeripheralTest, Sp804CounterRunsOnFromTheReloadAfterTheInterrupt)
{
    // TRM: at zero the periodic counter reloads TimerXLoad and goes on decrementing at TIMCLK, so a read after the
    // interrupt shows Load minus the ticks since it (prescaled), not Load until the interrupt is cleared.
    timer_sp804 timer("timer01", ctx, 1'000'000);
    irq_input line;
    timer.irq.bind(line);
    attach(timer);
    driver->write(0x00, 1000, at(0us));
    driver->write(0x08, 0xE2, at(0us)); // periodic, 32-bit, prescale 1: 1 µs ticks
    ctx.events().run_due(at(1ms));
    ASSERT_TRUE(line.level());
    EXPECT_EQ(driver->read(0x04, at(1ms)), 1000u) << "reloaded at the interrupt";
    EXPECT_EQ(driver->read(0x04, at(1ms + 999ns)), 1000u) << "less than one tick later";
    EXPECT_EQ(driver->read(0x04, at(1ms + 1us)), 999u);
    EXPECT_EQ(driver->read(0x04, at(1ms + 37us)), 963u) << "the interrupt is still pending: counting goes on";
    driver->write(0x0C, 1, at(1ms + 40us));
    EXPECT_EQ(driver->read(0x04, at(1ms + 40us)), 960u) << "clearing the interrupt does not touch the counter";
    // An expiry noticed late (the CPU ran past it to the end of its block) still reloaded at its own time.
    ctx.events().run_due(at(2ms + 300us));
    EXPECT_EQ(driver->read(0x04, at(2ms + 300us)), 700u);
    EXPECT_EQ(ctx.events().next(), at(3ms));
    // Prescale 16: Load 100 = 1.6 ms; 40 µs after the interrupt the counter is 2 ticks (of 16 µs) down.
    driver->write(0x28, 0xE6, at(3ms)); // timer 2: periodic, 32-bit, ÷16
    driver->write(0x20, 100, at(3ms));
    ctx.events().run_due(at(4600us));
    EXPECT_EQ(driver->read(0x24, at(4600us + 40us)), 98u);
    EXPECT_EQ(driver->read(0x24, at(4600us + 47us)), 98u);
    EXPECT_EQ(driver->read(0x24, at(4600us + 48us)), 97u);
}

TEST_F(PeripheralTest, Sp804LoadWrittenBeforeThe32BitModeKeepsAll32Bits)
{
    timer_sp804 timer("timer01", ctx, 1'000'000);
    irq_input line;
    timer.irq.bind(line);
    attach(timer);
    // In 16-bit mode bits 15:0 count and bits 31:16 stay as loaded (TRM: not cleared in 16-bit mode).
    driver->write(0x28, 0xA0, at(0us));     // timer 2: enabled, free-running, 16-bit, IntEnable
    driver->write(0x20, 0x1'0010, at(0us)); // 16 ticks to count
    EXPECT_EQ(driver->read(0x24, at(5us)), 0x1'000Bu);
    EXPECT_EQ(ctx.events().next(), at(16us));
    ctx.events().run_due(at(16us));
    EXPECT_TRUE(line.level());
    EXPECT_EQ(driver->read(0x24, at(17us)), 0x1'FFFEu) << "free-running 16-bit wraps the low half to 0xFFFF";
    driver->write(0x28, 0, at(20us));
    driver->write(0x2C, 1, at(20us));
    // The BSP's order (bsp/src/drivers.c): Control 0 (16-bit, disabled), Load, then Control with 32-bit mode. The
    // counter must start from the whole Load (the first period was Load mod 65536 ticks before).
    driver->write(0x08, 0, at(1ms));
    driver->write(0x00, 100'000, at(1ms));
    EXPECT_EQ(driver->read(0x04, at(1ms)), 100'000u) << "TRM: Value reflects a Load write at once";
    driver->write(0x08, 0xE2, at(1ms));
    EXPECT_EQ(ctx.events().next(), at(101ms)) << "first period: all 100000 ticks";
    EXPECT_EQ(driver->read(0x04, at(51ms)), 50'000u);
    ctx.events().run_due(at(101ms));
    EXPECT_EQ(ctx.events().next(), at(201ms));
}

namespace {
/// A SystemC testbench: an SC_THREAD that waits and accesses the timer at the kernel time.
struct timer_bench : sc_core::sc_module {
    SC_HAS_PROCESS(timer_bench);
    timer_bench(sc_core::sc_module_name n, test::tlm_driver& d) : sc_core::sc_module(n), drv(d) { SC_THREAD(run); }
    void run()
    {
        const auto now = [] { return kernel_time(); };
        drv.ctx.set_quantum_start(now());
        drv.write(0x00, 100, now());
        drv.write(0x08, 0xE2, now());
        for (int i = 0; i < 3; ++i) {
            sc_core::wait(sc_core::sc_time(30, sc_core::SC_US));
            drv.ctx.set_quantum_start(now());
            values.push_back(drv.read(0x04, now()));
        }
    }
    test::tlm_driver& drv;
    std::vector<std::uint32_t> values;
};
} // namespace

TEST_F(PeripheralTest, Sp804TimerWithAnSCThreadAndKernelTime)
{
#if defined(ADAS_SANITIZE_ADDRESS) || defined(ADAS_SANITIZE_THREAD)
    // Debian's SystemC runs SC_THREADs on QuickThreads coroutines, which switch stacks without telling the
    // sanitizers: under ASan the stale stack poisoning then fails a later test with a false stack-use-after-scope,
    // and TSan cannot follow the switches either (docs/sanitizers.md).
    GTEST_SKIP() << "SC_THREAD coroutines are invisible to ASan and TSan";
#endif
    timer_sp804 timer("timer01", ctx, 1'000'000);
    test::tlm_driver drv("driver", ctx);
    drv.out.bind(timer.in);
    timer_bench bench("bench", drv);
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_US));
    EXPECT_EQ(bench.values, (std::vector<std::uint32_t>{70u, 40u, 10u}));
    EXPECT_EQ(ctx.events().next(), at(100us));
}

TEST_F(PeripheralTest, SysctrlCountsCyclesTracesAndExits)
{
    std::optional<std::uint32_t> exit_code;
    sysctrl sc("sysctrl", ctx, quantum_keeper(100'000'000), 16u << 20, [&](std::uint32_t c) { exit_code = c; });
    attach(sc);
    EXPECT_EQ(driver->read(0x00), sysctrl::id_value);
    EXPECT_EQ(driver->read(0x20), 100'000'000u);
    EXPECT_EQ(driver->read(0x24), 16u << 20);
    ctx.set_quantum_start(at(50s));
    const sim_time t = at(50s + 1us);
    EXPECT_EQ(driver->read(0x0C, t), static_cast<std::uint32_t>(5'000'000'100ull)); // CYCLE_LO latches HI
    EXPECT_EQ(driver->read(0x10, at(60s)), 1u);                                      // the latched high word
    EXPECT_EQ(driver->read(0x14, t), static_cast<std::uint32_t>(50'000'001'000ull));
    EXPECT_EQ(driver->read(0x18, t), static_cast<std::uint32_t>(50'000'001'000ull >> 32));
    driver->write(0x1C, 0xCAFE, t);
    const auto trace = sc.take_trace();
    ASSERT_EQ(trace.size(), 1u);
    EXPECT_EQ(trace[0].value, 0xCAFEu);
    EXPECT_EQ(trace[0].time, t);
    driver->write(0x08, 7, t);
    EXPECT_EQ(exit_code, 7u);
}

TEST_F(PeripheralTest, RouterDecodesAndRejectsHoles)
{
    router bus("bus");
    sysctrl sc("sysctrl", ctx, quantum_keeper(100'000'000), 1u << 20, nullptr);
    uart_pl011 uart("uart0", ctx);
    bus.map(memory_map::sysctrl_base, 0x1000, sc.in, "sysctrl");
    bus.map(memory_map::uart0_base, 0x1000, uart.in, "uart0");
    EXPECT_THROW(bus.map(memory_map::uart0_base + 0x800, 0x1000, uart.in, "again"), adas::error);
    attach(bus);
    EXPECT_EQ(driver->read(memory_map::sysctrl_base), sysctrl::id_value);
    EXPECT_EQ(driver->read(memory_map::uart0_base + 0xFE0), 0x11u);
    driver->read(0x2000'0000);
    EXPECT_EQ(driver->last_status, tlm::TLM_ADDRESS_ERROR_RESPONSE);
}
