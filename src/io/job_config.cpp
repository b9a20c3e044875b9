#include "io/job_config.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/units.hpp"
#include "lab/triaxial_test.hpp"

namespace rockdem {

SpecimenConfig read_specimen_config(Config& c) {
  SpecimenConfig s;
  const char* sec = "specimen";
  s.packing_file = c.path(sec, "packing");
  PackingOptions& p = s.packing;
  p.count = static_cast<std::size_t>(c.integer(sec, "count", 10000, Range::closed(1, 1e8)));
  p.radius_ratio = c.number(sec, "radius_ratio", 2.0, Range::closed(1.0, 10.0));
  const std::string shape = c.text(sec, "shape", "prism", {"prism", "cylinder"});
  const double width = c.number(sec, "width", 0.05, Range::positive());
  const double height = c.number(sec, "height", 0.10, Range::positive());
  if (shape == "prism") {
    const double depth = c.number(sec, "depth", width, Range::positive());
    p.shape = SpecimenShape::prism(width, depth, height);
  } else {
    p.shape = SpecimenShape::cylinder(width, height);
  }
  p.seed = static_cast<std::uint64_t>(c.integer(sec, "seed", 1, Range::at_least(0)));
  p.pressure = c.number(sec, "packing_pressure", 1.0e-4, Range::open(0.0, 1e-2));
  p.floater_contacts = static_cast<int>(c.integer(sec, "floater_contacts", 3, Range::closed(0, 6)));
  s.bonding.max_overlap =
      c.number(sec, "max_overlap", BondingChoice{}.max_overlap, Range::non_negative());
  // Bonding by gamma_int, or by the coordination number it should give; the
  // default is the granite of Table 3, N = 13.
  const auto gamma = c.optional_number(sec, "gamma_int", Range::closed(1.0, 3.0));
  const auto n = c.optional_number(sec, "coordination", Range::open(0.0, 40.0));
  if (gamma && n)
    throw Error(
        fmt::format("{}: give gamma_int or coordination, not both", c.where(sec, "coordination")));
  if (gamma) {
    s.bonding.gamma = *gamma;
    if (c.has(sec, "coordination_of"))
      throw Error(
          fmt::format("{}: coordination_of says how a coordination is held; with gamma_int "
                      "given there is none",
                      c.where(sec, "coordination_of")));
  } else {
    s.bonding.coordination = n.value_or(13.0);
    if (!n)
      c.number(sec, "coordination", 13.0, Range::open(0.0, 40.0));  // into the resolved config
    // N over all particles (the paper's) or over the interior's only
    // (lab/specimen.hpp: the one that stays put as the spheres get smaller).
    s.bonding.coordination_of = c.text(sec, "coordination_of", "all", {"all", "interior"}) == "all"
                                    ? CoordinationOf::kAllParticles
                                    : CoordinationOf::kInterior;
  }
  return s;
}

Material read_material_config(Config& c) {
  Material m;
  const char* sec = "material";
  m.density = c.number(sec, "density", 2640.0, Range::positive());
  m.young_eq = c.number(sec, "young_eq", 68.0e9, Range::positive());
  // A modulus in GPa where Pa is meant (68 for 68e9): refused here, by its
  // name, before anything else reads it (it bounds the confining stress).
  if (m.young_eq < kSoftestRockModulus)
    throw Error(fmt::format(
        "{}: young_eq = {:g} Pa is below {:g} Pa, softer than any rock: config moduli and "
        "stresses are in Pa ({:g} GPa is {:g})",
        c.where(sec, "young_eq"), m.young_eq, kSoftestRockModulus, m.young_eq, m.young_eq * kGPa));
  m.kn_over_ks = c.number(sec, "kn_over_ks", 2.5, Range::positive());
  m.tensile_strength = c.number(sec, "tensile_strength", 8.0e6, Range::non_negative());
  const auto cohesion = c.optional_number(sec, "cohesion", Range::non_negative());
  const auto ratio = c.optional_number(sec, "cohesion_over_tensile", Range::non_negative());
  if (cohesion && ratio)
    throw Error(fmt::format("{}: give cohesion or cohesion_over_tensile, not both",
                            c.where(sec, "cohesion_over_tensile")));
  m.cohesion = cohesion ? *cohesion : ratio ? *ratio * m.tensile_strength : 1600.0e6;
  if (!cohesion && !ratio) c.number(sec, "cohesion", m.cohesion, Range::non_negative());
  const double phi = c.number(sec, "friction_angle_deg", 10.0, Range::closed(0.0, 89.0));
  const double phi_c = c.number(sec, "residual_friction_angle_deg", phi, Range::closed(0.0, 89.0));
  m.friction_angle = deg_to_rad(phi);
  m.residual_friction_angle = deg_to_rad(phi_c);
  m.softening = c.number(sec, "softening", 0.0, Range::non_negative());
  m.contact_point_arms =
      c.text(sec, "shear_kinematics", "yade", {"yade", "contact_point"}) == "contact_point";
  return m;
}

JobConfig read_job_config(Config& c) {
  JobConfig j;
  j.specimen = read_specimen_config(c);
  LabJob& job = j.job;
  job.material = read_material_config(c);
  job.bonding = j.specimen.bonding;
  if (!j.specimen.packing_file.empty() && c.has("specimen", "count"))
    job.count_beside_packing_file = j.specimen.packing.count;

  const char* eng = "engine";
  job.engine.damping = c.number(eng, "damping", 0.4, Range::closed(0.0, 0.99));
  job.engine.time_step = c.number(eng, "time_step", 0.0, Range::non_negative());
  job.engine.time_step_safety =
      c.number(eng, "time_step_safety", 0.5, Range::open_closed(0.0, 1.0));
  job.engine.skin_factor = c.number(eng, "skin", 0.2, Range::open_closed(0.0, 2.0));
  j.threads = static_cast<int>(c.integer(eng, "threads", 0, Range::closed(0, kMaxThreads)));
  j.job.lab.adapt_threads = c.flag(eng, "adapt_threads", true);

  const char* t = "test";
  job.test = c.text(t, "type", "ucs", {"tension", "ucs", "triaxial"});
  // Before a packing is made for nothing (a packing file's shape is known
  // once it is read: the test refuses it then).
  if (job.test == "triaxial" && j.specimen.packing_file.empty())
    require_triaxial_shape(j.specimen.packing.shape, c.where(t, "type") + ": ");
  // Left out: the quasi-static default of each test (the rate used is in
  // summary.json).
  const double rate = c.optional_number(t, "strain_rate", Range::positive()).value_or(0.0);
  job.tension.strain_rate = job.ucs.strain_rate = job.triaxial.strain_rate = rate;
  // The same default as a strain per P-wave transit (halve it to check that
  // a run is quasi-static).
  if (auto s = c.optional_number(t, "strain_per_transit", Range::open(0.0, 1e-3))) {
    if (rate > 0.0)
      throw Error(fmt::format("{}: give strain_rate or strain_per_transit, not both",
                              c.where(t, "strain_per_transit")));
    job.tension.strain_per_transit = job.ucs.strain_per_transit = job.triaxial.strain_per_transit =
        *s;
  }
  // The adaptive loading rate (lab/loading_rate.hpp) unless the rate is
  // given: a rate given is a rate held.
  LoadingRateOptions& lr = job.lab.loading_rate;
  lr.adaptive = c.text(t, "loading", rate > 0.0 ? "constant" : "adaptive",
                       {"adaptive", "constant"}) == "adaptive";
  lr.fastest = c.number(t, "fastest_rate_factor", lr.fastest, Range::closed(1.0, 100.0));
  lr.slowest = c.number(t, "slowest_rate_factor", lr.slowest, Range::open_closed(0.0, 1.0));
  lr.damage_per_strain = c.number(t, "damage_per_strain", lr.damage_per_strain, Range::positive());
  if (auto q = c.optional_number(t, "transit_strain_fraction", Range::closed(0.0, 1.0)))
    lr.transit_strain_fraction = *q;
  // Every test's keys are read whatever the type, so that switching the type
  // with --set test.type=... never turns a key into an unknown one.
  job.tension.zone_fraction = c.number(t, "zone_fraction", 0.1, Range::open(0.0, 0.4));
  job.ucs.platen_friction = c.number(t, "platen_friction", 0.5, Range::closed(0.0, 10.0));
  job.triaxial.confining_stress = c.number(t, "confining_stress", 5.0e6, Range::non_negative());
  // A stress of the order of E_eq would squeeze the specimen to nothing: a
  // value in MPa where Pa is meant (or the other way round on the command line).
  if (job.triaxial.confining_stress >= job.material.young_eq)
    throw Error(fmt::format(
        "{}: confining_stress = {:g} Pa is not below material.young_eq = {:g} "
        "Pa, so it would crush the specimen (config stresses are in Pa)",
        c.where(t, "confining_stress"), job.triaxial.confining_stress, job.material.young_eq));
  job.triaxial.servo_gain = c.number(t, "servo_gain", 0.5, Range::open_closed(0.0, 1.0));
  job.lab.stop_fraction = c.number(t, "stop_fraction", 0.5, Range::open(0.0, 1.0));
  job.lab.max_strain = c.number(t, "max_strain", 0.02, Range::open_closed(0.0, 0.5));
  job.lab.record_strain = c.number(t, "record_strain", 2.0e-6, Range::open(0.0, 0.01));
  job.lab.max_steps =
      static_cast<std::uint64_t>(c.integer(t, "max_steps", 50000000, Range::closed(1, 1e12)));

  // E and nu over a range of the rising curve (ISRM's average modulus);
  // 0.4-0.6 comes close to its tangent modulus at 50 %.
  const char* an = "analysis";
  CurveAnalysisOptions& ao = j.analysis;
  ao.fit_from = c.number(an, "modulus_fit_from", ao.fit_from, Range::open(0.0, 1.0));
  ao.fit_to = c.number(an, "modulus_fit_to", ao.fit_to, Range::open_closed(0.0, 1.0));
  if (ao.fit_to <= ao.fit_from)
    throw Error(
        fmt::format("{}: modulus_fit_to = {:g} is not above modulus_fit_from = {:g}: E "
                    "and nu are read between the two fractions of the peak",
                    c.where(an, "modulus_fit_to"), ao.fit_to, ao.fit_from));

  const char* o = "output";
  j.output.dir = c.text(o, "dir", "");
  j.output.vtk_strain = c.number(o, "vtk_strain", 0.0, Range::non_negative());
  // Frames come at most one a record: a smaller spacing (1e-6 for 1e-3, say)
  // would write a 10 000-sphere frame at every record, thousands of them.
  if (j.output.vtk_strain > 0.0 && j.output.vtk_strain < job.lab.record_strain)
    throw Error(
        fmt::format("{}: vtk_strain = {:g} is below test.record_strain = {:g}, and a "
                    "ParaView frame comes at most once a record: give 0 (no frames) or "
                    "at least {:g} (e.g. 5e-4 for a frame every 0.05 % of strain)",
                    c.where(o, "vtk_strain"), j.output.vtk_strain, job.lab.record_strain,
                    job.lab.record_strain));
  j.output.plots = c.flag(o, "plots", true);
  j.output.checkpoint_minutes = c.number(o, "checkpoint_minutes", 10.0, Range::non_negative());
  j.output.checkpoint_steps =
      static_cast<std::uint64_t>(c.integer(o, "checkpoint_steps", 0, Range::closed(0, 1e12)));
  return j;
}

bool ran_same_config(const std::string& ran, const std::string& resolved) {
  if (ran.empty()) return false;
  const std::string want = without_comment_lines(resolved);
  if (without_comment_lines(ran) == want) return true;
  try {
    Config earlier = Config::parse(ran, "config.toml", {});
    read_job_config(earlier);
    earlier.reject_unknown();
    return without_comment_lines(earlier.resolved_toml()) == want;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace rockdem
