/* Residual-bus echo (tests/vp/test_vp_fmu.cpp): answers the residual bus's frames of ecu_apps/dbc/adas.dbc with a
 * known function of their signals, in raw values, so the test can predict vp.fmu's outputs exactly.
 *   ROLE_LKA: RBS_LaneGeometry (0x200) → LKA_Steering (0x100):
 *             steer_adas raw = lane_d_left raw − lane_d_right raw (both ×0.001 m − 1 m, steer ×0.0001 rad:
 *             steer_adas = 0.1 · (lane_d_left − lane_d_right)), adas_steer_active = 1.
 *   ROLE_ATC: RBS_Driver (0x210) → ATC_Gear (0x110): gear_cmd = lka_mode − 1 (signed 8 bits).
 * Answers every frame from the receive interrupt and never exits (the co-simulation decides the end). */
#include <stdint.h>

#include "bsp/bsp.h"

#if defined(ROLE_LKA)
#define REQUEST_ID 0x200u
#elif defined(ROLE_ATC)
#define REQUEST_ID 0x210u
#else
#error "define ROLE_LKA or ROLE_ATC"
#endif

static volatile uint32_t answers, busy;

#if defined(ROLE_LKA)
static uint16_t le16(const uint8_t* p) { return (uint16_t)(p[0] | (p[1] << 8)); }
#endif

static void answer(const struct can_msg* m)
{
#if defined(ROLE_LKA)
    const int32_t steer = (int32_t)le16(&m->data[0]) - (int32_t)le16(&m->data[2]);
    struct can_msg a = {.id = 0x100, .dlc = 3};
    a.data[0] = (uint8_t)(steer & 0xFF);
    a.data[1] = (uint8_t)((steer >> 8) & 0xFF);
    a.data[2] = 1; /* adas_steer_active */
#else
    const int8_t gear = (int8_t)(m->data[0] - 1);
    struct can_msg a = {.id = 0x110, .dlc = 1};
    a.data[0] = (uint8_t)gear;
#endif
    if (can_send(&a) < 0) ++busy;
    else ++answers;
}

static void on_can(void)
{
    struct can_msg m;
    while (can_receive(&m))
        if (m.id == REQUEST_ID && !m.extended && !m.remote) answer(&m);
    can_clear_irq(CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2));
}

int main(void)
{
    if (can_init(0) != 0) return 1;
    can_set_filter(0, REQUEST_ID, 0x7FF, 0);
    vic_attach(IRQ_CAN0, 0, on_can);
    can_enable_irq(CAN_INT_RX_PENDING);
    irq_enable();
    for (;;) wfi();
}
