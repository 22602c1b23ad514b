/* Pack/unpack of the ecu_apps/dbc/adas.dbc messages for the system-configuration firmware (docs/adas-apps.md,
 * "System configurations"), portable C99 without libm. Intel byte order; factors, offsets and ranges exactly as in
 * adas.dbc and with the C++ DBC reader's rules (adas::vp::dbc::signal::raw_of): a physical value is clamped to the
 * signal's [min, max], rounded to the nearest raw value (halves away from zero) and saturated to its bits; NaN packs
 * as raw 0. tests/ecu_apps/test_sc_frames.cpp cross-checks every function against the DBC reader. */
#ifndef SC_FRAMES_H
#define SC_FRAMES_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Identifiers and data lengths. */
enum {
    SC_ID_LKA_STEERING = 0x100, SC_DLC_LKA_STEERING = 3,
    SC_ID_ATC_GEAR = 0x110, SC_DLC_ATC_GEAR = 1,
    SC_ID_ATC_STATUS = 0x120, SC_DLC_ATC_STATUS = 2,
    SC_ID_RBS_LANE_GEOMETRY = 0x200, SC_DLC_RBS_LANE_GEOMETRY = 8,
    SC_ID_RBS_LANE_ANGLES = 0x201, SC_DLC_RBS_LANE_ANGLES = 4,
    SC_ID_RBS_DRIVER = 0x210, SC_DLC_RBS_DRIVER = 4,
    SC_ID_RBS_POWERTRAIN = 0x220, SC_DLC_RBS_POWERTRAIN = 3
};

/* 0x100 LKA -> RBS. */
typedef struct {
    double steer_adas;     /* rad, left positive, [-1, 1] */
    int adas_steer_active; /* 0/1 */
} sc_lka_steering;

/* 0x110 ATC -> RBS. */
typedef struct {
    int gear_cmd; /* -1 R, 0 N, 1..6 */
} sc_atc_gear;

/* 0x120 ATC -> LKA (SCC, SCD): the driver's LKA settings forwarded by the ATC vECU to the LKA vECU. */
typedef struct {
    int fwd_lka_mode;    /* 0..2 as RBS_Driver.lka_mode */
    int fwd_lane_select; /* 0..1 as RBS_Driver.lane_select */
} sc_atc_status;

/* 0x200 RBS -> LKA; m, -1 = not seen. */
typedef struct {
    double lane_d_left;
    double lane_d_right;
    double lane_width;
    double road_width;
} sc_rbs_lane_geometry;

/* 0x201 RBS -> LKA; rad. */
typedef struct {
    double veh_road_angle;
    double seg_rel_yaw;
} sc_rbs_lane_angles;

/* 0x210 RBS -> LKA, ATC. */
typedef struct {
    int lka_mode;    /* 0..2 */
    int lane_select; /* 0..1 */
    double throttle; /* 0..1 */
} sc_rbs_driver;

/* 0x220 RBS -> ATC. */
typedef struct {
    double engine_rpm;   /* 1/min */
    int clutch_released; /* 0/1 */
} sc_rbs_powertrain;

/* The pack functions write all 8 bytes of `data` (unused bytes 0) and return the message's DLC. The unpack
 * functions read the message's signals from `data` (at least its DLC bytes). */
unsigned sc_pack_lka_steering(const sc_lka_steering* m, uint8_t data[8]);
void sc_unpack_lka_steering(const uint8_t data[8], sc_lka_steering* m);
unsigned sc_pack_atc_gear(const sc_atc_gear* m, uint8_t data[8]);
void sc_unpack_atc_gear(const uint8_t data[8], sc_atc_gear* m);
unsigned sc_pack_atc_status(const sc_atc_status* m, uint8_t data[8]);
void sc_unpack_atc_status(const uint8_t data[8], sc_atc_status* m);
unsigned sc_pack_rbs_lane_geometry(const sc_rbs_lane_geometry* m, uint8_t data[8]);
void sc_unpack_rbs_lane_geometry(const uint8_t data[8], sc_rbs_lane_geometry* m);
unsigned sc_pack_rbs_lane_angles(const sc_rbs_lane_angles* m, uint8_t data[8]);
void sc_unpack_rbs_lane_angles(const uint8_t data[8], sc_rbs_lane_angles* m);
unsigned sc_pack_rbs_driver(const sc_rbs_driver* m, uint8_t data[8]);
void sc_unpack_rbs_driver(const uint8_t data[8], sc_rbs_driver* m);
unsigned sc_pack_rbs_powertrain(const sc_rbs_powertrain* m, uint8_t data[8]);
void sc_unpack_rbs_powertrain(const uint8_t data[8], sc_rbs_powertrain* m);

#ifdef __cplusplus
}
#endif
#endif
