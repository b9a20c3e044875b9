#include "lab/lab_job.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

std::unique_ptr<LabTest> make_lab_test(const LabJob& job, const SpecimenShape& shape) {
  if (job.test == "tension") return std::make_unique<TensionTest>(shape, job.tension);
  if (job.test == "ucs") return std::make_unique<UcsTest>(shape, job.ucs);
  if (job.test == "triaxial") return std::make_unique<TriaxialTest>(shape, job.triaxial);
  throw Error(fmt::format("unknown test '{}' (tension, ucs or triaxial)", job.test));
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
  out.rmin = s.rmin;
  out.rmax = s.rmax;
  out.warnings = s.warnings;
  if (job.test == "triaxial" && job.triaxial.confining_stress <= 0.0)
    out.warnings.push_back(
        "a triaxial test at confining_stress = 0: its lateral walls follow the outermost grains "
        "and sigma1 is taken on the area between them, larger than the specimen's (79 against "
        "101 MPa for frictionless platens on 1 000 spheres); the uniaxial test is test.type = "
        "\"ucs\" (test.platen_friction = 0 for frictionless ends)");
  LabRun run(*test, *s.sim, job.lab);
  if (before) before(run);
  out.result = run.run(progress, on_record);
  if (after) after(run);
  return out;
}

}  // namespace rockdem
