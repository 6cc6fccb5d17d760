#pragma once
// SIGINT, SIGTERM and SIGHUP for the command line: the work stops, the temporaries and the
// gnuplot processes are removed, the files already finished stay, and the exit status is
// 128 + the signal's number (130, 143, 129), as a shell reports a command a signal ended.

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <thread>

#include "airsusp/io/atomic_file.hpp"

namespace airsusp::cli {

/// Blocks the signals in this thread (and so in every thread started after) and starts a
/// thread that waits for them. Call it first in main(), before any thread exists.
inline void start_interrupt_handling() {
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, s);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([signals] {
    int signal = 0;
    if (sigwait(&signals, &signal) != 0) return;
    const std::size_t removed = io::remove_temporaries_for_exit();
    std::fprintf(stderr,
                 "\nairsusp: interrupted by SIG%s; stopped, %zu temporary file%s removed; the "
                 "files finished before are kept\n",
                 sigabbrev_np(signal) != nullptr ? sigabbrev_np(signal) : "?", removed,
                 removed == 1 ? "" : "s");
    std::fflush(stderr);
    ::_exit(128 + signal);
  }).detach();
}

}  // namespace airsusp::cli
