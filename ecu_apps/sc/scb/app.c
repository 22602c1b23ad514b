/* LKA and ATC as OSEK tasks (docs/adas-apps.md, "SCB" and "SCD"). One source for three vECU images:
 *   SCB (app.oil):            SC_WITH_ATC and SC_WITH_LKA: both functions on one vECU;
 *   SCD ecu1 (../scd/ecu1.oil): SC_WITH_ATC: ATC, and it forwards the driver's lka_mode/lane_select in ATC_Status;
 *   SCD ecu2 (../scd/ecu2.oil): SC_WITH_LKA and SC_LKA_MODE_FROM_STATUS: LKA, its mode from ATC_Status.
 * Data path: the CAN receive ISR (category 2, VIC source 24) only moves frames from the controller's FIFO into a
 * ring and sets the event FrameEvent of the extended task Rx; Rx decodes them (sc_frames.h) into the shared signal
 * buffer under the resource Signals. ATC and LKA, activated by 2 ms cyclic alarms (adas.dbc's GenMsgCycleTime of
 * the frames they send), take a consistent copy of the buffer under the same resource, run atc_step()/lka_step()
 * and send ATC_Gear (+ ATC_Status) / LKA_Steering once per job. The alarms expire one tick after StartOS and then
 * every 2 ms: just after the quantum boundary at which the frames the residual bus sent 1 ms before arrive. Rx
 * has the highest priority, so fresh frames are decoded before the tasks run; the resource's ceiling is Rx's
 * priority, so Rx cannot update the buffer while a task copies it. Between jobs the OS idle loop sleeps (WFI). */
#include <stdint.h>

#include "adas_apps/atc.h"
#include "adas_apps/lka.h"
#include "bsp/bsp.h"
#include "os.h"
#include "sc_calibration.h"
#include "sc_frames.h"

#if !defined(SC_WITH_ATC) && !defined(SC_WITH_LKA)
#error "define SC_WITH_ATC and/or SC_WITH_LKA"
#endif

/* Ring of received frames: written only by the ISR (head), read only by Rx (tail); 32 frames are 4 ms of the
 * residual bus's traffic, far more than Rx ever lags behind. */
#define RING_SIZE 32u
static struct can_msg ring[RING_SIZE];
static volatile uint32_t ring_head, ring_tail, ring_lost;

/* The decoded signals (the shared buffer, protected by RESOURCE Signals). Before the first frame: the DBC's
 * initial values (lane distances -1 = not seen, the rest 0) as in the residual bus. */
typedef struct {
    sc_rbs_lane_geometry geometry;
    sc_rbs_lane_angles angles;
    sc_rbs_driver driver;
    sc_rbs_powertrain powertrain;
    sc_atc_status status;
} signal_buffer;
static signal_buffer signals = {.geometry = {-1, -1, -1, -1}};

static volatile uint32_t frames_decoded, send_busy;

static void send(uint32_t id, const uint8_t data[8], unsigned dlc)
{
    struct can_msg m = {.id = id, .dlc = (uint8_t)dlc};
    for (unsigned i = 0; i < 8; ++i) m.data[i] = data[i];
    if (can_send(&m) < 0) ++send_busy;
}

/* Takes a consistent copy of the shared buffer. */
static void snapshot(signal_buffer* copy)
{
    GetResource(Signals);
    *copy = signals;
    ReleaseResource(Signals);
}

ISR(CanRx)
{
    struct can_msg m;
    while (can_receive(&m)) {
        const uint32_t head = ring_head;
        if (head - ring_tail >= RING_SIZE) {
            ++ring_lost;
            continue;
        }
        ring[head % RING_SIZE] = m;
        ring_head = head + 1;
    }
    can_clear_irq(CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2) | CAN_INT_RX_OVERFLOW);
    SetEvent(Rx, FrameEvent);
}

/* Decodes one frame into the buffer (called with the resource held). */
static void decode(const struct can_msg* m)
{
    if (m->extended || m->remote) return;
    switch (m->id) {
#if defined(SC_WITH_LKA)
    case SC_ID_RBS_LANE_GEOMETRY: sc_unpack_rbs_lane_geometry(m->data, &signals.geometry); break;
    case SC_ID_RBS_LANE_ANGLES: sc_unpack_rbs_lane_angles(m->data, &signals.angles); break;
#endif
#if defined(SC_LKA_MODE_FROM_STATUS)
    case SC_ID_ATC_STATUS: sc_unpack_atc_status(m->data, &signals.status); break;
#else
    case SC_ID_RBS_DRIVER: sc_unpack_rbs_driver(m->data, &signals.driver); break;
#endif
#if defined(SC_WITH_ATC)
    case SC_ID_RBS_POWERTRAIN: sc_unpack_rbs_powertrain(m->data, &signals.powertrain); break;
#endif
    default: return;
    }
    ++frames_decoded;
}

TASK(Rx)
{
    for (;;) {
        WaitEvent(FrameEvent);
        ClearEvent(FrameEvent);
        GetResource(Signals);
        while (ring_tail != ring_head) {
            decode(&ring[ring_tail % RING_SIZE]);
            ring_tail = ring_tail + 1;
        }
        ReleaseResource(Signals);
    }
}

#if defined(SC_WITH_ATC)
static atc_params atc_p;
static atc_state atc_s;
static uint32_t atc_jobs;

TASK(ATC)
{
    signal_buffer in;
    snapshot(&in);
    /* ATC's clock: the alarm's schedule from the OIL file (first expiry, then every cycle, in counter ticks). */
    const uint32_t tick = OSALARMTIME_AtcAlarm + atc_jobs++ * OSCYCLETIME_AtcAlarm;
    const double now = (double)tick * (double)OSTICKDURATION * 1e-9;
    const atc_inputs ai = {.engine_rpm = in.powertrain.engine_rpm,
                           .clutch_released = in.powertrain.clutch_released,
                           .throttle = in.driver.throttle};
    uint8_t data[8];
    const sc_atc_gear gear = {.gear_cmd = atc_step(&atc_p, &atc_s, &ai, now)};
    send(SC_ID_ATC_GEAR, data, sc_pack_atc_gear(&gear, data));
#if !defined(SC_WITH_LKA)
    const sc_atc_status status = {.fwd_lka_mode = in.driver.lka_mode, .fwd_lane_select = in.driver.lane_select};
    send(SC_ID_ATC_STATUS, data, sc_pack_atc_status(&status, data));
#endif
    TerminateTask();
}
#endif

#if defined(SC_WITH_LKA)
static lka_params lka_p;
static lka_state lka_s;

TASK(LKA)
{
    signal_buffer in;
    snapshot(&in);
    lka_inputs li = {.lane_width = in.geometry.lane_width,
                     .road_width = in.geometry.road_width,
                     .d_left = in.geometry.lane_d_left,
                     .d_right = in.geometry.lane_d_right,
                     .veh_road_angle = in.angles.veh_road_angle,
                     .seg_rel_yaw = in.angles.seg_rel_yaw};
#if defined(SC_LKA_MODE_FROM_STATUS)
    li.mode = in.status.fwd_lka_mode;
    li.lane_select = in.status.fwd_lane_select;
#else
    li.mode = in.driver.lka_mode;
    li.lane_select = in.driver.lane_select;
#endif
    lka_outputs out = lka_step(&lka_p, &lka_s, &li);
    sc_lka_after_step(&out); /* calibration: lka_enable, lka_test_load */
    uint8_t data[8];
    const sc_lka_steering steering = {.steer_adas = out.steer, .adas_steer_active = out.active};
    send(SC_ID_LKA_STEERING, data, sc_pack_lka_steering(&steering, data));
    TerminateTask();
}
#endif

void StartupHook(void)
{
#if defined(SC_WITH_ATC)
    sc_calibrated_atc_params(&atc_p);
    atc_init(&atc_s, 0.0);
#endif
#if defined(SC_WITH_LKA)
    sc_calibrated_lka_params(&lka_p);
    lka_init(&lka_s);
#endif
    /* Only the frames this vECU decodes wake it up. */
    unsigned n = 0;
#if defined(SC_WITH_LKA)
    can_set_filter(n++, 0x200, 0x7FE, 0); /* RBS_LaneGeometry 0x200, RBS_LaneAngles 0x201 */
#endif
#if defined(SC_LKA_MODE_FROM_STATUS)
    can_set_filter(n++, SC_ID_ATC_STATUS, 0x7FF, 0);
#else
    can_set_filter(n++, SC_ID_RBS_DRIVER, 0x7FF, 0);
#endif
#if defined(SC_WITH_ATC)
    can_set_filter(n++, SC_ID_RBS_POWERTRAIN, 0x7FF, 0);
#endif
    can_enable_irq(CAN_INT_RX_PENDING | CAN_INT_RX_OVERFLOW);
}

int main(void)
{
    if (can_init(0) != 0) return 1;
    StartOS(OSDEFAULTAPPMODE); /* never returns: main becomes the OS idle loop (WFI) */
}
