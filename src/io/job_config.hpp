// A run's configuration: one TOML section per type, as LAMMPS maps its input
// deck to classes. Every key is documented in docs/config.md.
//
//   [specimen]  the packing (generated or read) and the bonding range
//   [material]  the micro-parameters of the bond law (physics::Material)
//   [engine]    damping, time step, threads (engine::EngineOptions)
//   [test]      which lab test and its loading (lab::*Options)
//   [analysis]  where the curve analysis reads E and nu (CurveAnalysisOptions)
//   [output]    what is written and how often
#pragma once

#include <string>
#include <vector>

#include "analysis/curve_analysis.hpp"
#include "engine/simulation.hpp"
#include "geometry/packing.hpp"
#include "io/config.hpp"
#include "lab/lab_job.hpp"
#include "physics/material.hpp"

namespace rockdem {

struct SpecimenConfig {
  std::string packing_file;  // empty: generate
  PackingOptions packing;
  BondingChoice bonding;
};

struct OutputConfig {
  std::string dir;          // results directory; empty: from the config name
  double vtk_strain = 0.0;  // axial strain between VTK frames; 0 = no VTK
  bool plots = true;        // figures in the results directory (report.html is always written)
  double checkpoint_minutes = 10.0;    // wall time between checkpoints; 0 = none on schedule
  std::uint64_t checkpoint_steps = 0;  // steps between checkpoints; 0 = none on schedule
};

struct JobConfig {
  SpecimenConfig specimen;
  LabJob job;       // material, engine, bonding, test and its options
  int threads = 0;  // 0 = all cores
  // The E, nu window (fractions of the peak); changes no simulation, only
  // what is read off its curve. `compression` is set by the test run.
  CurveAnalysisOptions analysis;
  OutputConfig output;
};

// Reads every section; leaves unknown-key checking to the caller's
// reject_unknown() so that commands can read extra sections first.
JobConfig read_job_config(Config& c);

// Whether a run whose resolved config is `ran` (its config.toml's text) ran
// the config `resolved` (a resolved_toml() of this build): the same text,
// comments aside, or the same once `ran` is resolved by this build, so that
// a run of an earlier build, whose file lacks a key added since with its
// default, still counts (a key this build does not know: another config).
bool ran_same_config(const std::string& ran, const std::string& resolved);

// The specimen and material sections alone (used by `rockdem pack`).
SpecimenConfig read_specimen_config(Config& c);
Material read_material_config(Config& c);

}  // namespace rockdem
