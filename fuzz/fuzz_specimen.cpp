// libFuzzer target: past the reader, into the specimen. Any packing file the
// reader accepts must bond (by gamma_int, and by a coordination number) and
// start a test, or be refused with an Error: never crash, hang, exhaust
// memory or produce a non-finite position.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "io/packing_file.hpp"
#include "lab/lab_job.hpp"

namespace {

void run_a_few_steps(const rockdem::Packing& packing, const char* test,
                     const rockdem::BondingChoice& bonding) {
  rockdem::LabJob job;
  job.test = test;
  job.bonding = bonding;
  job.lab.max_steps = 40;
  rockdem::run_lab_job(packing, job, {}, {}, {}, [](rockdem::LabRun& run) {
    const rockdem::ParticleStore& p = run.sim().particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!std::isfinite(p.pos[i].x) || !std::isfinite(p.pos[i].y) || !std::isfinite(p.pos[i].z))
        __builtin_trap();
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/rockdem_fuzz_specimen_" + std::to_string(getpid()) + ".txt";
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  rockdem::Packing packing;
  try {
    packing = rockdem::read_packing(path);
  } catch (const rockdem::Error&) {
    return 0;  // the reader's own target covers what it refuses
  }
  for (const char* test : {"tension", "ucs"}) {
    try {
      rockdem::BondingChoice by_range;
      by_range.gamma = 1.3;
      run_a_few_steps(packing, test, by_range);
    } catch (const rockdem::Error&) {
    }
  }
  try {
    rockdem::BondingChoice by_coordination;
    by_coordination.coordination = 8.0;
    run_a_few_steps(packing, "ucs", by_coordination);
  } catch (const rockdem::Error&) {
  }
  return 0;
}
