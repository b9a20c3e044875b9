# A packing made by YADE itself (not by rockdem), for the 10 000-sphere
# parity runs: YADE's randomDensePack with a periodic cell of 2000 spheres
# (isotropic compaction by PeriIsoCompressor, the cell replicated over the
# box, spheres outside it dropped), radii uniform with Rmax/Rmin = 2, in the
# 50 x 50 x 100 mm prism of the paper. Note: randomDensePack compacts with a
# friction angle of 0.5 rad, so the packing is looser than the paper's
# (porosity 0.43 as rockdem measures it, N 3.3 at gamma_int 1; docs/PARITY.md).
# Writes OUTDIR/yade-packing.txt in the x y z r format both codes read.
#   yade -j1 -n -x scripts/parity/yade_specimen.py OUTDIR
import sys

from yade import pack

out = sys.argv[1]
sp = pack.randomDensePack(pack.inAlignedBox((0, 0, 0), (0.05, 0.05, 0.10)), radius=1.37e-3,
                          rRelFuzz=1.0 / 3.0, spheresInCell=2000, returnSpherePack=True, seed=1)
with open(out + "/yade-packing.txt", "w") as f:
    f.write("# made by YADE randomDensePack(inAlignedBox 0.05 x 0.05 x 0.10 m, radius 1.37e-3, "
            "rRelFuzz 1/3, spheresInCell 2000, seed 1): x y z r [m]\n")
    for c, r in sp:
        f.write("%.17g %.17g %.17g %.17g\n" % (c[0], c[1], c[2], r))
print("yade-packing.txt:", len(sp), "spheres")
