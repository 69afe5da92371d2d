#!/usr/bin/env python3
"""Independent reading of CASPR XML models (xml.etree + numpy), against `cdpr import caspr`.

Written from CASPR's definitions, not from cdpr's importer: the link-0 attachment is the drawing
point in the base frame, the link-1 attachment is in the joint frame (attachment_reference="joint")
or from the CoM ("com"); `inertia ref="joint"` is moved to the CoM by the parallel-axis theorem;
the SPATIAL_EULER_XYZ pose q = [x y z a b g] has R = Rx(a) Ry(b) Rz(g). At seeded random CASPR
poses, the lengths, wrench matrix W, mass matrix M and gravity wrench g computed here must equal
what `cdpr inspect` prints for the imported robot file, to 1e-9. A `base_rotating_pulley` (CAROCA's
set `with_rotating_pulleys`) is computed with CASPR's own formulas
(BaseRotatingPulleyAttachment.ComputePulleyLeavingLocation): the cable leaves the pulley at r_A,
the length adds the arc R*acos(...), and W uses the unit vector from the attachment to r_A.

usage: caspr_crosscheck.py CDPR_BINARY FIXTURE_DIR WORK_DIR
"""
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

GRAVITY = 9.81  # CASPR's, along -z of the base frame
TOLERANCE = 1e-9


def vec(text):
    return np.array([float(v) for v in text.split()])


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def read_body(path):
    root = ET.parse(path).getroot()
    links = root if root.tag == "links" else root.find("links")
    (link,) = links.findall("link_rigid")
    phys = link.find("physical")
    mass = float(phys.find("mass").text)
    com = vec(phys.find("com_location").text)
    inertia = phys.find("inertia")
    k = {n: float(inertia.find(n).text) for n in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")}
    matrix = np.array([[k["Ixx"], k["Ixy"], k["Ixz"]],
                       [k["Ixy"], k["Iyy"], k["Iyz"]],
                       [k["Ixz"], k["Iyz"], k["Izz"]]])
    if inertia.get("ref") == "joint":
        matrix = matrix - mass * (com @ com * np.eye(3) - np.outer(com, com))
    return mass, com, matrix


def read_cables(path, com, cable_set):
    root = ET.parse(path).getroot()
    wanted = cable_set or root.get("default_cable_set")
    (cset,) = [s for s in root.findall("cable_set") if s.get("id") == wanted]
    anchors, attachments, pulleys = [], [], []
    for cable in cset.findall("cable_ideal"):
        pulley = cable.find("attachments").find("base_rotating_pulley")
        if pulley is not None:
            anchors.append(vec(pulley.find("fixed_location").text))
            pulleys.append((float(pulley.find("pulley_radius").text),
                            vec(pulley.find("cable_entry_vector").text)))
        else:
            pulleys.append(None)
        for att in cable.find("attachments").findall("attachment"):
            location = vec(att.find("location").text)
            if int(att.find("link").text) == 0:
                anchors.append(location)
            else:
                offset = com if cable.get("attachment_reference") == "com" else np.zeros(3)
                attachments.append(offset + location)
    return np.array(anchors), np.array(attachments), pulleys


def pulley_leaving(r_F, v_F, r_B, R):
    """CASPR's ComputePulleyLeavingLocation: leaving point r_A and arc length."""
    n_plane = np.cross(v_F, r_B - r_F)
    n_unit = n_plane / np.linalg.norm(n_plane)
    v_FC = np.cross(n_plane, v_F)
    r_C = r_F + R * v_FC / np.linalg.norm(v_FC)
    rho = R / np.linalg.norm(r_B - r_C)
    r_A = r_C + rho ** 2 * (r_B - r_C) - rho * np.sqrt(1 - rho ** 2) * np.cross(n_unit, r_B - r_C)
    n1 = (r_F - r_C) / np.linalg.norm(r_F - r_C)
    n2 = (r_A - r_C) / np.linalg.norm(r_A - r_C)
    return r_A, R * np.arccos(n1 @ n2)


def expected_terms(body, cables, q):
    mass, com, inertia = body
    anchors, attachments, pulleys = cables
    position = q[:3]
    rotation = rot_x(q[3]) @ rot_y(q[4]) @ rot_z(q[5])
    lengths, columns = [], []
    for a, b, pulley in zip(anchors, attachments, pulleys):
        arm = rotation @ b
        arc = 0.0
        if pulley is not None:
            a, arc = pulley_leaving(a, pulley[1], position + arm, pulley[0])
        cable = a - position - arm
        length = np.linalg.norm(cable)
        u = cable / length
        length += arc
        lengths.append(length)
        columns.append(np.concatenate([u, np.cross(arm, u)]))
    c = rotation @ com
    about_reference = rotation @ inertia @ rotation.T + mass * (c @ c * np.eye(3) - np.outer(c, c))
    mass_matrix = np.block([[mass * np.eye(3), -mass * skew(c)], [mass * skew(c), about_reference]])
    weight = np.array([0.0, 0.0, -mass * GRAVITY])
    gravity = np.concatenate([weight, np.cross(c, weight)])
    return np.array(lengths), np.array(columns).T, mass_matrix, gravity, rotation


def cdpr_pose(q, rotation):
    """cdpr's [x y z roll pitch yaw] with R = Rz(yaw) Ry(pitch) Rx(roll)."""
    pitch = np.arcsin(-rotation[2, 0])
    roll = np.arctan2(rotation[2, 1], rotation[2, 2])
    yaw = np.arctan2(rotation[1, 0], rotation[0, 0])
    return [q[0], q[1], q[2], roll, pitch, yaw]


def close(name, got, want):
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    error = np.max(np.abs(got - want) / np.maximum(1.0, np.abs(want)))
    if not error <= TOLERANCE:
        raise AssertionError(f"{name}: differs by {error:.3g} (relative), cdpr {got} vs XML {want}")


def check(binary, fixtures, work, bodies, cables, cable_set=None, seed=0):
    robot = os.path.join(work, f"{bodies}_{cable_set or 'default'}.yaml")
    command = [binary, "import", "caspr", os.path.join(fixtures, bodies), os.path.join(fixtures, cables),
               "--out", robot]
    if cable_set:
        command += ["--cable-set", cable_set]
    subprocess.run(command, check=True, capture_output=True)
    body = read_body(os.path.join(fixtures, bodies))
    cable_points = read_cables(os.path.join(fixtures, cables), body[1], cable_set)
    rng = np.random.default_rng(seed)
    for _ in range(6):
        q = np.concatenate([rng.uniform([-0.5, -0.5, 1.0], [0.5, 0.5, 2.0]), rng.uniform(-0.4, 0.4, 3)])
        lengths, wrench, mass_matrix, gravity, rotation = expected_terms(body, cable_points, q)
        pose = cdpr_pose(q, rotation)
        out = subprocess.run([binary, "inspect", robot, "--pose"] + [repr(float(v)) for v in pose],
                             check=True, capture_output=True, text=True).stdout
        got = json.loads(out)
        where = f"{bodies} {cable_set or ''} q={np.round(q, 4)}"
        close(f"{where} lengths", got["lengths"], lengths)
        close(f"{where} W", got["wrench_matrix"], wrench)
        close(f"{where} M", got["mass_matrix"], mass_matrix)
        close(f"{where} g", got["gravity_wrench"], gravity)
    print(f"ok: {bodies} / {cables} ({cable_set or 'default cable set'})")


def main():
    binary, fixtures, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    check(binary, fixtures, work, "CoGiRo_bodies.xml", "CoGiRo_cables.xml", seed=1)
    check(binary, fixtures, work, "CoGiRo_joint_inertia_bodies.xml", "CoGiRo_cables.xml", seed=2)
    check(binary, fixtures, work, "CAROCA_bodies.xml", "CAROCA_cables.xml", seed=3)
    check(binary, fixtures, work, "CAROCA_bodies.xml", "CAROCA_cables.xml", "gazebo_sim", seed=4)
    check(binary, fixtures, work, "CAROCA_bodies.xml", "CAROCA_cables.xml", "with_rotating_pulleys",
          seed=7)
    check(binary, fixtures, work, "NIST_RoboCrane_bodies.xml", "NIST_RoboCrane_cables.xml", seed=5)
    check(binary, fixtures, work, "IPAnema_2_bodies.xml", "IPAnema_2_cables.xml", seed=6)


if __name__ == "__main__":
    main()
