// libFuzzer target: the x y z r packing reader must turn any file into a
// packing or an Error, never crash, hang or read out of bounds.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "io/packing_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/rockdem_fuzz_packing_" + std::to_string(getpid()) + ".txt";
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const rockdem::Packing p = rockdem::read_packing(path);
    // What was accepted is sane.
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!(p.radius[i] > 0.0)) __builtin_trap();
    if (p.size() == 0) __builtin_trap();
  } catch (const rockdem::Error&) {
  }
  return 0;
}
