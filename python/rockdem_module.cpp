// The Python module _rockdem (imported through python/rockdem/__init__.py):
// the engine and the command line of rockdem, not a second implementation.
// Layer on top: it includes the engine and the commands; they know nothing
// of it.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/commands.hpp"
#include "core/adaptive_threads.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "engine/energy.hpp"
#include "io/build_identity.hpp"
#include "io/job_config.hpp"
#include "io/memory_limit.hpp"
#include "io/packing_cache.hpp"
#include "io/packing_file.hpp"
#include "io/results.hpp"
#include "lab/lab_job.hpp"
#include "lab/specimen.hpp"

namespace py = pybind11;
using namespace rockdem;

namespace {

// The thread count the process started with (OMP_NUM_THREADS, or all cores):
// what set_threads(0) goes back to, as the command line's --threads 0.
const int kInitialThreads = thread_count();

// OpenMP's thread count is the calling thread's: a thread Python starts
// began with the process's default, not with what set_threads() gave the
// thread that called it (set_threads(1), then a simulation stepped in a
// ThreadPoolExecutor ran on 2). So set_threads() also leaves its count
// here, numbered, and every call that runs something takes up a count it
// has not seen on its own thread; a count set on the thread since (a
// config's engine.threads) stays until set_threads() is called again.
std::atomic<std::uint64_t> g_set_threads{0};   // (number << 32) | count; 0 before any call
thread_local std::uint64_t t_set_threads = 0;  // the last one this thread took up

void take_up_set_threads() {
  const std::uint64_t asked = g_set_threads.load();
  if (asked == t_set_threads) return;
  t_set_threads = asked;
  set_thread_count(static_cast<int>(asked & 0xffffffffU));
}

void set_threads(int n) {
  if (n < 0 || n > kMaxThreads)
    throw Error(fmt::format("threads must be in [0, {}] (0: the default, {}), not {}", kMaxThreads,
                            kInitialThreads, n));
  static std::atomic<std::uint64_t> calls{0};
  const int count = n > 0 ? n : kInitialThreads;
  g_set_threads = (++calls << 32) | static_cast<std::uint64_t>(count);
  take_up_set_threads();
}

int threads() {
  take_up_set_threads();
  return thread_count();
}

// The command line in this process, with the signal handlers it installs
// given back to Python afterwards.
int command_line(const std::vector<std::string>& args) {
  take_up_set_threads();
  std::vector<const char*> argv{"rockdem"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, nullptr, &old_int);
  sigaction(SIGTERM, nullptr, &old_term);
  interrupt_flag() = false;
  int code = 0;
  {
    py::gil_scoped_release unlocked;
    code = app::run_command_line(static_cast<int>(argv.size()), argv.data());
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  interrupt_flag() = false;
  return code;
}

JobConfig job_of(const std::string& config, const std::vector<std::string>& set) {
  Config c = config.empty() ? Config::parse("", "(defaults)", set) : Config::load(config, set);
  JobConfig job = read_job_config(c);
  c.reject_unknown();
  return job;
}

// A read-only NumPy view of n Vec3 (x, y, z doubles) owned by `owner`.
py::array vec3_view(const std::vector<Vec3>& v, py::handle owner) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size()), py::ssize_t{3}},
              {static_cast<py::ssize_t>(sizeof(Vec3)), static_cast<py::ssize_t>(sizeof(double))},
              reinterpret_cast<const double*>(v.data()), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

template <class T>
py::array scalar_view(const std::vector<T>& v, py::handle owner) {
  py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(v.size())}, {sizeof(T)}, v.data(),
              owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array_t<double> vec3_copy(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = v[i][k];
  return a;
}

Vec3 to_vec3(const std::vector<double>& v) {
  if (v.size() != 3) throw Error("a vector needs 3 components (x, y, z)");
  for (const double c : v)
    if (!std::isfinite(c))
      throw Error(
          fmt::format("a vector needs finite components, not ({}, {}, {})", v[0], v[1], v[2]));
  return {v[0], v[1], v[2]};
}

// What Python sets on a wall or the engine, checked where it comes in: a NaN
// would otherwise surface steps later as "the simulation blew up".
double finite(double x, const char* what) {
  if (!std::isfinite(x)) throw Error(fmt::format("{} must be finite, not {}", what, x));
  return x;
}

// The curve analysis of `rockdem run` on a record given as columns named as
// series.csv names them: axial_strain, lateral_strain and axial_stress
// (required) and the rest (a column left out: lateral_stress and the crack
// counts 0, volumetric_strain eps1 + 2 eps3, no gauge). The test and the E,
// nu window come from the config and set as for a run; `test` overrides
// test.type. Returns summary.json's "results" (curve_analysis_json).
std::string analyse_columns(
    const std::map<std::string, py::array_t<double, py::array::c_style | py::array::forcecast>>&
        columns,
    const std::string& config, const std::vector<std::string>& set, const std::string& test) {
  static const std::vector<std::string> kRequired = {"axial_strain", "lateral_strain",
                                                     "axial_stress"};
  for (const auto& [name, values] : columns)
    if (std::find(kSeriesColumns.begin(), kSeriesColumns.end(), name) == kSeriesColumns.end())
      throw Error(fmt::format("analyse: no column '{}' in a record (series.csv's are: {})", name,
                              fmt::join(kSeriesColumns, ", ")));
  for (const std::string& k : kRequired)
    if (columns.count(k) == 0)
      throw Error(
          fmt::format("analyse: the record has no '{}' column (it needs axial_strain, "
                      "lateral_strain and axial_stress, as series.csv names them)",
                      k));
  const py::ssize_t n = columns.at("axial_stress").size();
  for (const auto& [name, values] : columns) {
    if (values.ndim() != 1 || values.size() != n)
      throw Error(fmt::format("analyse: column '{}' has {} values where axial_stress has {}", name,
                              values.size(), n));
  }
  auto column = [&](const char* name) -> const double* {
    const auto it = columns.find(name);
    return it == columns.end() ? nullptr : it->second.data();
  };
  auto count = [&](const char* name, py::ssize_t i) -> std::size_t {
    const double* c = column(name);
    if (c == nullptr) return 0;
    if (!(c[i] >= 0.0) || c[i] != std::floor(c[i]))
      throw Error(fmt::format("analyse: {}[{}] = {} is not a count of cracks", name, i, c[i]));
    return static_cast<std::size_t>(c[i]);
  };
  std::vector<Measurement> series(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    Measurement& m = series[static_cast<std::size_t>(i)];
    m.axial_strain = column("axial_strain")[i];
    m.lateral_strain = column("lateral_strain")[i];
    m.axial_stress = column("axial_stress")[i];
    if (const double* c = column("lateral_stress")) m.lateral_stress = c[i];
    const double* ev = column("volumetric_strain");
    m.volumetric_strain = ev != nullptr ? ev[i] : m.axial_strain + 2 * m.lateral_strain;
    if (const double* c = column("gauge_axial_strain")) m.gauge_axial_strain = c[i];
    if (const double* c = column("unbalanced_force_ratio")) m.unbalanced = c[i];
    m.tensile_cracks = count("tensile_cracks", i);
    m.shear_cracks = count("shear_cracks", i);
  }
  JobConfig job = job_of(config, set);
  CurveAnalysisOptions options = job.analysis;
  const std::string kind = test.empty() ? job.job.test : test;
  if (kind != "tension" && kind != "ucs" && kind != "triaxial")
    throw Error(fmt::format("analyse: test '{}' is none of tension, ucs, triaxial", kind));
  options.compression = kind != "tension";
  return curve_analysis_json(analyse_curve(series, options), options);
}

// A specimen's spheres: a packing.
struct PySpecimen {
  Packing packing;
};

// A bonded specimen being stepped, with the lab test (if any) controlling
// its walls.
class PySimulation {
 public:
  PySimulation(const PySpecimen& s, const std::string& config, const std::vector<std::string>& set)
      : job_(job_of(config, set)) {
    take_up_set_threads();
    if (job_.threads > 0) set_thread_count(job_.threads);
    packing_ = s.packing;
    specimen_ = make_specimen(packing_, job_.job.material, job_.job.engine, job_.job.bonding);
    // What `rockdem run` of this config warns of too (a value in another unit, ...).
    for (std::string& w : job_warnings(job_.job)) specimen_.warnings.push_back(std::move(w));
  }

  Simulation& sim() { return *specimen_.sim; }
  std::uint64_t steps_with_fewer_threads() const {
    return fewer_before_ + (threads_ ? threads_->steps_with_fewer() : 0);
  }
  const Specimen& specimen() const { return specimen_; }
  const Material& material() const { return job_.job.material; }

  // The config's test (or `kind`): walls and zones set up, controlled at
  // every step from now on.
  void start_test(const std::string& kind) {
    if (test_) throw Error("a test is already set up on this simulation");
    LabJob j = job_.job;
    if (!kind.empty()) j.test = kind;
    test_ = make_lab_test(j, packing_.shape);
    test_->setup(sim());
  }
  LabTest& test() {
    if (!test_) throw Error("no test set up: call start_test() first");
    return *test_;
  }

  // n steps with the GIL released; between chunks Python may run the
  // callback and Ctrl-C raises KeyboardInterrupt (the model stays intact).
  // The thread count adapts as in `rockdem run` (engine.adapt_threads): one
  // governor across the calls, timed on the stepping alone (a callback's or
  // the script's time between calls is no thread count's). Outside step()
  // the process keeps the count it asked for, which rockdem.run() then uses.
  void step(std::uint64_t n, std::uint64_t every, const std::function<void()>& callback) {
    if (callback && every == 0)
      throw Error("a callback needs every > 0: every how many steps to call it");
    take_up_set_threads();
    const int requested = thread_count();
    if (job_.job.lab.adapt_threads && (!threads_ || threads_->requested() != requested)) {
      fewer_before_ = steps_with_fewer_threads();
      threads_.emplace(requested);  // the count was changed (set_threads): a new governor
    }
    const ThreadCountBack back{requested};  // on leaving, by an exception too
    if (threads_) set_thread_count(threads_->threads());
    const std::uint64_t chunk = every > 0 ? every : 200;
    for (std::uint64_t done = 0; done < n;) {
      const std::uint64_t k = std::min(chunk, n - done);
      {
        py::gil_scoped_release unlocked;
        const auto start = std::chrono::steady_clock::now();
        const auto stepping = [&] {
          return stepping_seconds_ +
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        };
        for (std::uint64_t s = 0; s < k; ++s) {
          sim().step();
          if (threads_) threads_->step_done(stepping());
          if (test_) test_->control(sim());
        }
        stepping_seconds_ = stepping();
      }
      done += k;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (every > 0 && callback) callback();
    }
  }

  void drive(const std::vector<std::uint32_t>& ids, const Vec3& v, bool driven) {
    ParticleStore& p = sim().particles();
    for (const std::uint32_t i : ids) {
      if (i >= p.size())
        throw Error(fmt::format("particle {} does not exist ({} particles)", i, p.size()));
      if (driven) {
        p.flags[i] |= kVelocityDriven;
        p.vel[i] = v;
        p.angvel[i] = {};
      } else {
        p.flags[i] &= static_cast<std::uint8_t>(~kVelocityDriven);
      }
    }
  }

 private:
  JobConfig job_;
  Packing packing_;
  Specimen specimen_;
  std::unique_ptr<LabTest> test_;
  std::optional<AdaptiveThreads> threads_;  // made at the first step()
  std::uint64_t fewer_before_ = 0;          // steps with fewer of the governors before
  double stepping_seconds_ = 0.0;           // its clock: the time spent stepping

  // The process's thread count set back when step() returns.
  struct ThreadCountBack {
    int n;
    ~ThreadCountBack() { set_thread_count(n); }
  };
};

// The getter of a read-only view of one particle array of a simulation:
// n x 3 for vectors, n for scalars; the simulation is kept alive by it.
template <class T>
auto particle_view(std::vector<T> ParticleStore::*array) {
  return [array](py::object self) {
    const std::vector<T>& v = self.cast<PySimulation&>().sim().particles().*array;
    if constexpr (std::is_same_v<T, Vec3>)
      return vec3_view(v, self);
    else
      return scalar_view(v, self);
  };
}

struct PyWall {
  std::shared_ptr<PySimulation> owner;
  std::size_t k;
  Wall& w() const {
    std::vector<Wall>& ws = owner->sim().walls();
    if (k >= ws.size()) throw Error("the wall no longer exists");
    return ws[k];
  }
};

}  // namespace

PYBIND11_MODULE(_rockdem, m) {
  m.doc() = "rockdem: bonded-particle DEM for rock (the engine of the rockdem command line)";
  m.attr("__version__") = ROCKDEM_VERSION;
  m.attr("__build__") = build_identity();  // the version and the digest of the sources
  // Under ulimit -v, as the command line does (app/main.cpp); glibc takes
  // it only while no second thread has allocated, which NumPy's import,
  // before this one, leaves so.
  share_one_heap_under_address_space_limit();
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);

  m.def("cli", &command_line, py::arg("args"),
        "Runs `rockdem ARGS...` in this process (the same code as the command line); returns "
        "its exit code (0 done, 2 error, 3 interrupted with a checkpoint, 4 not converged).");
  m.def("set_threads", &set_threads, py::arg("n"),
        "OpenMP threads for what follows (0: the count the process started with).");
  m.def("threads", &threads);
  m.def("_analyse_curve", &analyse_columns, py::arg("columns"), py::arg("config"), py::arg("set"),
        py::arg("test"), "rockdem.analyse() (python/rockdem/__init__.py) without its checks.");

  py::class_<PySpecimen>(m, "Specimen", "The spheres of a specimen (a packing).")
      .def_static(
          "from_config",
          [](const std::string& config, const std::vector<std::string>& set) {
            JobConfig job = job_of(config, set);
            take_up_set_threads();
            py::gil_scoped_release unlocked;
            return PySpecimen{obtain_packing(job.specimen, {})};
          },
          py::arg("config") = "", py::arg("set") = std::vector<std::string>{},
          "The specimen a run of this config uses: generated (and cached) or read from "
          "specimen.packing.")
      .def_static(
          "read", [](const std::string& path) { return PySpecimen{read_packing(path)}; },
          py::arg("path"), "Reads an `x y z r` packing file.")
      .def(
          "write",
          [](const PySpecimen& s, const std::string& path) { write_packing(path, s.packing); },
          py::arg("path"))
      .def("__len__", [](const PySpecimen& s) { return s.packing.size(); })
      .def_property_readonly("positions",
                             [](const PySpecimen& s) { return vec3_copy(s.packing.pos); })
      .def_property_readonly("radii",
                             [](const PySpecimen& s) {
                               return py::array_t<double>(
                                   static_cast<py::ssize_t>(s.packing.radius.size()),
                                   s.packing.radius.data());
                             })
      .def_property_readonly("shape",
                             [](const PySpecimen& s) { return s.packing.shape.describe(); });

  py::class_<PyWall>(m, "Wall", "A rigid plane wall (platen) of a simulation.")
      .def_property_readonly("axis", [](const PyWall& w) { return w.w().axis; })
      .def_property_readonly("side", [](const PyWall& w) { return w.w().side; })
      .def_property(
          "position", [](const PyWall& w) { return w.w().position; },
          [](const PyWall& w, double x) {
            w.w().position = finite(x, "a wall's position");
            w.owner->sim().invalidate_neighbors();
          })
      .def_property(
          "velocity", [](const PyWall& w) { return w.w().velocity; },
          [](const PyWall& w, double v) { w.w().velocity = finite(v, "a wall's velocity"); },
          "along +axis [m/s]")
      .def_property(
          "friction", [](const PyWall& w) { return w.w().friction; },
          [](const PyWall& w, double mu) {
            if (!(finite(mu, "a wall's friction") >= 0.0))
              throw Error(fmt::format("a wall's friction must be 0 or more, not {}", mu));
            w.w().friction = mu;
          },
          "Coulomb friction coefficient of the particles on the wall")
      .def_property_readonly(
          "normal_force", [](const PyWall& w) { return w.w().normal_force; },
          "push of the particles on the wall [N]")
      .def_property_readonly("touching", [](const PyWall& w) { return w.w().touching; });

  py::class_<PySimulation, std::shared_ptr<PySimulation>>(m, "Simulation",
                                                          "A bonded specimen being stepped.")
      .def(py::init<const PySpecimen&, const std::string&, const std::vector<std::string>&>(),
           py::arg("specimen"), py::arg("config") = "", py::arg("set") = std::vector<std::string>{},
           "Bonds the specimen with the material, engine and bonding of the config (a TOML "
           "file, plus `section.key=value` overrides as --set).")
      .def("step", &PySimulation::step, py::arg("n") = 1, py::arg("every") = 0,
           py::arg("callback") = std::function<void()>{},
           "n time steps (the lab test's control after each); callback() every `every` steps.")
      .def("start_test", &PySimulation::start_test, py::arg("test") = "",
           "Sets up the config's lab test (or 'tension', 'ucs', 'triaxial'): its walls and "
           "zones, controlled at every step from now on.")
      .def_property_readonly("axial_strain",
                             [](PySimulation& s) { return s.test().axial_strain(s.sim()); })
      .def_property_readonly("axial_stress",
                             [](PySimulation& s) { return s.test().axial_stress(s.sim()); })
      .def_property_readonly("lateral_stress",
                             [](PySimulation& s) { return s.test().lateral_stress(s.sim()); })
      .def_property_readonly("lateral_strain",
                             [](PySimulation& s) {
                               double lateral = 0.0, volumetric = 0.0, gauge = 0.0;
                               s.test().strains(s.sim(), lateral, volumetric, gauge);
                               return lateral;
                             })
      .def_property_readonly("strain_rate", [](PySimulation& s) { return s.test().strain_rate(); })
      .def_property_readonly("walls",
                             [](const std::shared_ptr<PySimulation>& s) {
                               std::vector<PyWall> ws;
                               for (std::size_t k = 0; k < s->sim().walls().size(); ++k)
                                 ws.push_back({s, k});
                               return ws;
                             })
      .def(
          "fix",
          [](PySimulation& s, const std::vector<std::uint32_t>& ids) { s.drive(ids, {}, true); },
          py::arg("particles"), "Holds these particles still (velocity prescribed to zero).")
      .def(
          "set_velocity",
          [](PySimulation& s, const std::vector<std::uint32_t>& ids, const std::vector<double>& v) {
            s.drive(ids, to_vec3(v), true);
          },
          py::arg("particles"), py::arg("velocity"),
          "Prescribes the velocity (x, y, z) [m/s] of these particles.")
      .def(
          "release",
          [](PySimulation& s, const std::vector<std::uint32_t>& ids) { s.drive(ids, {}, false); },
          py::arg("particles"), "Lets these particles move under their forces again.")
      .def_property_readonly("positions", particle_view(&ParticleStore::pos))
      .def_property_readonly("velocities", particle_view(&ParticleStore::vel))
      .def_property_readonly("angular_velocities", particle_view(&ParticleStore::angvel))
      .def_property_readonly("forces", particle_view(&ParticleStore::force))
      .def_property_readonly("torques", particle_view(&ParticleStore::torque))
      .def_property_readonly("radii", particle_view(&ParticleStore::radius))
      .def(
          "bonds",
          [](PySimulation& s) {
            // A copy: the interaction arrays are rearranged at every rebuild.
            const InteractionStore& in = s.sim().interactions();
            std::vector<std::uint32_t> i, j;
            std::vector<std::uint8_t> kind;
            for (std::size_t k = 0; k < in.i.size(); ++k)
              if (in.kind[k] != InteractionKind::kNone) {
                i.push_back(in.i[k]);
                j.push_back(in.j[k]);
                kind.push_back(static_cast<std::uint8_t>(in.kind[k]));
              }
            py::dict d;
            d["i"] = py::array_t<std::uint32_t>(static_cast<py::ssize_t>(i.size()), i.data());
            d["j"] = py::array_t<std::uint32_t>(static_cast<py::ssize_t>(j.size()), j.data());
            d["kind"] =
                py::array_t<std::uint8_t>(static_cast<py::ssize_t>(kind.size()), kind.data());
            return d;
          },
          "The interactions now (a copy): endpoints i, j and kind (1 bond, 2 frictional "
          "contact).")
      .def(
          "cracks",
          [](PySimulation& s) {
            const std::vector<CrackEvent>& c = s.sim().cracks();
            const auto n = static_cast<py::ssize_t>(c.size());
            py::array_t<std::uint64_t> step(n);
            py::array_t<std::uint32_t> a(n), b(n);
            py::array_t<std::uint8_t> type(n);
            py::array_t<double> radius(n);
            std::vector<Vec3> pos(c.size()), normal(c.size());
            for (std::size_t k = 0; k < c.size(); ++k) {
              step.mutable_at(k) = c[k].step;
              a.mutable_at(k) = c[k].a;
              b.mutable_at(k) = c[k].b;
              type.mutable_at(k) = static_cast<std::uint8_t>(c[k].type);
              radius.mutable_at(k) = c[k].radius;
              pos[k] = c[k].position;
              normal[k] = c[k].normal;
            }
            py::dict d;
            d["step"] = step;
            d["a"] = a;
            d["b"] = b;
            d["type"] = type;
            d["position"] = vec3_copy(pos);
            d["normal"] = vec3_copy(normal);
            d["radius"] = radius;
            return d;
          },
          "Every bond broken so far, in order (a copy): step, particles a, b, type (0 tensile, "
          "1 shear), position, normal, radius.")
      .def_property_readonly("time_step", [](PySimulation& s) { return s.sim().time_step(); })
      .def_property_readonly("step_count", [](PySimulation& s) { return s.sim().step_count(); })
      .def_property_readonly("steps_with_fewer_threads", &PySimulation::steps_with_fewer_threads,
                             "Steps taken with fewer threads than asked for, because they were "
                             "faster then (engine.adapt_threads; summary.json's "
                             "run.steps_with_fewer_threads)")
      .def_property_readonly("time", [](PySimulation& s) { return s.sim().time(); })
      .def_property_readonly("bond_count", [](PySimulation& s) { return s.specimen().bonds; })
      .def_property_readonly("gamma", [](PySimulation& s) { return s.specimen().gamma; })
      .def_property_readonly("coordination",
                             [](PySimulation& s) { return s.specimen().coordination; })
      .def_property_readonly(
          "interior_coordination",
          [](PySimulation& s) { return s.specimen().interior_coordination; },
          "N of the particles deeper than 2 (Rmax + Rmin) below the surface (0: none)")
      .def_property_readonly("warnings", [](PySimulation& s) { return s.specimen().warnings; })
      .def(
          "affine_elasticity",
          [](PySimulation& s) -> py::object {
            const auto e = interior_affine_elasticity(s.specimen(), s.material());
            if (!e) return py::none();
            py::dict d;
            d["young_modulus"] = e->young_modulus;
            d["poisson_ratio"] = e->poisson_ratio;
            d["beta"] = e->beta;
            d["bonds"] = e->bonds;
            return d;
          },
          "E and nu of the interior's intact bonds under a uniform strain, at the current "
          "positions (docs/elasticity.md): a dict of young_modulus, poisson_ratio, beta, bonds, "
          "or None when fewer than 100 bonds lie deeper than 2 (Rmax + Rmin)")
      .def_property_readonly("tensile_cracks",
                             [](PySimulation& s) { return s.sim().tensile_cracks(); })
      .def_property_readonly("shear_cracks", [](PySimulation& s) { return s.sim().shear_cracks(); })
      .def_property_readonly("kinetic_energy",
                             [](PySimulation& s) { return kinetic_energy(s.sim().particles()); })
      .def("__len__", [](PySimulation& s) { return s.sim().particles().size(); });
}
