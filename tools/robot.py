"""A run's robot as its scenario names it: the resolved scenario.yaml, and each leg's chain in the URDF.

Used by tools/report.py (the planar link lengths of the foot-path figure) and tools/replay.py (the 3-D replay's
kinematics and shapes). The chain is what simulator/src/simbody_builder.cpp builds: every joint's origin (xyz, then
the fixed-axis roll-pitch-yaw rpy), then its motion about (revolute, continuous: q = the angle) or along (prismatic)
its axis; fixed joints weld the child to the parent.
"""
import os
import xml.etree.ElementTree as ET

import yaml

from telemetry import LEGS

JOINTS = ["hip1", "hip2", "knee"]  # the telemetry's L_q1, L_q2, L_q3


class RobotError(Exception):
    """A URDF that cannot be read as the plant's quadruped; the message names the file and what is missing."""


def read_scenario(run_dir):
    """The run's resolved scenario.yaml as a dict, or None when it is missing or not YAML."""
    p = os.path.join(run_dir, "scenario.yaml")
    if not os.path.exists(p):
        return None
    try:
        with open(p) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError:
        return None
    return doc if isinstance(doc, dict) else None


def scenario_robot(run_dir):
    """The URDF path of the run's scenario.yaml (top-level key robot), or None."""
    return (read_scenario(run_dir) or {}).get("robot")


def numbers(text, default):
    return [float(v) for v in (text or default).split()]


def joint_desc(j):
    o = j.find("origin")
    a = j.find("axis")
    return {"name": j.get("name"), "type": j.get("type"),
            "xyz": numbers(o.get("xyz") if o is not None else None, "0 0 0"),
            "rpy": numbers(o.get("rpy") if o is not None else None, "0 0 0"),
            "axis": numbers(a.get("xyz") if a is not None else None, "1 0 0")}


def spheres_of(link):
    """The <collision><sphere>s of a link: each one's centre (its origin's xyz) and radius."""
    out = []
    for c in link.findall("collision"):
        s = c.find("geometry/sphere")
        if s is not None:
            o = c.find("origin")
            out.append({"xyz": numbers(o.get("xyz") if o is not None else None, "0 0 0"), "r": float(s.get("radius"))})
    return out


def read_robot(urdf):
    """The quadruped of a URDF: {"name", "root", "mass", "trunk_spheres": [...], "legs": {leg: {"chain": [joint...],
    "foot": sphere}}}. A leg's chain runs from the root link to <leg>_foot, each joint with its "q": the index of
    its telemetry angle (0, 1, 2 for <leg>_hip1, _hip2, _knee) or None. Raises RobotError."""
    try:
        root = ET.parse(urdf).getroot()
    except (OSError, ET.ParseError, TypeError) as e:
        raise RobotError(f"cannot read the URDF {urdf}: {e}") from None
    links = {link.get("name"): link for link in root.findall("link")}
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    roots = [n for n in links if n not in by_child]
    if len(roots) != 1:
        raise RobotError(f"{urdf}: expected one root link, found {roots}")
    legs = {}
    for leg in LEGS:
        foot = f"{leg}_foot"
        if foot not in links:
            raise RobotError(f"{urdf}: no link {foot}")
        spheres = spheres_of(links[foot])
        if not spheres:
            raise RobotError(f"{urdf}: link {foot} has no <collision><sphere> (the foot)")
        chain, link = [], foot
        while link in by_child:
            j = by_child[link]
            d = joint_desc(j)
            d["q"] = next((k for k, n in enumerate(JOINTS) if d["name"] == f"{leg}_{n}"), None)
            chain.insert(0, d)
            link = j.find("parent").get("link")
        missing = [f"{leg}_{n}" for k, n in enumerate(JOINTS) if not any(d["q"] == k for d in chain)]
        if missing:
            raise RobotError(f"{urdf}: the chain from {roots[0]} to {foot} lacks joint(s) {', '.join(missing)}")
        legs[leg] = {"chain": chain, "foot": spheres[0]}  # the plant's foot point: its first sphere's centre
    mass = sum(float(m.get("value")) for m in root.findall("link/inertial/mass"))
    return {"name": root.get("name"), "urdf": os.path.basename(urdf), "root": roots[0], "mass": mass,
            "trunk_spheres": spheres_of(links[roots[0]]), "legs": legs}
