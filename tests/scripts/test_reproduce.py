#!/usr/bin/python3
"""scripts/reproduce.py: the report's statuses on synthetic runs (walked within 10 %, walked
outside, fell with and without a measured cycle, the qualitative outcomes), and, when
BIPED_BINARY names a built biped, one quick end-to-end run (--quick: one gait cycle) of the
basic gait and the uphill r 0.2 upright walk into a temporary folder, whose reproduction.md
must hold every quantity of those two experiments and the peak-torque table.

Run: /usr/bin/python3 tests/scripts/test_reproduce.py   (ctest ScriptReproduce; exit 77 without h5py)
"""
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
try:
    import h5py  # noqa: F401
    import numpy  # noqa: F401
except ImportError:
    print("test_reproduce.py: skipped: /usr/bin/python3 lacks numpy/h5py")
    sys.exit(77)
import reproduce as R  # noqa: E402

EXP = next(e for e in R.EXPERIMENTS if e["name"] == "basic_gait")


def steady_steps(n=8, T=0.42, S=0.75):
    out, t = [], 0.0
    for i in range(n):
        out.append(step("left" if i % 2 == 0 else "right", t, t + T, S, 1.25))
        t += T + 0.17
    return out


def walked(**kw):
    run = {"status": "walked", "message": "", "t_end": 12.0, "cycles": 10, "cycles_measured": 9,
           "steps_detail": steady_steps(), "mean_speed": 1.28, "step_length": 0.75, "push_off_speed": 1.25,
           "step_time": 0.42, "E_m": 1.79, "work_positive": 216.0, "work_negative": -164.0}
    run.update(kw)
    return run


def step(side, t0, t1, s, v):
    return {"swing": side, "t_toe_off": t0, "t_heel_contact": t1, "step_length": s, "push_off_speed": v}


class Statuses(unittest.TestCase):
    def rows(self, run):
        return {r[1]: r for r in R.rows_of(EXP, run)}

    def test_walked_within_ten_percent_is_reproduced(self):
        rows = self.rows(walked(step_time=0.45))  # +7 %
        self.assertEqual(rows["step time T"][3], "0.450 s")
        self.assertEqual(rows["step time T"][4], "+7 %")
        self.assertEqual(rows["step time T"][5], "reproduced (within 10 %)")
        self.assertEqual(rows["cyclic gait"][5], "reproduced")
        self.assertEqual(rows["positive work per cycle"][3], "216.0 J")

    def test_a_walk_that_is_not_steady_is_not_cyclic(self):
        st = steady_steps()
        st[5] = step(st[5]["swing"], st[5]["t_toe_off"], st[5]["t_toe_off"] + 0.55, 0.75, 1.25)  # one slow swing
        rows = self.rows(walked(steps_detail=st))
        self.assertEqual(rows["cyclic gait"][5], "differs")
        self.assertIn("not steady (T 0.42-0.55 s", rows["cyclic gait"][3])

    def test_walked_outside_ten_percent_differs(self):
        rows = self.rows(walked(mean_speed=1.0))
        self.assertEqual(rows["walking speed"][5], "differs (-22 %)")

    def test_fell_uses_the_landed_steps_and_says_why(self):
        run = {"status": "fell", "t_end": 1.71, "cycles": 0, "cycles_measured": 0,
               "message": "trunk backward past 60.000000 deg at t = 1.710000 s", "mean_speed": 0, "E_m": 0,
               "steps_detail": [step("left", 0.0, 0.48, 0.77, 1.30), step("right", 0.66, 1.10, 0.70, 1.20),
                                step("left", 1.30, 0.0, 0.0, 1.00)],
               "_speed_to_last_contact": (1.1, 1.10)}
        rows = self.rows(run)
        self.assertEqual(rows["step length S"][3], "0.735 m (mean of 2 landed steps)")
        self.assertEqual(rows["push-off speed V_TO"][3], "1.100 m/s (mean of 2 push-offs)")
        self.assertEqual(rows["E_m"][3], "—")  # no cycle measured: not the 0 the summary holds
        self.assertEqual(rows["E_m"][4], "—")
        for r in rows.values():
            if r[1] == "walking (no flight phase)":
                continue
            self.assertEqual(r[5], "not reached: fell at t = 1.71 s after 2 steps (trunk backward past 60 deg)")

    def test_fell_after_a_measured_cycle_reports_it_as_such(self):
        run = walked(status="fell", message="no heel contact reachable: details", cycles_measured=1,
                     E_m=8.7, steps_detail=[step("left", 0.0, 0.48, 0.77, 1.30)])
        self.assertEqual(self.rows(run)["E_m"][3], "8.70 J/(kg m) (1 cycle before the fall)")
        self.assertIn("(no heel contact reachable)", self.rows(run)["E_m"][5])

    def test_flight_phases(self):
        row = "walking (no flight phase)"
        self.assertEqual(self.rows(walked())[row][5], "not measured")  # a JSON without flights
        self.assertEqual(self.rows(walked(flights_detail=[]))[row][3:], ("yes: a foot on the ground throughout", "", "reproduced"))
        hop = {"t_start": 0.683, "duration": 0.027, "takeoff_com_vy": 0.40, "landed": True}
        # steady_steps: double support 0.42-0.59 s, then a swing to 1.01 s
        launch = {"t_start": 0.50, "duration": 0.189, "takeoff_com_vy": 0.91, "landed": True}
        r = self.rows(walked(flights_detail=[hop]))[row]
        self.assertEqual(r[3], "yes: 1 flight, longest 0.027 s from t = 0.68 s (CoM rising at 0.40 m/s)")
        self.assertEqual(r[5], "reproduced")  # a hop shorter than FLIGHT_NEGLIGIBLE_S
        fell = walked(status="fell", message="no heel contact reachable from the swing start at t = 1.75 s",
                      t_end=1.75, flights_detail=[hop, launch])
        r = self.rows(fell)[row]
        self.assertEqual(r[3], "no: 2 flights, longest 0.189 s from t = 0.50 s (CoM rising at 0.91 m/s)")
        self.assertEqual(r[5], "differs: a 0.19 s flight (the push-off launched the body)")
        fell["flights_detail"] = [dict(launch, t_start=0.70)]
        self.assertEqual(self.rows(fell)[row][5], "differs: a 0.19 s flight (the stance foot left the ground in a swing)")
        self.assertEqual(self.rows(walked(status="fell", flights_detail=[hop]))[row][5], "reproduced (before the fall)")

    def test_falls_backwards(self):
        exp = next(e for e in R.EXPERIMENTS if e["name"] == "uphill_r02_upright")
        back = {"status": "fell", "t_end": 0.8, "message": "trunk backward past 60 deg", "steps_detail": [],
                "_falls_backwards": (True, -0.3, 61.0)}
        self.assertTrue(R.rows_of(exp, back)[0][5].startswith("reproduced (fell at t = 0.80 s)"))
        fwd = dict(back, _falls_backwards=(False, 0.2, -62.0), message="trunk forward past 60 deg")
        self.assertTrue(R.rows_of(exp, fwd)[0][5].startswith("differs: fell, but not backwards"))
        self.assertEqual(R.rows_of(exp, walked())[0][5], "differs: it walked")

    def test_symmetric_times_asymmetric_lengths(self):
        exp = next(e for e in R.EXPERIMENTS if e["name"] == "passive_ankle_T_V")
        run = walked(steps_detail=[step("left", 0, 0.42, 0.80, 1.3), step("right", 0.6, 1.02, 0.70, 1.2),
                                   step("left", 1.2, 1.63, 0.81, 1.2), step("right", 1.8, 2.21, 0.69, 1.2)])
        rows = R.rows_of(exp, run)
        self.assertEqual(rows[0][3], "T 0.415 / 0.425 s")
        self.assertEqual(rows[0][5], "reproduced")
        self.assertEqual(rows[1][3], "S 0.695 / 0.805 m")
        self.assertEqual(rows[1][5], "reproduced")

    def test_starts_row_counts_the_grid(self):
        # three starts: one walks (its means are the row's), one falls after a push-off's
        # launch (a 0.2 s flight from the end of its first double support), one fails with no flight
        w = walked(mean_speed=1.0, step_length=0.7, step_time=0.5, E_m=2.0)
        steps = [step("left", 0.0, 0.45, 0.74, 1.25), step("right", 0.62, 1.1, 0.7, 1.2), step("left", 1.3, 0.0, 0.0, 1.1)]
        launched = walked(status="fell", message="no heel contact reachable from the swing start at t = 1.4 s: V 0.7",
                          steps_detail=steps, flights_detail=[{"t_start": 0.60, "duration": 0.2}], _inspect="backwards")
        trunk = walked(status="fell", message="trunk forward past 60.000000 deg", steps_detail=steps[:1],
                       flights_detail=[{"t_start": 0.3, "duration": 0.01}], _inspect="forwards")
        row = R.starts_row(EXP, [w, launched, trunk], None)
        self.assertEqual(row[0], "3.1 basic_gait")
        self.assertEqual(row[1], "1 of 3")
        self.assertEqual(row[2], f"{(8 + 2 + 1) / 3:.1f} (max 8)")
        self.assertEqual(row[3], "fell: no heel contact reachable from the swing start 1; fell: trunk forward past 60 deg 1")
        self.assertEqual(row[4], "1 of 2")  # fell backwards
        self.assertEqual(row[5], "1 of 2 (in a double support 1, in a swing 0)")
        self.assertEqual(row[6], "speed 1.000 m/s, S 0.700 m, T 0.500 s, E_m 2.00 J/(kg m)")
        none = R.starts_row(EXP, [launched, launched], None)
        self.assertEqual((none[1], none[3], none[4], none[6]),
                         ("0 of 2", "fell: no heel contact reachable from the swing start 2", "2 of 2", "—"))
        self.assertEqual(R.starts_row(EXP, None, "no config configs/x.yaml")[1], "not run: no config configs/x.yaml")

    def test_report_table_is_markdown(self):
        meta = {"command": "bash scripts/reproduce.sh", "when": "now", "machine": "m", "version": "v", "quick": False}
        run = walked(_wall_s=1.0, output="output/basic_gait.h5")
        text = R.report([(EXP, run, None), (R.EXPERIMENTS[1], None, "no config configs/x.yaml")],
                        ({"hip": (1, -1), "knee": (2, -2), "ankle": (3, -3)}, None, None), 12.0, meta)
        self.assertIn("| experiment | quantity | paper | biped | difference | status |", text)
        self.assertIn("wall time of the whole run 12 s", text)
        self.assertIn("not run: no config configs/x.yaml", text)
        self.assertIn("| hip | 92 / -118 | — | 1 / -1 |", text)
        for line in text.splitlines():
            if line.startswith("| 3."):
                self.assertEqual(line.count(" | "), 5, line)


def quick_report(only, d, *extra):
    """reproduce.py --quick --only ONLY [EXTRA ...] into folder d: (exit code, reproduction.md's
    text). Each test asks only for the sections it checks (--no-starts, --no-settled): under the
    sanitizers (scripts/test_sanitized.sh) every walk is several times slower."""
    rc = R.main(["--biped", os.environ["BIPED_BINARY"], "--quick", "--only", only, "--out", d, *extra])
    with open(os.path.join(d, "reproduction.md")) as f:
        return rc, f.read()


@unittest.skipUnless(os.environ.get("BIPED_BINARY"), "BIPED_BINARY not set: no end-to-end run")
class QuickRun(unittest.TestCase):
    def test_two_experiments(self):
        with tempfile.TemporaryDirectory() as d:
            rc, text = quick_report("basic_gait,uphill_r02_upright", d, "--no-starts")
            self.assertEqual(rc, 0)
            self.assertIn("**Quick mode**", text)
            for q in EXP["quantities"]:
                self.assertIn(f"| 3.1 basic_gait | {q['label']} |", text)
            self.assertIn("| 3.3.1 uphill_r02_upright | outcome | falls backwards |", text)
            self.assertIn("## Peak active torques", text)
            self.assertTrue(os.path.exists(os.path.join(d, "basic_gait.h5")))

    def test_walking_starts(self):
        # every chosen experiment again from the quick grid of walking starts: one row each
        with tempfile.TemporaryDirectory() as d:
            rc, text = quick_report("basic_gait,asymmetric", d, "--no-settled")
            self.assertEqual(rc, 0)
            self.assertIn("## From the walking starts", text)
            rows = [l for l in text.splitlines() if l.startswith("| 3.") and " of 2 |" in l]
            self.assertEqual([r.split(" | ")[0] for r in rows], ["| 3.1 basic_gait", "| 3.3.2 asymmetric"], text)
            for r in rows:
                self.assertEqual(r.count(" | "), 6, r)
            # the basic gait walks its one cycle from both quick starts (as its own start does)
            self.assertIn("| 3.1 basic_gait | 2 of 2 |", text)

    def test_settled_start(self):
        # the level-ground experiment again from the basic gait's walk, at its toe-offs 2 and 3
        with tempfile.TemporaryDirectory() as d:
            rc, text = quick_report("basic_gait,asymmetric", d, "--no-starts")
            self.assertEqual(rc, 0)
            self.assertIn("## From the basic gait's settled walk", text)
            rows = [l for l in text.splitlines() if l.startswith("| 3.3.2 asymmetric | ") and "stance)" in l]
            self.assertEqual(len(rows), 2, text)
            # each row names its toe-off, at the time the basic gait's file has it
            with h5py.File(os.path.join(d, "basic_gait.h5"), "r") as f:
                t_to = f["runs/0/steps/t_toe_off"][:]
            self.assertIn(f"| 2 (t = {t_to[1]:.2f} s, left stance) |", rows[0])
            self.assertIn(f"| 3 (t = {t_to[2]:.2f} s, right stance) |", rows[1])
            for r in rows:
                self.assertNotIn("not run", r)
                self.assertEqual(r.count(" | "), 6, r)
            for k in (2, 3):
                with h5py.File(os.path.join(d, f"asymmetric_from_basic_{k}.h5"), "r") as f:
                    cfg = f.attrs["config_yaml"]
                    cfg = cfg.decode() if isinstance(cfg, bytes) else cfg
                self.assertIn("posture: recorded", cfg)
                self.assertIn(f"toe_off: {k}", cfg)
        # without the basic gait there is nothing to start from: no section
        self.assertEqual(R.settled_row(R.EXPERIMENTS[-1], 2, None, None, "x")[2], "not run: x")


if __name__ == "__main__":
    unittest.main()
