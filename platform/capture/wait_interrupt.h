// A process-wide request to stop waiting for frames: SIGINT/SIGTERM handlers raise it
// (pipeline/stop_signals.h), and the sources' waits end on it at once, whichever thread the
// signal was delivered to. A raw pipe's poll() watches wait_interrupt_fd() beside its input; the
// capture thread's consumer wait checks waits_interrupted(). An interrupted wait ends like the
// end of the input (end_of_stream), so a requested stop is a clean end, not an error.
#pragma once

namespace xfeat::capture {

// Async-signal-safe: sets the flag and makes wait_interrupt_fd() readable. Stays raised.
void interrupt_waits();
bool waits_interrupted();
// Readable once interrupt_waits() was called; created on first use (call it before installing a
// handler that may interrupt, so the handler never has to create it).
int wait_interrupt_fd();
// Back to not interrupted (tests, and a program that runs several sessions).
void reset_wait_interrupt();

}  // namespace xfeat::capture
