#pragma once
/// Runs an execution from initialisation to its stop time, notifying observers, terminating cleanly on error.
#include <atomic>
#include <span>
#include <string>

#include "adas/master/execution.h"
#include "adas/master/observer.h"

namespace adas::master {

/// Initialises, steps until the stop time (or until `*cancel` becomes true), terminates.
/// On an error, observers' finished() gets its message, every instance is terminated, and the error is rethrown.
/// An observer's finished() that throws (after every observer has had its call) wins over the run's own error.
void run_to_end(execution& ex, std::span<observer* const> observers, const std::atomic<bool>* cancel = nullptr);

} // namespace adas::master
