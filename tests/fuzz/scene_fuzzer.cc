// libFuzzer target over the scene loader and validator: any bytes in, either a Scene or an
// InputError out; never a crash, a hang, a leak or undefined behaviour. Seeded with scenes/*.yaml.
#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hummingbird::Scene s = hummingbird::parse_scene(text, "fuzz.yaml");
    (void)s;
  } catch (const hummingbird::InputError&) {
    // Refused with a message: what bad input should get.
  }
  return 0;
}
