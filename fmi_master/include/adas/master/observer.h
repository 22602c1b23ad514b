#pragma once
/// Observers watch an execution: called after initialisation, after every base step, and at the end.
#include <string>

namespace adas::master {

class execution;

/// Something that watches a run (CSV recorder, summary, progress bar, pacer).
class observer {
public:
    virtual ~observer() = default;
    /// After initialisation, at the start time.
    virtual void started(const execution&) {}
    /// After each base step, at the new time.
    virtual void stepped(const execution&) {}
    /// When the run reached its stop time, before the FMUs are terminated: write out what is held. May throw;
    /// the run then fails with that error.
    virtual void ending(const execution&) {}
    /// At the end; `error` is empty for a run that reached its stop time. May throw (a file it cannot write):
    /// run_to_end still calls finished() of every other observer, then throws the first such exception, whose
    /// message should carry `error` too.
    virtual void finished(const execution&, const std::string& error) { (void)error; }
};

} // namespace adas::master
