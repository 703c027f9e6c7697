// Ctrl-C as a MEX file sees it. Octave's SIGINT handler only records the signal (octave_signal_caught,
// octave_interrupt_state); the interpreter acts on it once control is back in Octave code. A flight
// polls interrupt_pending() between samples and stops; leaving the record as it is, Octave then
// interrupts the caller when the MEX function returns, as Ctrl-C anywhere else does. MATLAB's
// equivalent is utIsInterruptPending() (built without HB_OCTAVE).
#pragma once

namespace hummingbird::octave {

bool interrupt_pending();

}  // namespace hummingbird::octave
