// Process-wide shutdown flag driven by SIGINT / SIGTERM.
#pragma once

#include <chrono>

namespace pronk::services {

/// Installs SIGINT/SIGTERM handlers (idempotent). A second signal while shutting down
/// terminates the process immediately (exit code 130).
void installSignalHandlers();
/// True after a signal or requestShutdown().
bool shutdownRequested();
/// Sets the flag and wakes every waiter.
void requestShutdown();
/// Blocks until shutdown is requested.
void waitForShutdown();
/// Blocks until shutdown is requested or the timeout elapses; returns shutdownRequested().
bool waitForShutdown(std::chrono::nanoseconds timeout);

}  // namespace pronk::services
