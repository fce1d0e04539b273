// SIGINT and SIGTERM (Ctrl-C, `systemctl stop`) as a clean stop of a TrackSession: the handler
// requests the stop (the loop ends on a frame boundary and close() flushes the sink) and ends
// the sources' waits (platform/capture/wait_interrupt.h), whichever thread the signal reached.
// Installed with sigaction, without SA_RESTART (a blocking call on the signalled thread returns
// EINTR) and with SA_RESETHAND: a second signal ends the process the default way, should the
// stop itself hang.
//
//   TrackSession session;  ...open...
//   StopSignals signals(&session);
//   while (s && !session.done()) s = session.step();
//   if (signals.received()) ...  // a requested stop: exit 0
#pragma once

#include "xfeat/pipeline.h"

namespace xfeat {

class StopSignals {
 public:
  // Installs the handlers for `session`; one StopSignals at a time.
  explicit StopSignals(TrackSession* session);
  // Restores the handlers that were there before.
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The signal that requested the stop (SIGINT or SIGTERM), or 0.
  int received() const;
};

}  // namespace xfeat
