#include "pipeline/stop_signals.h"

#include <signal.h>

#include <atomic>

#include "platform/capture/wait_interrupt.h"

namespace xfeat {
namespace {

constexpr int kStopSignals[] = {SIGINT, SIGTERM};

std::atomic<TrackSession*> stopping_session{nullptr};
volatile sig_atomic_t received_signal = 0;
struct sigaction previous[2];

// Only async-signal-safe work: atomic stores and the interrupt's write().
void on_stop_signal(int signal) {
  received_signal = signal;
  if (TrackSession* session = stopping_session.load()) session->request_stop();
  capture::interrupt_waits();
}

}  // namespace

StopSignals::StopSignals(TrackSession* session) {
  capture::reset_wait_interrupt();  // a fresh start; creates the eventfd here, never in the handler
  received_signal = 0;
  stopping_session.store(session);
  struct sigaction action = {};
  action.sa_handler = &on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // and no SA_RESTART
  for (int i = 0; i < 2; ++i) sigaction(kStopSignals[i], &action, &previous[i]);
}

StopSignals::~StopSignals() {
  for (int i = 0; i < 2; ++i) sigaction(kStopSignals[i], &previous[i], nullptr);
  stopping_session.store(nullptr);
}

int StopSignals::received() const { return received_signal; }

}  // namespace xfeat
