#!/usr/bin/env python3
"""The fidelity checks of issue 9: every shipped vehicle in the default J2114 scenario, swept over
launch speed on each surface, and what must hold of real rollovers (docs/validation.md).

Usage: tools/fidelity.py [--rollsim build/rollsim] [--vehicles a.yaml,b.yaml] [--surfaces
       asphalt,soil] [--speeds 25:50:26] [--set KEY=VALUE ...] [--jobs N] [--json FILE]
Needs only Python's standard library and a built rollsim."""
import argparse
import concurrent.futures
import csv
import glob
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO = os.path.join(ROOT, "configs/scenarios/j2114-ford-suv.yaml")
G = 9.80665
MPH = 0.44704
BAND = (0.38, 0.55)          # g, launch speed^2 / (2 g travel): issue 9's published band

# The candidate physics of docs/validation.md and docs/sequence.md: one --set a line in
# configs/physics/candidate.sets (tests/test_fidelity.c reads the same file).
CANDIDATE_FILE = os.path.join(ROOT, "configs/physics/candidate.sets")
CANDIDATE = [line.strip() for line in open(CANDIDATE_FILE)
             if line.strip() and not line.lstrip().startswith("#")]


def scenario_for(vehicle, tmp):
    """The default J2114 scenario with another vehicle file."""
    text = open(SCENARIO).read()
    lines = []
    for line in text.splitlines():
        if line.startswith("vehicle:"):
            line = f"vehicle: {os.path.abspath(vehicle)}"
        lines.append(line)
    path = os.path.join(tmp, os.path.basename(vehicle).replace(".yaml", "") + "-j2114.yaml")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def read_csv(path):
    """The rows of a CSV rollsim wrote, as dicts by column name: row 1 the names, row 2 their
    units (left out here; what pandas.read_csv(path, skiprows=[1]) does)."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        next(rows)
        return [dict(zip(header, row)) for row in rows]


def one_run(rollsim, scenario, sets):
    with tempfile.TemporaryDirectory() as out:
        cmd = [rollsim, "run", scenario, "--out", out, "--json"]
        for s in sets:
            cmd += ["--set", s]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            return {"error": r.stderr.strip()}
        summary = json.loads(r.stdout)
        impacts = read_csv(os.path.join(out, "impacts.csv"))   # SI: m/s, J
        traj = [(float(r["t"]), float(r["z"]), math.hypot(float(r["vx"]), float(r["vy"])))
                for r in read_csv(os.path.join(out, "trajectory.csv"))]
    return {"summary": summary, "impacts": impacts, "traj": traj}


def metrics(run, speed):
    s = run["summary"]
    out = {"speed_mph": speed / MPH, "qt": s["quarter_turns"], "rest": s["rest_orientation"],
           "end": s["end"], "travel_m": s["travel_distance_m"], "roll_m": s["roll_distance_m"],
           "decel_travel": speed ** 2 / (2 * G * s["travel_distance_m"]) if s["travel_distance_m"] > 0 else 0,
           "decel_time": s["average_deceleration_g"], "peak_rate": s["peak_roll_rate_degps"],
           "max_pen": s["max_penetration_m"], "rest_pen": s["rest_penetration_m"],
           "max_pen_part": s["max_penetration_part"], "rest_pen_part": s["rest_penetration_part"],
           "impacts": s["impact_count"], "duration": s["duration_s"],
           "budget": s["ground_budget"],
           "contact_touchdowns": s["contact_touchdowns"],
           "contact_touchdown_speed": s["contact_touchdown_speed_mps"]}
    # impacts that add ground speed or energy, and net dVz beyond the model's
    gain_speed = gain_energy = 0
    worst_extra_dvz = worst_extra_dvz_full = 0.0
    for imp in run["impacts"]:
        # it ran its whole dt: it never bottomed out, or its region was arrested at the crush
        # depth (settings.bottoming: arrest) and it went on
        if float(imp["bottomed"]) == 0.0 or int(imp.get("arrests", "0")) > 0:
            worst_extra_dvz_full = max(worst_extra_dvz_full,
                                       float(imp["net_dvz"]) - float(imp["dvz"]))
        vy, dvy = float(imp["vy_i"]), float(imp["net_dvy"])
        if abs(vy + dvy) > abs(vy) + 1e-6:
            gain_speed += 1
        if float(imp["de_applied"]) < -1.0:
            gain_energy += 1
        worst_extra_dvz = max(worst_extra_dvz, float(imp["net_dvz"]) - float(imp["dvz"]))
    out.update(gain_speed=gain_speed, gain_energy=gain_energy, extra_dvz=worst_extra_dvz,
               extra_dvz_full=worst_extra_dvz_full)
    # rest lag: time from the speed falling below 2 mph (for good) to rest
    traj = run["traj"]
    t_rest = s["rest_time_s"]
    slow_since = t_rest
    for t, z, v in reversed(traj):
        if v >= 2 * MPH:
            break
        slow_since = t
    out["rest_lag"] = t_rest - slow_since if s["end"] == "rest" else float("nan")
    trip = s["trip_time_s"]
    out["max_z"] = max((z for t, z, v in traj if t >= trip), default=0.0)
    return out


def budget_line(runs):
    """Where the ground's push went over these runs (summary.json ground_budget): by source and
    kind of part, its share of the normal impulse, the ratio of the braking to the normal impulse
    (the friction it decelerated with), and the roll rate it added per run in the rollover's
    direction (negative: braked)."""
    normal, braking, roll = {}, {}, {}
    for r in runs:
        for source, kinds in r.get("budget", {}).items():
            if not isinstance(kinds, dict):
                continue
            for kind, b in kinds.items():
                key = f"{source} {kind}"
                normal[key] = normal.get(key, 0.0) + b["normal_impulse_ns"]
                braking[key] = braking.get(key, 0.0) + b["braking_impulse_ns"]
                roll[key] = roll.get(key, 0.0) + b["roll_rate_added_degps"]
    total = sum(normal.values()) or 1.0
    n = max(len(runs), 1)
    return "; ".join(f"{k} {100 * normal[k] / total:.0f}% at {braking[k] / normal[k] if normal[k] else 0:.2f}, "
                     f"roll {roll[k] / n:+.0f}" for k in sorted(normal, key=lambda k: -normal[k]))


def parse_speeds(text):
    lo, hi, n = text.split(":")
    lo, hi, n = float(lo), float(hi), int(n)
    return [lo + (hi - lo) * i / (n - 1) for i in range(n)] if n > 1 else [lo]


def summarise(rows):
    ok = [r for r in rows if "error" not in r]
    in_band = [r for r in ok if BAND[0] <= r["decel_travel"] <= BAND[1]]
    high = [r["qt"] for r in ok if r["speed_mph"] >= 40 - 1e-9]
    falls = []
    for a, b in zip(ok, ok[1:]):
        if b["roll_m"] < a["roll_m"]:
            falls.append((a["roll_m"] - b["roll_m"]) / a["roll_m"])
    return {
        "runs": len(rows), "failed": len(rows) - len(ok),
        "band_share": len(in_band) / len(ok) if ok else 0,
        "decel_median": statistics.median(r["decel_travel"] for r in ok) if ok else 0,
        "decel_min": min((r["decel_travel"] for r in ok), default=0),
        "decel_max": max((r["decel_travel"] for r in ok), default=0),
        "qt_median_40_50": statistics.median(high) if high else 0,
        "qt_range": (min(r["qt"] for r in ok), max(r["qt"] for r in ok)) if ok else (0, 0),
        "distance_falls": len(falls), "largest_fall": max(falls, default=0.0),
        "peak_rate_max": max((r["peak_rate"] for r in ok), default=0),
        "max_pen": max((r["max_pen"] for r in ok), default=0),
        "rest_pen": max((r["rest_pen"] for r in ok), default=0),
        "gain_speed": sum(r["gain_speed"] for r in ok), "gain_energy": sum(r["gain_energy"] for r in ok),
        "extra_dvz": max((r["extra_dvz"] for r in ok), default=0),
        "rest_lag_max": max((r["rest_lag"] for r in ok if not math.isnan(r["rest_lag"])), default=0),
        "not_rest": sum(1 for r in ok if r["end"] != "rest"),
        "max_z": max((r["max_z"] for r in ok), default=0),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rollsim", default=os.path.join(ROOT, "build/rollsim"))
    ap.add_argument("--vehicles", default=None)
    ap.add_argument("--surfaces", default="asphalt,soil")
    ap.add_argument("--speeds", default="25:50:26")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--json", default=None)
    ap.add_argument("--runs", action="store_true", help="print every run")
    ap.add_argument("--candidate", action="store_true", help="with the candidate physics")
    a = ap.parse_args()
    vehicles = a.vehicles.split(",") if a.vehicles else sorted(glob.glob(os.path.join(ROOT, "configs/vehicles/*.yaml")))
    speeds = parse_speeds(a.speeds)
    if a.candidate:
        a.set = CANDIDATE + a.set
    report = {}
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for vehicle in vehicles:
            scenario = scenario_for(vehicle, tmp)
            for surface in a.surfaces.split(","):
                jobs = [pool.submit(one_run, a.rollsim, scenario,
                                    a.set + [f"ground.surface={surface}", f"launch.speed={v}mph"])
                        for v in speeds]
                rows = []
                for v, j in zip(speeds, jobs):
                    r = j.result()
                    rows.append({"error": r["error"], "speed_mph": v} if "error" in r else metrics(r, v * MPH))
                key = f"{os.path.basename(vehicle)} {surface}"
                summary = summarise(rows)
                report[key] = {"summary": summary, "runs": rows}
                print(f"{key:40s} band {summary['band_share']*100:5.1f}%  decel med {summary['decel_median']:.2f} "
                      f"[{summary['decel_min']:.2f},{summary['decel_max']:.2f}]  qt40-50 med {summary['qt_median_40_50']} "
                      f"qt {summary['qt_range']}  falls {summary['distance_falls']} ({summary['largest_fall']*100:.0f}%)  "
                      f"rate {summary['peak_rate_max']:.0f}  pen {summary['max_pen']*100:.1f}/{summary['rest_pen']*100:.1f}cm  "
                      f"gain v/E {summary['gain_speed']}/{summary['gain_energy']}  xdvz {summary['extra_dvz']:.2f}  "
                      f"lag {summary['rest_lag_max']:.2f}s  z {summary['max_z']:.1f}  notrest {summary['not_rest']} fail {summary['failed']}",
                      flush=True)
                if a.runs:
                    for r in rows:
                        if "error" in r:
                            print(f"   {r['speed_mph']:5.1f} ERROR {r['error'][:100]}")
                        else:
                            print(f"   {r['speed_mph']:5.1f} qt {r['qt']:3d} {r['rest']:15s} travel {r['travel_m']:6.1f} "
                                  f"dec {r['decel_travel']:.2f}/{r['decel_time']:.2f} rate {r['peak_rate']:4.0f} "
                                  f"pen {r['max_pen']*100:4.1f} imp {r['impacts']:3d} xdvz {r['extra_dvz']:.2f} "
                                  f"lag {r['rest_lag']:.2f} z {r['max_z']:.2f} {r['end']}")
    everything = [r for v in report.values() for r in v["runs"]]
    if len(report) > 1:
        t = summarise(everything)
        per_surface = {}
        for key, v in report.items():
            per_surface.setdefault(key.split()[-1], []).extend(r["qt"] for r in v["runs"] if "error" not in r and r["speed_mph"] >= 40 - 1e-9)
        print(f"{'ALL':40s} band {t['band_share']*100:5.1f}%  decel med {t['decel_median']:.2f}  "
              f"qt40-50 med " + " ".join(f"{k} {statistics.median(q) if q else 0}" for k, q in per_surface.items()) +
              f"  rate>500 {sum(1 for r in everything if 'error' not in r and r['peak_rate'] > 500)}  "
              f"pen>5cm {sum(1 for r in everything if 'error' not in r and r['max_pen'] > 0.05)}  "
              f"restpen>2cm {sum(1 for r in everything if 'error' not in r and r['rest_pen'] > 0.02)}  "
              f"lag>0.3 {sum(1 for r in everything if 'error' not in r and r['rest_lag'] > 0.3)}  runs {len(everything)}")
        print(f"{'ALL':40s} ground budget (share of the normal impulse at braking/normal; roll added per "
              f"run, deg/s): {budget_line([r for r in everything if 'error' not in r])}")
        report["ALL"] = {"summary": t, "runs": []}
    if a.json:
        with open(a.json, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
