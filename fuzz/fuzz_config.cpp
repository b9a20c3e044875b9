// libFuzzer target: the TOML config parser and its checks must turn any
// text into a job or an Error, never crash.
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "io/job_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    rockdem::Config c = rockdem::Config::parse(text, "fuzz.toml");
    const rockdem::JobConfig j = rockdem::read_job_config(c);
    c.reject_unknown();
    // What was accepted is in range.
    if (!(j.job.material.young_eq > 0.0) || !(j.job.engine.damping >= 0.0)) __builtin_trap();
    (void)c.resolved_json();
  } catch (const rockdem::Error&) {
  }
  return 0;
}
