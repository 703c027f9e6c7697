// libFuzzer target over the scene loader and validator: any bytes in, either a Scene or an
// InputError out; never a crash, a hang, a leak or undefined behaviour. Seeded with scenes/*.yaml and
// tests/fuzz/regressions/*. An accepted scene must also keep the loader's promises: a sample count
// within kMaxSamples, and a vehicle whose W, W^-1, sigma_max^2 and hover input are finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/linearize.h"
#include "core/mixer.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hummingbird::Scene s = hummingbird::parse_scene(text, "fuzz.yaml");
    const long n = s.simulation.samples();
    if (n < 2 || n > hummingbird::kMaxSamples) std::abort();
    const hummingbird::Mixer mixer(s.vehicle);  // Throws (a finding) if the loader let a bad W through.
    const hummingbird::HoverPoint h = hummingbird::hover_point(s.vehicle, mixer);
    if (!mixer.W_inv().allFinite() || !std::isfinite(mixer.s_max()) || !h.bounded.s_desired.allFinite())
      std::abort();
  } catch (const hummingbird::InputError&) {
    // Refused with a message: what bad input should get.
  }
  return 0;
}
