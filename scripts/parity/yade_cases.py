# Runs the few-sphere cases of tests/parity/cases.toml in YADE's JCFpm and
# writes, per case, tests/parity/<name>.csv: the force on the last sphere and
# the torques on every sphere after each step. Run through
# scripts/yade_parity.sh (yade -n -x scripts/parity/yade_cases.py OUTDIR).
import math
import os
import sys
import tomllib

from yade import *  # noqa: F401,F403  (O, engines, materials)
from yade import utils

root = os.environ.get("ROCKDEM_ROOT", os.getcwd())  # yade's execfile hides __file__
out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "tests", "parity")
with open(os.path.join(root, "tests", "parity", "cases.toml"), "rb") as f:
    spec = tomllib.load(f)
mat = spec["material"]


def run(case):
    O.reset()
    gamma = case["gamma"]
    poisson = 1.0 / mat["kn_over_ks"]  # JCFpm's ks = kn * poisson
    spheres = O.materials.append(JCFpmMat(
        young=mat["young_eq"], poisson=poisson, density=mat["density"],
        frictionAngle=math.radians(mat["friction_angle_deg"]),
        tensileStrength=mat["tensile_strength"], cohesion=mat["cohesion"]))
    radii = case["radii"]
    centres = [case.get("a", [0.0, 0.0, 0.0])]
    if len(radii) > 1:
        centres.append(case["b"])
    ids = []
    for c, r in zip(centres, radii):
        b = utils.sphere(tuple(c), r, material=spheres)
        b.state.blockedDOFs = "xyzXYZ"  # every sphere is driven
        ids.append(O.bodies.append(b))
    if "platen_friction" in case:
        walls = O.materials.append(FrictMat(
            young=mat["young_eq"], poisson=poisson, density=mat["density"],
            frictionAngle=math.atan(case["platen_friction"])))
        # The platen is the plane z = 0; the sphere's friction angle (30 deg)
        # is above atan(0.5), so FrictPhys's min() gives the platen's.
        O.bodies.append(utils.box((0, 0, -0.01), (0.01, 0.01, 0.01), fixed=True, material=walls))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=gamma, label="bo1"),
                               Bo1_Box_Aabb()]),
        InteractionLoop(
            [Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=gamma, label="ig2"),
             Ig2_Box_Sphere_ScGeom()],
            [Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1),
             Ip2_FrictMat_FrictMat_FrictPhys()],
            [Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(),
             Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.0),
    ]
    O.dt = case["dt"]
    phases = sorted(case["phase"], key=lambda p: p["from"])
    rows = []
    for step in range(case["steps"]):
        for ph in phases:
            if ph["from"] == step:
                for key, i in (("a", 0), ("b", 1)):
                    if i < len(ids):
                        O.bodies[ids[i]].state.vel = Vector3(*ph.get("v" + key, [0, 0, 0]))
                        O.bodies[ids[i]].state.angVel = Vector3(*ph.get("w" + key, [0, 0, 0]))
        O.step()
        if step == 0:
            bo1.aabbEnlargeFactor = 1.0  # gamma_int back to 1 after the first step
            ig2.interactionDetectionFactor = 1.0
        last = ids[-1]
        f = O.forces.f(last)
        row = [step, f[0], f[1], f[2]]
        for i in ids:
            t = O.forces.t(i)
            row += [t[0], t[1], t[2]]
        rows.append(row)
    cols = ["step", "fx", "fy", "fz"] + [f"t{n}{c}" for n in "ab"[:len(ids)] for c in "xyz"]
    path = os.path.join(out_dir, case["name"] + ".csv")
    with open(path, "w") as out:
        out.write("# YADE JCFpm, " + case["name"] + ": force on the last sphere, torques, after each step\n")
        out.write(",".join(cols) + "\n")
        for r in rows:
            out.write(str(r[0]) + "," + ",".join(repr(float(v)) for v in r[1:]) + "\n")
    print(f"{case['name']}: {len(rows)} steps -> {path}")


for case in spec["case"]:
    run(case)
