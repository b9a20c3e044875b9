// One lab test from start to finish: specimen from a packing, the test the
// options name, the run. What `rockdem run`, the envelope and the
// calibration all do, each with its own options.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "lab/lab_run.hpp"
#include "lab/specimen.hpp"
#include "lab/tension_test.hpp"
#include "lab/triaxial_test.hpp"
#include "lab/ucs_test.hpp"

namespace rockdem {

struct LabJob {
  Material material;
  EngineOptions engine;
  BondingChoice bonding;
  std::string test = "ucs";  // "tension", "ucs", "triaxial"
  TensionOptions tension;
  UcsOptions ucs;
  TriaxialOptions triaxial;
  LabOptions lab;
  // specimen.count when the config gives it beside a packing file, whose
  // spheres it does not change (0: not given); a run warns when they differ.
  std::size_t count_beside_packing_file = 0;
};

struct LabJobResult {
  LabResult result;
  std::size_t particles = 0, bonds = 0;
  double gamma = 1.0, coordination = 0.0, rmin = 0.0, rmax = 0.0;
  double interior_coordination = 0.0;  // N of the interior particles (lab/specimen.hpp)
  // E and nu of the interior's bonds under a uniform strain
  // (interior_affine_elasticity); NaN when the interior has too few bonds.
  double affine_young_modulus = std::numeric_limits<double>::quiet_NaN();
  double affine_poisson_ratio = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> warnings;
};

// Makes the test object for job.test; throws Error for an unknown name.
std::unique_ptr<LabTest> make_lab_test(const LabJob& job, const SpecimenShape& shape);

// What a run of this job warns of before it starts, beside its specimen's
// warnings: a triaxial test at sigma3 = 0 or at a few Pa, and material values in range
// but most likely in another unit (config values are SI: Pa, kg/m3).
std::vector<std::string> job_warnings(const LabJob& job);

// `before` sees the run before it starts (to load a checkpoint into it),
// `after` when it has stopped (to checkpoint an interrupted run).
LabJobResult run_lab_job(const Packing& packing, const LabJob& job,
                         const std::function<void(const Progress&)>& progress = {},
                         const RecordHook& on_record = {},
                         const std::function<void(LabRun&)>& before = {},
                         const std::function<void(LabRun&)>& after = {});

}  // namespace rockdem
