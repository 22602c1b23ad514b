/* SCA: LKA and ATC bare metal on one vECU (docs/adas-apps.md, "System configurations"). Everything happens in the
 * CAN receive interrupt, the main loop only waits (WFI):
 *   RBS_LaneGeometry, RBS_LaneAngles, RBS_Driver update the LKA inputs; RBS_LaneAngles (the last lane frame of a
 *   cycle: the residual bus sends 0x200 before 0x201) runs lka_step and sends LKA_Steering.
 *   RBS_Driver updates the throttle (and the LKA's mode and lane); RBS_Powertrain (the last frame of a cycle, after
 *   RBS_Driver) updates engine speed and clutch, runs atc_step at the simulated time and sends ATC_Gear: once per
 *   residual-bus cycle, adas.dbc's GenMsgCycleTime for ATC_Gear.
 * The frames are packed and unpacked by ecu_apps/sc/common/sc_frames.c. */
#include <stdint.h>

#include "adas_apps/atc.h"
#include "adas_apps/lka.h"
#include "bsp/bsp.h"
#include "sc_calibration.h"
#include "sc_frames.h"

static lka_params lka_p;
static lka_state lka_s;
static lka_inputs lka_in;
static atc_params atc_p;
static atc_state atc_s;
static atc_inputs atc_in;
static volatile uint32_t tx_busy;     /* frames not sent: all mailboxes busy */
static volatile uint32_t lka_runs, atc_runs;

/* Simulated time from the system controller, s. */
static double now_s(void) { return (double)sysctrl_time_ns() * 1e-9; }

static void send(uint32_t id, unsigned dlc, const uint8_t data[8])
{
    struct can_msg m = {.id = id, .dlc = (uint8_t)dlc};
    for (unsigned i = 0; i < 8; ++i) m.data[i] = data[i];
    if (can_send(&m) < 0) ++tx_busy;
}

static void run_lka(void)
{
    lka_outputs o = lka_step(&lka_p, &lka_s, &lka_in);
    sc_lka_after_step(&o); /* calibration: lka_enable, lka_test_load */
    const sc_lka_steering f = {o.steer, o.active};
    uint8_t d[8];
    send(SC_ID_LKA_STEERING, sc_pack_lka_steering(&f, d), d);
    ++lka_runs;
}

static void run_atc(void)
{
    const sc_atc_gear f = {atc_step(&atc_p, &atc_s, &atc_in, now_s())};
    ++atc_runs;
    uint8_t d[8];
    send(SC_ID_ATC_GEAR, sc_pack_atc_gear(&f, d), d);
}

static void on_frame(const struct can_msg* m)
{
    switch (m->id) {
    case SC_ID_RBS_LANE_GEOMETRY: {
        sc_rbs_lane_geometry g;
        sc_unpack_rbs_lane_geometry(m->data, &g);
        lka_in.d_left = g.lane_d_left;
        lka_in.d_right = g.lane_d_right;
        lka_in.lane_width = g.lane_width;
        lka_in.road_width = g.road_width;
        break;
    }
    case SC_ID_RBS_LANE_ANGLES: {
        sc_rbs_lane_angles a;
        sc_unpack_rbs_lane_angles(m->data, &a);
        lka_in.veh_road_angle = a.veh_road_angle;
        lka_in.seg_rel_yaw = a.seg_rel_yaw;
        run_lka();
        break;
    }
    case SC_ID_RBS_DRIVER: {
        sc_rbs_driver r;
        sc_unpack_rbs_driver(m->data, &r);
        lka_in.mode = r.lka_mode;
        lka_in.lane_select = r.lane_select;
        atc_in.throttle = r.throttle;
        break;
    }
    case SC_ID_RBS_POWERTRAIN: {
        sc_rbs_powertrain p;
        sc_unpack_rbs_powertrain(m->data, &p);
        atc_in.engine_rpm = p.engine_rpm;
        atc_in.clutch_released = p.clutch_released;
        run_atc();
        break;
    }
    default:
        break;
    }
}

static void on_can(void)
{
    struct can_msg m;
    while (can_receive(&m))
        if (!m.extended && !m.remote) on_frame(&m);
    can_clear_irq(CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2) | CAN_INT_RX_OVERFLOW);
}

int main(void)
{
    sc_calibrated_lka_params(&lka_p);
    lka_init(&lka_s);
    lka_in = (lka_inputs){.lane_width = -1, .road_width = -1, .d_left = -1, .d_right = -1, .mode = LKA_OFF};
    sc_calibrated_atc_params(&atc_p);
    atc_init(&atc_s, now_s());
    atc_in = (atc_inputs){.engine_rpm = 0, .clutch_released = 1, .throttle = 0};
    if (can_init(0) != 0) return 1;
    can_set_filter(0, SC_ID_RBS_LANE_GEOMETRY, 0x7FE, 0); /* 0x200, 0x201 */
    can_set_filter(1, SC_ID_RBS_DRIVER, 0x7FF, 0);
    can_set_filter(2, SC_ID_RBS_POWERTRAIN, 0x7FF, 0);
    vic_attach(IRQ_CAN0, 0, on_can);
    can_enable_irq(CAN_INT_RX_PENDING);
    irq_enable();
    for (;;) wfi();
}
