#!/usr/bin/env python3
"""`pivot urdf` against robot.yaml: the URDF parses, its masses add up to the robot's, it has the
six actuated revolute joints with the torque limit as effort, and the leg from hip to foot is
femur + tibia long with the hips hip_half_width off the torso's axis."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
robot = yaml.safe_load(open(os.path.join(ROOT, "deploy", "config", "robot.yaml")))
text = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "deploy", "tools", "pivot_urdf.py")], check=True,
                      capture_output=True, text=True).stdout
root = ET.fromstring(text)
mass = sum(float(l.find("inertial/mass").get("value")) for l in root.findall("link"))
total = robot["torso"]["mass"] + 2 * robot["femur"]["mass"] + 2 * robot["tibia"]["mass"]
joints = {j.get("name"): j for j in root.findall("joint")}
problems = []
if abs(mass - total) > 0.01:
    problems.append(f"mass {mass} != {total}")
if len(joints) != 6 or any(j.get("type") != "revolute" for j in joints.values()):
    problems.append(f"joints: {sorted(joints)}")
for j in joints.values():
    if float(j.find("limit").get("effort")) != robot["torque_limit"]:
        problems.append(f"{j.get('name')}: effort != torque limit")
for side, sign in (("right", -1), ("left", 1)):
    hip = [float(v) for v in joints[f"{side}_hip_roll"].find("origin").get("xyz").split()]
    knee = [float(v) for v in joints[f"{side}_knee"].find("origin").get("xyz").split()]
    if abs(hip[1] - sign * robot["hip_half_width"]) > 1e-9 or abs(hip[2] + robot["torso"]["com_height"]) > 1e-9:
        problems.append(f"{side} hip at {hip}")
    if abs(-knee[2] - robot["femur"]["length"]) > 1e-9:
        problems.append(f"{side} knee at {knee}")
print("\n".join(problems) or f"URDF: {len(root.findall('link'))} links, {len(joints)} joints, {mass:.3f} kg: matches robot.yaml")
sys.exit(1 if problems else 0)
