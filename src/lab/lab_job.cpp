#include "lab/lab_job.hpp"

#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/units.hpp"

namespace rockdem {

std::unique_ptr<LabTest> make_lab_test(const LabJob& job, const SpecimenShape& shape) {
  if (job.test == "tension") return std::make_unique<TensionTest>(shape, job.tension);
  if (job.test == "ucs") return std::make_unique<UcsTest>(shape, job.ucs);
  if (job.test == "triaxial") return std::make_unique<TriaxialTest>(shape, job.triaxial);
  throw Error(fmt::format("unknown test '{}' (tension, ucs or triaxial)", job.test));
}

std::vector<std::string> job_warnings(const LabJob& job) {
  std::vector<std::string> w;
  if (job.test == "triaxial" && job.triaxial.confining_stress <= 0.0)
    w.emplace_back(
        "a triaxial test at confining_stress = 0: its lateral walls follow the outermost grains "
        "and sigma1 is taken on the area between them, larger than the specimen's (79 against "
        "101 MPa for frictionless platens on 1 000 spheres); the uniaxial test is test.type = "
        "\"ucs\" (test.platen_friction = 0 for frictionless ends)");
  // A confining stress in MPa where Pa is meant (20 for 20e6) makes the
  // test a uniaxial one that says it is triaxial.
  if (job.test == "triaxial" && job.triaxial.confining_stress > 0.0 &&
      job.triaxial.confining_stress < kWeakestRockStrength)
    w.push_back(fmt::format(
        "test.confining_stress = {:g} Pa is below {:g} Pa, no confinement for a rock: config "
        "stresses are in Pa ({:g} MPa is {:g})",
        job.triaxial.confining_stress, kWeakestRockStrength, job.triaxial.confining_stress,
        job.triaxial.confining_stress * kMPa));
  // A bond strength in MPa where Pa is meant gives a rock a million times
  // too weak; a density in g/cm3 changes no quasi-static stress and so
  // would show only in the times. (The weakest rocks' bonds hold 0.1 MPa.)
  const Material& m = job.material;
  for (const auto& [name, value] :
       {std::pair{"tensile_strength", m.tensile_strength}, std::pair{"cohesion", m.cohesion}})
    if (value > 0.0 && value < kWeakestRockStrength)
      w.push_back(fmt::format(
          "material.{} = {:g} Pa is below {:g} Pa, weaker than any rock's bond: config stresses "
          "are in Pa ({:g} MPa is {:g})",
          name, value, kWeakestRockStrength, value, value * kMPa));
  if (m.density < kLightestRockDensity)
    w.push_back(fmt::format(
        "material.density = {:g} kg/m3 is below {:g} kg/m3, lighter than any rock: it is in "
        "kg/m3 ({:g} g/cm3 is {:g})",
        m.density, kLightestRockDensity, m.density, m.density * 1e3));
  return w;
}

LabJobResult run_lab_job(const Packing& packing, const LabJob& job,
                         const std::function<void(const Progress&)>& progress,
                         const RecordHook& on_record, const std::function<void(LabRun&)>& before,
                         const std::function<void(LabRun&)>& after) {
  std::unique_ptr<LabTest> test = make_lab_test(job, packing.shape);
  Specimen s = make_specimen(packing, job.material, job.engine, job.bonding);
  LabJobResult out;
  out.particles = packing.size();
  out.bonds = s.bonds;
  out.gamma = s.gamma;
  out.coordination = s.coordination;
  out.interior_coordination = s.interior_coordination;
  if (const auto affine = interior_affine_elasticity(s, job.material)) {
    out.affine_young_modulus = affine->young_modulus;
    out.affine_poisson_ratio = affine->poisson_ratio;
  }
  out.rmin = s.rmin;
  out.rmax = s.rmax;
  out.warnings = s.warnings;
  for (std::string& w : job_warnings(job)) out.warnings.push_back(std::move(w));
  if (job.count_beside_packing_file > 0 && job.count_beside_packing_file != packing.size())
    out.warnings.push_back(fmt::format(
        "specimen.count = {} is not used: the specimen is the {} spheres of its packing file "
        "(specimen.packing), which count, seed and radius_ratio do not change",
        job.count_beside_packing_file, packing.size()));
  LabRun run(*test, *s.sim, job.lab);
  if (before) before(run);
  out.result = run.run(progress, on_record);
  if (after) after(run);
  return out;
}

}  // namespace rockdem
