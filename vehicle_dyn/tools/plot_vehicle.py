#!/usr/bin/python3
"""Draws docs/img/vehicle_acceleration.png and docs/img/vehicle_country_sensors.png from adas-cosim results.

Run with Debian's interpreter (python3-matplotlib), after the three scenarios:
    build/bin/adas-cosim run scenarios/vehicle_acceleration.ssd        --out results/vehicle_acceleration
    build/bin/adas-cosim run scenarios/vehicle_acceleration_truck.ssd  --out results/vehicle_acceleration_truck
    build/bin/adas-cosim run scenarios/vehicle_country.ssd             --out results/vehicle_country
    /usr/bin/python3 vehicle_dyn/tools/plot_vehicle.py results docs/img
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    rows = list(csv.DictReader(open(path)))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def acceleration(results, out):
    car = load(results + "/vehicle_acceleration/results.csv")
    truck = load(results + "/vehicle_acceleration_truck/results.csv")
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for d, name, style in ((car, "car", "-"), (truck, "truck", "--")):
        ax[0].plot(d["time"], [v * 3.6 for v in d["vehicle.speed"]], style, label=name)
        ax[1].plot(d["time"], d["vehicle.engine_rpm"], style, label=name)
        ax[2].plot(d["time"], d["vehicle.gear"], style, label=name + " gear")
    ax[2].plot(car["time"], [c * 6 for c in car["vehicle.clutch"]], ":", color="gray", lw=0.8,
               label="car clutch engagement x6")
    ax[0].set_ylabel("speed [km/h]")
    ax[0].axhline(100, color="gray", lw=0.5)
    ax[1].set_ylabel("engine [rpm]")
    ax[2].set_ylabel("gear")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        a.grid(True, lw=0.3)
        a.legend(loc="lower right", fontsize=8)
    ax[0].set_title("Full-throttle acceleration, scripted driver shifting at 6000 rpm (car) / 2300 rpm (truck)")
    fig.tight_layout()
    fig.savefig(out + "/vehicle_acceleration.png", dpi=90)


def country(results, out):
    d = load(results + "/vehicle_country/results.csv")
    t = d["time"]
    fig, ax = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True)
    ax[0].plot(t, d["vehicle.lane_d_left"], label="lane_d_left")
    ax[0].plot(t, d["vehicle.lane_d_right"], label="lane_d_right")
    ax[0].plot(t, d["vehicle.lane_width"], label="lane_width")
    ax[0].set_ylabel("[m]")
    ax[0].set_ylim(1.4, 3.8)
    ax[1].plot(t, [1e3 * v for v in d["vehicle.veh_road_angle"]], label="veh_road_angle")
    ax[1].plot(t, [1e3 * v for v in d["vehicle.seg_rel_yaw"]], label="seg_rel_yaw")
    ax[1].plot(t, [1e3 * v for v in d["vehicle.steer_angle"]], label="steer_angle", lw=0.8)
    ax[1].set_ylabel("[mrad]")
    ax[2].plot(t, [3.6 * v for v in d["vehicle.speed"]], label="speed [km/h]")
    if "traffic.speed_limit" in d:
        ax[2].plot(t, [3.6 * v for v in d["traffic.speed_limit"]], label="speed limit [km/h]", lw=0.8)
    ax[2].plot(t, [10 * g for g in d["vehicle.gear"]], label="gear x10", lw=0.8)
    ax[2].set_xlabel("time [s]")
    for a in ax:
        a.grid(True, lw=0.3)
        a.legend(loc="upper right", fontsize=8)
    ax[0].set_title("scenarios/vehicle_country.ssd: car + scripted driver + SUMO traffic, country road, 60 s")
    fig.tight_layout()
    fig.savefig(out + "/vehicle_country_sensors.png", dpi=90)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    acceleration(sys.argv[1], sys.argv[2])
    country(sys.argv[1], sys.argv[2])
