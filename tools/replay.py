#!/usr/bin/python3
"""The 3-D replay page of runs (docs/replay.md): RUN_DIR/replay.html, written by tools/report.py with the figures.

One self-contained HTML file that opens from file:// with no server and no network: Debian's three.js (libjs-three,
r111: build/three.min.js and examples/js/controls/OrbitControls.js) inlined, then the page's own code
(tools/replay/replay.js) and the runs' data as JSON. The data: each leg's URDF chain and foot sphere and the trunk's
contact spheres (tools/robot.py), the obstacle box where the scenario has one (placed as simulator/src/plant.cpp
places it), and the telemetry decimated to at most DISPLAY_HZ: trunk pose, joint angles, contact, GRF, alive; the
stance intervals of the gait diagram and the events. The page computes every link's pose from the joint angles
and the trunk pose by the URDF's chain; tests/replay checks its feet against the plant's L_foot_x/y/z.
"""
import json
import math
import os
import re

import numpy as np

from robot import LEGS, RobotError, read_robot, read_scenario

THREE_DIR = os.environ.get("NEUROLOCO_THREE_DIR", "/usr/share/javascript/three")
THREE_FILES = ["build/three.min.js", "examples/js/controls/OrbitControls.js"]
PAGE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "replay")
DISPLAY_HZ = 60
POSE = ["x", "y", "z", "roll", "pitch", "yaw"]
ANGLES = {"roll", "pitch", "yaw"}
# The telemetry columns the page needs, and those it shows when there.
COLUMNS = POSE + [f"{leg}_{c}" for leg in LEGS for c in ("q1", "q2", "q3", "contact")]
OPTIONAL = [f"{leg}_{c}" for leg in LEGS for c in ("grf", "alive")]


class ReplayError(Exception):
    """Why a run gets no replay page; the message is meant for the user as it is."""


def three_sources():
    """The text of Debian's three.js files, in page order; ReplayError naming the package when missing."""
    out = []
    for rel in THREE_FILES:
        p = os.path.join(THREE_DIR, rel)
        if not os.path.exists(p):
            raise ReplayError(f"{p} not found: install Debian's libjs-three (scripts/setup.sh)")
        with open(p) as f:
            out.append(f.read())
    return out


def obstacle_box(scenario):
    """[[x0, y0, z0], [x1, y1, z1]] of the scenario's box (plant.cpp: near face at distance, centred on y = 0), or
    None without one."""
    ob = ((scenario or {}).get("terrain") or {}).get("obstacle") or {}
    if not ob.get("enabled"):
        return None
    d, depth, w, h = (float(ob[k]) for k in ("distance", "depth", "width", "height"))
    return [[d, -w / 2, 0.0], [d + depth, w / 2, h]]


def rounded(a, digits):
    """A list of floats rounded for the page (NaN as null, which JSON has)."""
    return [None if not math.isfinite(v) else round(v, digits) for v in np.asarray(a, float).tolist()]


def run_data(run):
    """The page's data of one report.Run (its telemetry columns, stance, events and summary). ReplayError when the
    run lacks what the page needs."""
    missing = [c for c in COLUMNS if c not in run.tel]
    if missing:
        raise ReplayError(f"telemetry lacks {', '.join(missing[:4])}{' ...' if len(missing) > 4 else ''} "
                          "(a run older than the replay)")
    scenario = read_scenario(run.dir)
    if not scenario or not scenario.get("robot"):
        raise ReplayError("no robot in scenario.yaml (the page draws the run's own URDF)")
    try:
        robot = read_robot(scenario["robot"])
    except RobotError as e:
        raise ReplayError(str(e)) from None
    tel, t = run.tel, run.tel["t"]
    rate = float(scenario.get("control_rate") or (1 / np.median(np.diff(t)) if len(t) > 1 else DISPLAY_HZ))
    step = max(1, int(math.ceil(rate / DISPLAY_HZ - 1e-9)))
    keep = np.arange(0, len(t), step)
    col = {}
    for c in POSE:
        v = np.unwrap(tel[c]) if c in ANGLES else tel[c]  # continuous angles: the page interpolates them
        col[c] = rounded(v[keep], 5 if c in ANGLES else 4)
    legs = {}
    for leg in LEGS:
        legs[leg] = {"q": [rounded(tel[f"{leg}_q{j}"][keep], 5) for j in (1, 2, 3)],
                     "contact": [int(v >= 0.5) for v in tel[f"{leg}_contact"][keep]]}
        if f"{leg}_grf" in tel:
            legs[leg]["grf"] = rounded(tel[f"{leg}_grf"][keep], 1)
        if f"{leg}_alive" in tel:
            legs[leg]["alive"] = [int(v >= 0.5) for v in tel[f"{leg}_alive"][keep]]
    gravity = float((scenario.get("plant") or {}).get("gravity", 9.81))
    events = [{"t": float(e["t"]), "kind": e.get("kind", ""), "detail": e.get("detail", "")}
              for e in run.events if e.get("t") not in (None, "")]
    st = run.summary.get("stability") or {}
    if st.get("fell") and st.get("fall_time_s") is not None:
        events.append({"t": float(st["fall_time_s"]), "kind": "fall", "detail": str(st.get("fall_cause", ""))})
    return {"name": run.name, "scenario": scenario.get("name", ""), "rate_hz": rate / step,
            "t": rounded(t[keep], 6), "trunk": col, "legs": legs,
            "stance": {leg: [[round(s, 4), round(d, 4)] for s, d in run.stance[leg]] for leg in LEGS},
            "events": sorted(events, key=lambda e: e["t"]), "drop": run.drop,
            "robot": robot, "obstacle": obstacle_box(scenario),
            # Full scale of the feet's load colour: half the weight (a trot's two stance feet).
            "grf_full_scale": robot["mass"] * gravity / 2}


def write_page(path, runs, title):
    """Writes the self-contained page of one or more runs' data (run_data) to path; returns path."""
    with open(os.path.join(PAGE_DIR, "page.html")) as f:
        page = f.read()
    with open(os.path.join(PAGE_DIR, "replay.js")) as f:
        code = f.read()
    three, orbit = three_sources()
    data = json.dumps({"title": title, "runs": runs}, separators=(",", ":"), allow_nan=False)
    parts = {"@TITLE@": title.replace("&", "&amp;").replace("<", "&lt;"), "@THREE_JS@": three,
             "@ORBIT_CONTROLS_JS@": orbit, "@REPLAY_DATA@": data.replace("</", "<\\/"), "@REPLAY_JS@": code}
    for key, text in parts.items():
        if page.count(key) != 1:
            raise ReplayError(f"{PAGE_DIR}/page.html: marker {key} must appear once")
    # One pass over the template: the inlined texts are not searched for markers.
    text = re.sub("|".join(parts), lambda m: parts[m.group(0)], page)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    return path


def render_video(page, out, fps=30, width=1280, height=720):
    """Renders a replay page to an MP4 at fps (the page's own clock, the camera following the trunk) through Debian's
    headless chromium (tools/replay_browser.py) and ffmpeg. Returns out; ReplayError where a tool is missing."""
    import shutil
    import subprocess

    from replay_browser import BrowserError, Chromium

    ffmpeg = shutil.which("ffmpeg")
    if not ffmpeg:
        raise ReplayError("ffmpeg is not installed (apt-get install ffmpeg)")
    try:
        browser = Chromium(width, height)
    except BrowserError as e:
        raise ReplayError(str(e)) from None
    enc = None
    try:
        browser.open(page)
        start, end = browser.evaluate("[replay.start, replay.end]")
        enc = subprocess.Popen([ffmpeg, "-y", "-loglevel", "error", "-f", "image2pipe", "-c:v", "mjpeg",
                                "-framerate", str(fps), "-i", "-", "-c:v", "libx264", "-preset", "veryfast",
                                "-crf", "26", "-pix_fmt", "yuv420p", out + ".tmp.mp4"], stdin=subprocess.PIPE)
        for k in range(int(math.floor((end - start) * fps)) + 1):
            browser.evaluate(f"replay.setTime({start + k / fps})")  # resolves once the frame is drawn
            enc.stdin.write(browser.screenshot("jpeg", 90))
        if browser.errors:
            raise ReplayError(f"{page}: " + "; ".join(browser.errors))
    except BrowserError as e:
        raise ReplayError(f"{page}: {e}") from None
    except BrokenPipeError:
        raise ReplayError(f"ffmpeg stopped reading the frames of {out}") from None
    finally:
        browser.close()
        if enc:
            try:
                enc.stdin.close()
            except BrokenPipeError:
                pass
            enc.wait()
    if enc.returncode != 0:
        raise ReplayError(f"ffmpeg failed ({enc.returncode}) on {out}")
    os.replace(out + ".tmp.mp4", out)
    return out


def screenshot(page, t, out, width=1280, height=720):
    """A PNG of a replay page at time t (the camera following the trunk), through headless chromium."""
    from replay_browser import BrowserError, Chromium

    try:
        with Chromium(width, height) as browser:
            browser.open(page)
            browser.evaluate(f"replay.setTime({float(t)})")
            with open(out, "wb") as f:
                f.write(browser.screenshot())
            if browser.errors:
                raise ReplayError(f"{page}: " + "; ".join(browser.errors))
    except BrowserError as e:
        raise ReplayError(f"{page}: {e}") from None
    return out


def main():
    import argparse
    import sys

    ap = argparse.ArgumentParser(description="A picture of a replay page at a time (the docs' figures); the pages "
                                             "themselves are written by tools/report.py.")
    ap.add_argument("page", help="a replay.html")
    ap.add_argument("--at", type=float, required=True, help="the run's time (s)")
    ap.add_argument("--png", required=True, help="the picture to write")
    a = ap.parse_args()
    try:
        print(screenshot(a.page, a.at, a.png))
    except ReplayError as e:
        sys.exit(f"replay: {e}")


if __name__ == "__main__":
    main()
