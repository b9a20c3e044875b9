# A direct tension or uniaxial compression test in YADE's JCFpm with the
# protocol of rockdem's (src/lab/tension_test.cpp, ucs_test.cpp), on a
# packing file, with the parameters, time step and strain rate of a rockdem
# run (its summary.json and config.toml). Writes OUT.csv (strain, stress,
# cracks per record) and OUT.json (bonds, peak, steps, seconds per step).
#   yade -j1 -n -x scripts/parity/yade_lab.py RUNDIR OUT [MAX_STRAIN [gauge]]
# RUNDIR: a rockdem results directory (packing.txt, summary.json, config.toml).
# MAX_STRAIN: stop at this axial strain (YADE is slow: the start of a curve).
# gauge (UCS): also record the strains of rockdem's gauge on the middle half
# (src/lab/strain_gauge.cpp: the least-squares slope of each displacement
# component against the reference position, over the particles whose centre
# lay in the middle half of the height at the start).
import json
import math
import os
import sys
import time
import tomllib

from yade import utils

t_start = time.time()
run_dir, out = sys.argv[1], sys.argv[2]
max_strain = float(sys.argv[3]) if len(sys.argv) > 3 else math.inf
record_gauge = len(sys.argv) > 4 and sys.argv[4] == "gauge"
summary = json.load(open(os.path.join(run_dir, "summary.json")))
cfg = tomllib.load(open(os.path.join(run_dir, "config.toml"), "rb"))
mat, test = cfg["material"], cfg["test"]
kind = summary["test"]
gamma = summary["specimen"]["gamma_int"]
dt = summary["run"]["time_step"]
rate = summary["run"]["strain_rate"]

spheres_xr = []
for line in open(os.path.join(run_dir, "packing.txt")):
    if line.strip() and not line.startswith("#"):
        x, y, z, r = map(float, line.split()[:4])
        spheres_xr.append(((x, y, z), r))
lo = [min(c[a] - r for c, r in spheres_xr) for a in range(3)]
hi = [max(c[a] + r for c, r in spheres_xr) for a in range(3)]
height = hi[2] - lo[2]
area = (hi[0] - lo[0]) * (hi[1] - lo[1])  # rockdem's outline of a packing file

cohesion = mat.get("cohesion", mat.get("cohesion_over_tensile", 0) * mat["tensile_strength"])


def jcfpm(strength_scale):
    return JCFpmMat(young=mat["young_eq"], poisson=1.0 / mat["kn_over_ks"], density=mat["density"],
                    frictionAngle=math.radians(mat["friction_angle_deg"]),
                    residualFrictionAngle=math.radians(mat.get("residual_friction_angle_deg",
                                                               mat["friction_angle_deg"])),
                    tensileStrength=strength_scale * mat["tensile_strength"],
                    cohesion=strength_scale * cohesion)


free_mat = O.materials.append(jcfpm(1.0))
# The recovery zones of the tension test: a bond takes the smaller strength of
# its two particles, so only bonds with both ends in a zone are unbreakable.
zone_mat = O.materials.append(jcfpm(1e12))
zone = test.get("zone_fraction", 0.1) * height
free_length = height - 2 * zone

ids, top, bottom = [], [], []
for c, r in spheres_xr:
    z = c[2] - lo[2]
    in_zone = kind == "tension" and (z <= zone or z >= height - zone)
    b = utils.sphere(c, r, material=zone_mat if in_zone else free_mat)
    i = O.bodies.append(b)
    ids.append(i)
    if in_zone:
        (top if z >= height - zone else bottom).append(i)

engines_ig2 = [Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=gamma, label="ig2")]
engines_ip2 = [Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1)]
engines_law = [Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM()]
bounds = [Bo1_Sphere_Aabb(aabbEnlargeFactor=gamma, label="bo1")]
platens = []
if kind == "tension":
    speed = 0.5 * rate * free_length
    mid = lo[2] + 0.5 * height
    top_set, zone_set = set(top), set(top) | set(bottom)
    for i in ids:
        s = O.bodies[i].state
        if i in zone_set:
            s.blockedDOFs = "xyzXYZ"
            s.vel = Vector3(0, 0, speed if i in top_set else -speed)
        else:
            s.vel = Vector3(0, 0, speed * (s.pos[2] - mid) / (0.5 * free_length))
else:
    speed = 0.5 * rate * height
    mu = test.get("platen_friction", 0.5)
    wall_mat = O.materials.append(FrictMat(young=mat["young_eq"], poisson=1.0 / mat["kn_over_ks"],
                                           density=mat["density"], frictionAngle=math.atan(mu)))
    big = 10 * max(hi[0] - lo[0], hi[1] - lo[1])
    t = 0.01
    cx, cy = 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])
    for zc, v in ((lo[2] - t, speed), (hi[2] + t, -speed)):
        w = utils.box((cx, cy, zc), (big, big, t), fixed=True, material=wall_mat)
        w.state.vel = Vector3(0, 0, v)
        platens.append(O.bodies.append(w))
    bounds.append(Bo1_Box_Aabb())
    engines_ig2.append(Ig2_Box_Sphere_ScGeom())
    # The platen friction is mu itself, not the smaller of the two materials'
    # angles (FrictPhys's default), as in rockdem.
    engines_ip2.append(Ip2_FrictMat_FrictMat_FrictPhys(
        frictAngle=MatchMaker(matches=((wall_mat, free_mat, math.atan(mu)),))))
    engines_law.append(Law2_ScGeom_FrictPhys_CundallStrack())

O.engines = [
    ForceResetter(),
    InsertionSortCollider(bounds),
    InteractionLoop(engines_ig2, engines_ip2, engines_law),
    NewtonIntegrator(damping=cfg.get("engine", {}).get("damping", 0.4)),
]
O.dt = dt


def axial_strain():
    if kind == "tension":
        return 2 * speed * (O.iter * dt) / free_length
    zb, zt = O.bodies[platens[0]].state.pos[2] + t, O.bodies[platens[1]].state.pos[2] - t
    return 1.0 - (zt - zb) / height


def axial_stress():
    if kind == "tension":
        pull = -sum(O.forces.f(i)[2] for i in top) + sum(O.forces.f(i)[2] for i in bottom)
        return 0.5 * pull / area
    # The specimen pushes the bottom platen down and the top one up.
    return 0.5 * (O.forces.f(platens[1])[2] - O.forces.f(platens[0])[2]) / area


gauge = []  # (id, reference position) of the middle half's particles
if record_gauge:
    mid = lo[2] + 0.5 * height
    gauge = [(i, Vector3(O.bodies[i].state.pos)) for i in ids
             if abs(O.bodies[i].state.pos[2] - mid) <= 0.25 * height]


def gauge_strains():
    n = len(gauge)
    mean = [sum(x0[a] for _, x0 in gauge) / n for a in range(3)]
    e = []
    for a in range(3):
        num = sum((x0[a] - mean[a]) * (O.bodies[i].state.pos[a] - x0[a]) for i, x0 in gauge)
        den = sum((x0[a] - mean[a]) ** 2 for _, x0 in gauge)
        e.append(num / den)
    return e


t_setup = time.time()
O.step()
print("setup %.1f s, first step %.1f s" % (t_setup - t_start, time.time() - t_setup), flush=True)
bo1.aabbEnlargeFactor = 1.0  # gamma_int back to 1 after the first step
ig2.interactionDetectionFactor = 1.0
bonds = sum(1 for i in O.interactions if i.isReal and isinstance(i.phys, JCFpmPhys) and i.phys.isCohesive)
stop_fraction = test.get("stop_fraction", 0.5)
record_every = max(1, int(round(test.get("record_strain", 2e-6) / (rate * dt))))
max_steps = int(1.5 * summary["run"]["steps"]) + 1000
law = [e for e in O.engines[2].lawDispatcher.functors if isinstance(e, Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM)][0]
rows, peak = [], 0.0
t0 = time.time()
while O.iter < max_steps:
    O.run(record_every, True)
    s = axial_stress()
    rows.append((O.iter, axial_strain(), s, law.nbTensCracks, law.nbShearCracks)
                + (tuple(gauge_strains()) if gauge else ()))
    peak = max(peak, s)
    if peak > 0 and s < stop_fraction * peak and len(rows) > 10:
        break
    if rows[-1][1] >= max_strain:
        break
seconds = time.time() - t0
with open(out + ".csv", "w") as f:
    f.write("# YADE JCFpm %s on %s (gamma_int %.6g, dt %.6g s, strain rate %.6g /s)\n"
            % (kind, os.path.basename(run_dir), gamma, dt, rate))
    f.write("step,axial_strain,axial_stress,tensile_cracks,shear_cracks"
            + (",gauge_exx,gauge_eyy,gauge_ezz" if gauge else "") + "\n")
    for r in rows:
        f.write("%d,%.9g,%.9g,%d,%d" % r[:5] + "".join(",%.9g" % v for v in r[5:]) + "\n")
peak_row = max(rows, key=lambda r: r[2])
json.dump({"test": kind, "particles": len(ids), "bonds": bonds,
           "coordination_number": 2.0 * bonds / len(ids), "gamma_int": gamma,
           "peak_stress": peak_row[2], "peak_strain": peak_row[1], "steps": O.iter,
           "seconds_per_step": seconds / max(1, O.iter - 1), "time_step": dt},
          open(out + ".json", "w"), indent=1)
print(kind, "peak %.4g MPa at %.4g %%, N %.3f, %d steps, %.2f ms/step"
      % (peak_row[2] / 1e6, 100 * peak_row[1], 2.0 * bonds / len(ids), O.iter,
         1e3 * seconds / max(1, O.iter - 1)))
