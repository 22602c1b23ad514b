/* SCC: ATC and LKA bare metal on two vECUs (docs/adas-apps.md, "System configurations"); build with ROLE_ATC (ecu1)
 * or ROLE_LKA (ecu2). Everything happens in the CAN receive interrupt, the main loop only waits (WFI).
 *   ecu1 (ATC): RBS_Driver updates the throttle and forwards lka_mode/lane_select in ATC_Status; RBS_Powertrain
 *     (after RBS_Driver in a cycle) runs atc_step at the simulated time and sends ATC_Gear. Both frames go out once
 *     per residual-bus cycle, adas.dbc's GenMsgCycleTime.
 *   ecu2 (LKA): RBS_LaneGeometry updates the LKA inputs, ATC_Status its mode and lane; RBS_LaneAngles (the last
 *     lane frame of a cycle) runs lka_step and sends LKA_Steering.
 * The mode therefore reaches the LKA through one inter-vECU CAN hop (RBS → ecu1 → ecu2). */
#include <stdint.h>

#include "bsp/bsp.h"
#include "sc_calibration.h"
#include "sc_frames.h"

#if defined(ROLE_ATC)
#include "adas_apps/atc.h"
#elif defined(ROLE_LKA)
#include "adas_apps/lka.h"
#else
#error "define ROLE_ATC or ROLE_LKA"
#endif

static volatile uint32_t tx_busy; /* frames not sent: all mailboxes busy */

static void send(uint32_t id, unsigned dlc, const uint8_t data[8])
{
    struct can_msg m = {.id = id, .dlc = (uint8_t)dlc};
    for (unsigned i = 0; i < 8; ++i) m.data[i] = data[i];
    if (can_send(&m) < 0) ++tx_busy;
}

#if defined(ROLE_ATC)
static atc_params atc_p;
static atc_state atc_s;
static atc_inputs atc_in;

static double now_s(void) { return (double)sysctrl_time_ns() * 1e-9; }

static void run_atc(void)
{
    const sc_atc_gear f = {atc_step(&atc_p, &atc_s, &atc_in, now_s())};
    uint8_t d[8];
    send(SC_ID_ATC_GEAR, sc_pack_atc_gear(&f, d), d);
}

static void on_frame(const struct can_msg* m)
{
    if (m->id == SC_ID_RBS_DRIVER) {
        sc_rbs_driver r;
        sc_unpack_rbs_driver(m->data, &r);
        const sc_atc_status st = {r.lka_mode, r.lane_select};
        uint8_t d[8];
        send(SC_ID_ATC_STATUS, sc_pack_atc_status(&st, d), d);
        atc_in.throttle = r.throttle;
    } else if (m->id == SC_ID_RBS_POWERTRAIN) {
        sc_rbs_powertrain p;
        sc_unpack_rbs_powertrain(m->data, &p);
        atc_in.engine_rpm = p.engine_rpm;
        atc_in.clutch_released = p.clutch_released;
        run_atc();
    }
}

static void init_app(void)
{
    sc_calibrated_atc_params(&atc_p);
    atc_init(&atc_s, now_s());
    atc_in = (atc_inputs){.engine_rpm = 0, .clutch_released = 1, .throttle = 0};
    can_set_filter(0, SC_ID_RBS_DRIVER, 0x7FF, 0);
    can_set_filter(1, SC_ID_RBS_POWERTRAIN, 0x7FF, 0);
}
#else
static lka_params lka_p;
static lka_state lka_s;
static lka_inputs lka_in;

static void on_frame(const struct can_msg* m)
{
    if (m->id == SC_ID_RBS_LANE_GEOMETRY) {
        sc_rbs_lane_geometry g;
        sc_unpack_rbs_lane_geometry(m->data, &g);
        lka_in.d_left = g.lane_d_left;
        lka_in.d_right = g.lane_d_right;
        lka_in.lane_width = g.lane_width;
        lka_in.road_width = g.road_width;
    } else if (m->id == SC_ID_ATC_STATUS) {
        sc_atc_status st;
        sc_unpack_atc_status(m->data, &st);
        lka_in.mode = st.fwd_lka_mode;
        lka_in.lane_select = st.fwd_lane_select;
    } else if (m->id == SC_ID_RBS_LANE_ANGLES) {
        sc_rbs_lane_angles a;
        sc_unpack_rbs_lane_angles(m->data, &a);
        lka_in.veh_road_angle = a.veh_road_angle;
        lka_in.seg_rel_yaw = a.seg_rel_yaw;
        lka_outputs o = lka_step(&lka_p, &lka_s, &lka_in);
        sc_lka_after_step(&o); /* calibration: lka_enable, lka_test_load */
        const sc_lka_steering f = {o.steer, o.active};
        uint8_t d[8];
        send(SC_ID_LKA_STEERING, sc_pack_lka_steering(&f, d), d);
    }
}

static void init_app(void)
{
    sc_calibrated_lka_params(&lka_p);
    lka_init(&lka_s);
    lka_in = (lka_inputs){.lane_width = -1, .road_width = -1, .d_left = -1, .d_right = -1, .mode = LKA_OFF};
    can_set_filter(0, SC_ID_RBS_LANE_GEOMETRY, 0x7FE, 0); /* 0x200, 0x201 */
    can_set_filter(1, SC_ID_ATC_STATUS, 0x7FF, 0);
}
#endif

static void on_can(void)
{
    struct can_msg m;
    while (can_receive(&m))
        if (!m.extended && !m.remote) on_frame(&m);
    can_clear_irq(CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2) | CAN_INT_RX_OVERFLOW);
}

int main(void)
{
    if (can_init(0) != 0) return 1;
    init_app();
    vic_attach(IRQ_CAN0, 0, on_can);
    can_enable_irq(CAN_INT_RX_PENDING);
    irq_enable();
    for (;;) wfi();
}
