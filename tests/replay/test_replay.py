#!/usr/bin/python3
"""The 3-D replay page (tools/replay.py, docs/replay.md) in Debian's headless Chromium, on runs of the README's
scenarios made in-process by the orchestrator (which writes each run's replay.html with its figures).

  test_replay.py --make-runs DIR --orchestrator EXE   the runs: obstacle (44 s), flat (60 s), fault (20 s), short
  test_replay.py --runs DIR [Case.test_name ...]      the tests on them (unittest)

Exit status 77 (ctest's skip) where chromium or python3-websocket is missing. Every wait is on the page (its load
event, a promise it resolves once a frame is drawn), with the browser client's generous time-out; none is a sleep.
"""
import argparse
import csv
import io
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tools"))
from replay_browser import Chromium, find_chromium, have_websocket  # noqa: E402

LEGS = ["RF", "RH", "LF", "LH"]
RUNS = {  # name: scenario and settings (the README's three runs; flat made 60 s long for the frame rate)
    "obstacle": ("scenarios/obstacle.yaml", []),
    "flat": ("scenarios/flat.yaml", ["--set", "duration=60"]),
    "fault": ("scenarios/fault_leg.yaml", ["--set", "duration=20"]),
    "short": ("scenarios/flat.yaml", ["--set", "duration=3", "--set", "hold_until=1"]),  # for the video
}
RUNS_DIR = None


def make_runs(out, orchestrator):
    for name, (scenario, sets) in RUNS.items():
        d = os.path.join(out, name)
        shutil.rmtree(d, ignore_errors=True)
        subprocess.run([orchestrator, "run", os.path.join(REPO, scenario), "--mode", "inprocess", "--out", d] + sets,
                       check=True, stdout=subprocess.DEVNULL)
        page = os.path.join(d, "replay.html")
        if not os.path.exists(page):
            with open(os.path.join(d, "figures", "report.log")) as f:
                sys.exit(f"no {page}; report.log:\n{f.read()}")
        print(f"{page}: {os.path.getsize(page) / 1e6:.2f} MB")


def run_dir(name):
    return os.path.join(RUNS_DIR, name)


def page(name):
    return os.path.join(run_dir(name), "replay.html")


def telemetry(d, columns):
    with open(os.path.join(d, "telemetry.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return {c: np.array([float(r[c]) for r in rows]) for c in columns}


def png(data):
    return matplotlib.image.imread(io.BytesIO(data), format="png")[:, :, :3]  # floats 0-1


def obstacle_hue(img):
    """Pixels of the obstacle's colour (tools/replay/replay.js OBSTACLE_COLOUR, an orange brown, lit): hue 18-38
    degrees, saturated, not dark."""
    mx, mn = img.max(axis=2), img.min(axis=2)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    sat = (mx - mn) / np.maximum(mx, 1e-6)
    hue = np.degrees(np.arctan2(np.sqrt(3) * (g - b), 2 * r - g - b)) % 360
    return (hue > 18) & (hue < 38) & (sat > 0.55) & (mx > 0.3)


class Page(unittest.TestCase):
    def open(self, name_or_path, width=1280, height=800):
        b = Chromium(width, height)
        self.addCleanup(b.close)
        b.call("Network.enable")
        path = name_or_path if os.path.isabs(name_or_path) else page(name_or_path)
        self.assertTrue(b.open(path))
        return b


class Loads(Page):
    def test_each_page_opens_from_file_with_no_console_error_and_no_request(self):
        for name in RUNS:
            with self.subTest(run=name):
                b = self.open(name)
                self.assertEqual(b.errors, [], f"{name}: console errors")
                self.assertEqual(b.evaluate("document.body.dataset.ready"), "1")
                urls = {e["params"]["request"]["url"] for e in b.events
                        if e.get("method") == "Network.requestWillBeSent"}
                self.assertTrue(all(u.startswith("file://") and u.endswith("/replay.html") or u.startswith("data:")
                                    for u in urls), urls)  # nothing fetched: three.js and the data are inlined
                marks = b.evaluate("replay.stats().marks")
                print(f"{name}: {os.path.getsize(page(name)) / 1e6:.2f} MB, first frame drawn "
                      f"{marks['firstFrame']:.0f} ms after navigation (script from {marks['start']:.0f} ms, "
                      f"kinematics of every sample {marks['kinematics'] - marks['parsed']:.0f} ms)")

    def test_plays_pauses_and_scrubs(self):
        b = self.open("flat")
        start, end = b.evaluate("[replay.start, replay.end]")
        self.assertAlmostEqual(start, 0.0)
        self.assertAlmostEqual(end, 60.0, delta=0.05)
        b.evaluate("replay.setTime(10)")
        self.assertEqual(b.evaluate("replay.time()"), 10)
        b.evaluate("replay.setSpeed(4); replay.play()")
        # Resolves once the clock has run 1 s of the run on (0.25 s of the browser's at 4x).
        self.assertTrue(b.evaluate("new Promise(res => { const f = () => replay.time() >= 11 ? res(true) : "
                                   "requestAnimationFrame(f); f(); })"))
        b.evaluate("replay.pause()")
        t = b.evaluate("replay.time()")
        b.evaluate("replay.setTime(replay.time())")  # two frames drawn after the pause
        b.evaluate("replay.setTime(replay.time())")
        self.assertEqual(b.evaluate("replay.time()"), t)
        self.assertFalse(b.evaluate("replay.playing()"))
        b.evaluate("replay.setTime(1e9)")  # scrubbing clamps to the run
        self.assertAlmostEqual(b.evaluate("replay.time()"), end)
        self.assertEqual(b.errors, [])

    def test_frame_rate_of_a_60_s_run(self):
        b = self.open("flat")
        m = b.evaluate("replay.measure(20, 120)")
        print(f"flat, 60 s: {1000 / m['intervalMs']:.0f} frames/s in this headless browser (software WebGL), "
              f"{m['frameMs']:.2f} ms a frame in the page's code and three.js's draw calls, {m['poseMs']:.3f} ms "
              "of it posing the robot")
        self.assertLess(m["poseMs"], 4.0)  # a quarter of a 60 fps frame for the kinematics and meshes


class Feet(Page):
    def test_drawn_feet_equal_the_plants_recorded_feet_within_1_mm(self):
        cols = ["t"] + [f"{leg}_foot_{a}" for leg in LEGS for a in "xyz"]
        for name in ("obstacle", "fault"):
            with self.subTest(run=name):
                tel = telemetry(run_dir(name), cols)
                b = self.open(name)
                ts = np.array(b.evaluate("replay.sampleTimes()"))
                feet = b.evaluate("replay.sampleTimes().map(t => replay.footPositions(t))")
                self.assertGreater(len(ts), 1000)
                i = np.searchsorted(tel["t"], ts - 1e-5)  # the page keeps t to the microsecond
                np.testing.assert_allclose(tel["t"][i], ts, atol=1e-6)  # the page's samples are telemetry rows
                worst = 0.0
                for leg in LEGS:
                    drawn = np.array([f[leg] for f in feet])
                    rec = np.stack([tel[f"{leg}_foot_{a}"][i] for a in "xyz"], axis=1)
                    err = np.linalg.norm(drawn - rec, axis=1)
                    worst = max(worst, float(err.max()))
                    self.assertLess(err.max(), 1e-3, f"{leg}: worst at t {ts[np.argmax(err)]:.3f} s")
                print(f"{name}: drawn feet within {worst * 1000:.3f} mm of the plant's over {len(ts)} samples")
                # Between two samples the page interpolates: the foot lies near the two recorded positions.
                mid = (ts[600] + ts[601]) / 2
                f = b.evaluate(f"replay.footPositions({mid})")["RF"]
                a, c = (np.array([tel[f"RF_foot_{x}"][i[k]] for x in "xyz"]) for k in (600, 601))
                self.assertLess(np.linalg.norm(np.array(f) - (a + c) / 2), 1e-3 + np.linalg.norm(c - a))


class Screenshots(Page):
    def shoot(self, b, t):
        b.evaluate(f"replay.setTime({t})")
        return png(b.screenshot())

    def test_the_drop_and_the_end_differ_where_the_robot_moved_and_show_the_obstacle(self):
        b = self.open("obstacle")
        drop = b.evaluate("replay.events().find(e => e.kind === 'drop').t")
        end = b.evaluate("replay.end")
        b.evaluate("replay.setTrails(false)")
        b.evaluate("replay.overview()")
        x, y, w, h = (int(round(v)) for v in b.evaluate("replay.viewRect()"))
        at_drop, at_end = self.shoot(b, drop)[y:y + h, x:x + w], self.shoot(b, end)[y:y + h, x:x + w]
        for img, t in ((at_drop, drop), (at_end, end)):
            matplotlib.image.imsave(os.path.join(run_dir("obstacle"), f"replay_{t:.2f}.png"), img)
        changed = np.abs(at_drop - at_end).max(axis=2) > 0.15
        near = np.zeros_like(changed)
        boxes = {}
        for t in (drop, end):
            x0, y0, x1, y1 = b.evaluate(f"replay.robotBox({t})")
            boxes[t] = (int(x0) - x - 25, int(y0) - y - 25, int(x1) - x + 25, int(y1) - y + 25)  # shadows
            c0, r0, c1, r1 = (max(0, v) for v in boxes[t])
            near[r0:r1, c0:c1] = True
            self.assertGreater(changed[r0:r1, c0:c1].sum(), 100, f"nothing changed where the robot was at {t} s")
        self.assertGreater(changed.sum(), 300)
        self.assertGreater(changed[near].sum() / changed.sum(), 0.97, "the pictures differ away from the robot")
        # The box: its top face's centre is drawn in the obstacle's colour, and the flat run has no such area.
        (bx0, by0, _), (bx1, by1, bz) = b.evaluate("replay.obstacles()")[0]
        top = b.evaluate(f"replay.project([{(bx0 + bx1) / 2}, {max(by0, -0.5) / 2 + min(by1, 0.5) / 2}, {bz}])")
        px, py = int(top[0]) - x, int(top[1]) - y
        self.assertGreater(obstacle_hue(at_end[py - 3:py + 4, px - 3:px + 4]).mean(), 0.9)
        self.assertGreater(obstacle_hue(at_end).mean(), 0.01)
        self.assertEqual(b.errors, [])
        f = self.open("flat")
        f.evaluate("replay.setTrails(false)")
        f.evaluate("replay.overview()")
        flat = self.shoot(f, f.evaluate("replay.end"))
        self.assertLess(obstacle_hue(flat).mean(), 0.001)  # the feet's load colours are a few pixels at most


class Events(Page):
    def test_the_runs_events_are_on_the_timeline(self):
        with open(os.path.join(run_dir("fault"), "events.csv"), newline="") as f:
            rec = [(float(r["t"]), r["kind"]) for r in csv.DictReader(f)]
        self.assertIn("leg_lost", [k for _, k in rec])
        self.assertIn("leg_rejoined", [k for _, k in rec])
        b = self.open("fault")
        shown = [(e["t"], e["kind"]) for e in b.evaluate("replay.events()")]
        self.assertEqual([k for _, k in shown], [k for _, k in rec])  # in time order, as the run wrote them
        np.testing.assert_allclose([t for t, _ in shown], [t for t, _ in rec], atol=1e-9)


class Compare(Page):
    def test_several_runs_in_one_page_side_by_side_or_overlaid(self):
        tmp = tempfile.mkdtemp(prefix="replay-compare-")
        self.addCleanup(shutil.rmtree, tmp, True)
        dirs = []
        for name in ("obstacle", "fault"):
            d = os.path.join(tmp, name)
            shutil.copytree(run_dir(name), d, ignore=shutil.ignore_patterns("replay*", "figures", "report.md"))
            dirs.append(d)
        out = os.path.join(tmp, "both")
        subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report.py"), "--out", out] + dirs,
                       check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "compare.md")) as f:
            self.assertIn("replay.html", f.read())
        b = self.open(os.path.join(out, "replay.html"))
        self.assertEqual(b.evaluate("replay.runs"), ["obstacle", "fault"])
        tel = telemetry(dirs[1], ["t", "LH_foot_x", "LH_foot_y", "LH_foot_z"])
        k = 700
        f = b.evaluate(f"replay.footPositions({tel['t'][k]}, 1)")["LH"]
        np.testing.assert_allclose(f, [tel[f"LH_foot_{a}"][k] for a in "xyz"], atol=1e-3)
        side = b.evaluate("replay.robotBox(10, 1)")
        # Side by side, the obstacle run's box lies across its own lane only (the fault run has none).
        np.testing.assert_allclose(b.evaluate("replay.obstacles()"), [[[1.5, -0.45, 0], [2.1, 0.45, 0.092]]])
        b.evaluate("replay.setLayout('overlay')")
        over = b.evaluate("replay.robotBox(10, 1)")
        self.assertNotEqual(side, over)  # side by side, the second run is drawn beside the first
        np.testing.assert_allclose(b.evaluate("replay.obstacles()"), [[[1.5, -3, 0], [2.1, 3, 0.092]]])
        self.assertEqual(b.errors, [])


class Video(unittest.TestCase):
    def report(self, env=None):
        tmp = tempfile.mkdtemp(prefix="replay-video-")
        self.addCleanup(shutil.rmtree, tmp, True)
        d = os.path.join(tmp, "short")
        shutil.copytree(run_dir("short"), d)
        r = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report.py"), d, "--video"],
                           capture_output=True, text=True, env=env)
        self.assertEqual(r.returncode, 0, r.stderr)
        return d, r

    def test_report_video_renders_the_page_to_an_mp4_of_every_frame(self):
        d, _ = self.report()
        probe = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v", "-count_frames", "-show_entries",
                                "stream=width,height,nb_read_frames,r_frame_rate", "-of", "csv=p=0",
                                os.path.join(d, "replay.mp4")], capture_output=True, text=True, check=True)
        width, height, rate, frames = probe.stdout.strip().split(",")
        end = float(telemetry(d, ["t"])["t"][-1])
        self.assertEqual((int(width), int(height), rate), (1280, 720, "30/1"))
        self.assertEqual(int(frames), int(end * 30) + 1)  # t = 0, 1/30, ... up to the last sample

    def test_without_ffmpeg_the_report_says_so_and_writes_the_rest(self):
        d, r = self.report(env=dict(os.environ, PATH="/nonexistent"))
        self.assertIn("no video", r.stderr)
        self.assertIn("ffmpeg is not installed", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "replay.mp4")))
        self.assertTrue(os.path.exists(os.path.join(d, "replay.html")))


class WithoutData(unittest.TestCase):
    def test_a_run_without_the_pages_data_still_gets_its_figures_and_a_note(self):
        tmp = tempfile.mkdtemp(prefix="replay-old-")
        self.addCleanup(shutil.rmtree, tmp, True)
        src = run_dir("obstacle")
        for f in ("scenario.yaml", "events.csv", "summary.json", "stance.csv", "gait_phases.csv"):
            shutil.copy(os.path.join(src, f), tmp)
        with open(os.path.join(src, "telemetry.csv"), newline="") as f, \
                open(os.path.join(tmp, "telemetry.csv"), "w", newline="") as g:
            rows = csv.reader(f)
            head = next(rows)
            keep = [i for i, c in enumerate(head) if not re.match(r"[RL][FH]_(q\d|foot_[xyz])$", c)]  # an older run
            w = csv.writer(g, lineterminator="\n")
            for r in [head] + list(rows):
                w.writerow([r[i] for i in keep])
        for f in ("summary.json", "stance.csv", "gait_phases.csv"):  # the analysis stays as fresh as the telemetry
            os.utime(os.path.join(tmp, f))
        r = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report.py"), tmp, "--check"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(tmp, "replay.html")))
        for fig in ("gait_diagram", "attitude", "displacement", "obstacle"):
            self.assertGreater(os.path.getsize(os.path.join(tmp, "figures", fig + ".png")), 1000)
        self.assertIn("no 3-D replay: telemetry lacks RF_q1", r.stderr)
        with open(os.path.join(tmp, "report.md")) as f:
            self.assertIn("No 3-D replay page: telemetry lacks RF_q1", f.read())


class Size(unittest.TestCase):
    def test_the_44_s_obstacle_page_is_self_contained_and_under_5_mb(self):
        size = os.path.getsize(page("obstacle"))
        print(f"obstacle, 44 s: {size / 1e6:.2f} MB")
        self.assertLess(size, 5e6)
        with open(page("obstacle")) as f:
            text = f.read()
        self.assertIsNone(re.search(r"<script[^>]*\ssrc=|<link[^>]*\shref=", text))


def main():
    global RUNS_DIR
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--make-runs", metavar="DIR")
    ap.add_argument("--orchestrator")
    ap.add_argument("--runs", metavar="DIR")
    a, rest = ap.parse_known_args()
    if a.make_runs:
        return make_runs(a.make_runs, a.orchestrator)
    RUNS_DIR = a.runs
    missing = [what for what, there in (("chromium", find_chromium()), ("python3-websocket", have_websocket()))
               if not there]
    if missing:
        print(f"skipped: {' and '.join(missing)} not installed (scripts/setup.sh installs them)")
        sys.exit(77)
    unittest.main(argv=[sys.argv[0], "-v"] + rest)


if __name__ == "__main__":
    main()
