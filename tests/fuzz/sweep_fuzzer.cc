// libFuzzer target over the sweep file reader: any bytes in, either a Sweep or an InputError out;
// never a crash, a hang, a leak or undefined behaviour. The file is read as if it were
// sweeps/fuzz.yaml in the source tree, so `scene: ../scenes/hover.yaml` reaches a real base scene.
// An accepted sweep must keep the reader's promise: a flight count within its cap, and every
// flight's scenes (the first and the last) built without an error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sweep/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hummingbird::Sweep s = hummingbird::parse_sweep(text, HB_SOURCE_DIR "/sweeps/fuzz.yaml");
    const long n = s.flights();
    if (n < 1 || n > hummingbird::kMaxSweepFlights) std::abort();
    hummingbird::make_flight(s, 0);
    hummingbird::make_flight(s, n - 1);
  } catch (const hummingbird::InputError&) {
    // Refused with a message: what bad input should get.
  }
  return 0;
}
