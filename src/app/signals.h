// SIGINT / SIGTERM during a run: the handler only records the signal; the run loop finishes the
// current sample, writes its summary with status "interrupted" and the app exits 128 + signal.
#pragma once

namespace hummingbird {

void install_interrupt_handlers();
int interrupt_signal();  // 0, or the signal received since install_interrupt_handlers().

}  // namespace hummingbird
