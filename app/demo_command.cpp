// `rockdem demo`: two bonded spheres of the granite model pulled apart until
// the bond breaks, force against opening printed beside the closed form.
#include <fmt/format.h>

#include "app/commands.hpp"
#include "engine/simulation.hpp"
#include "physics/material.hpp"

namespace rockdem::app {

namespace {
int run_demo() {
  const double ra = 1.0e-3, rb = 1.5e-3, gap = 0.25e-3;
  Material m;  // Table 3 granite: E_eq 68 GPa, t 8 MPa
  ParticleStore p;
  p.add({0, 0, 0}, ra, m.density);
  p.add({ra + rb + gap, 0, 0}, rb, m.density);
  p.flags[0] = p.flags[1] = kVelocityDriven;
  p.vel[1] = {0.01, 0, 0};
  Simulation sim(std::move(p), m);
  sim.bond(1.2);
  const PairLaw law = LawConstants(m).pair(ra, rb);
  fmt::print("rockdem demo: two bonded spheres (R = {} and {} mm, gap {} mm, gamma_int = 1.2)\n",
             ra * 1e3, rb * 1e3, gap * 1e3);
  fmt::print("kn = {:.4g} N/m, Fn,max = t A_int = {:.4g} N, expected rupture at {:.4g} um\n\n",
             law.kn, law.fn_max, law.fn_max / law.kn * 1e6);
  fmt::print("{:>14} {:>14} {:>14}\n", "opening [um]", "Fn [N]", "kn*opening [N]");
  const double d_eq = ra + rb + gap;
  int k = 0;
  while (sim.cracks().empty()) {
    const double opening = norm(sim.particles().pos[1] - sim.particles().pos[0]) - d_eq;
    sim.step();
    if (sim.cracks().empty() && k++ % 40 == 0)
      fmt::print("{:14.4f} {:14.4f} {:14.4f}\n", opening * 1e6, sim.particles().force[0].x,
                 law.kn * opening);
  }
  const CrackEvent& c = sim.cracks().front();
  fmt::print("\nbond broke ({}) at step {}, opening {:.4f} um, at x = {:.4f} mm\n",
             crack_type_name(c.type), c.step,
             (norm(sim.particles().pos[1] - sim.particles().pos[0]) - d_eq) * 1e6,
             c.position.x * 1e3);
  return 0;
}
}  // namespace

void add_demo_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("demo", "Two bonded spheres pulled to rupture");
  cmd->callback([] { command_exit_code() = run_demo(); });
}

}  // namespace rockdem::app
