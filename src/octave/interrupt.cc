// interrupt_pending(): Octave's record of a SIGINT, or MATLAB's utIsInterruptPending (libut).
#include "interrupt.h"

#if defined(HB_OCTAVE)
#include <octave/quit.h>
#else
extern "C" bool utIsInterruptPending();
#endif

namespace hummingbird::octave {

bool interrupt_pending() {
#if defined(HB_OCTAVE)
  return octave_signal_caught != 0 || octave_interrupt_state > 0;
#else
  return utIsInterruptPending();
#endif
}

}  // namespace hummingbird::octave
