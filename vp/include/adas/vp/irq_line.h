#pragma once
/// Interrupt wires inside one vECU. They are plain C++ calls, not sc_signals: a vECU's models run on its own
/// host thread and must not touch the SystemC kernel (docs/vp.md, "Parallel execution").
#include <functional>
#include <string>

#include "adas/core/error.h"

namespace adas::vp {

/// The receiving end of an interrupt wire: a callback taking the new level.
class irq_input {
public:
    explicit irq_input(std::function<void(bool)> on_level = {}) : on_level_(std::move(on_level)) {}
    /// Sets what happens when the level changes (used when the owner builds its inputs in a loop).
    void set_handler(std::function<void(bool)> on_level) { on_level_ = std::move(on_level); }
    /// The driven level (false when nothing is connected).
    bool level() const { return level_; }
    /// Called by the connected irq_line.
    void drive(bool level)
    {
        if (level == level_) return;
        level_ = level;
        if (on_level_) on_level_(level);
    }

private:
    std::function<void(bool)> on_level_;
    bool level_ = false;
};

/// An interrupt output (a peripheral's IRQ line), bound to at most one input.
class irq_line {
public:
    /// Connects this output to `in`; the input takes the current level at once.
    void bind(irq_input& in)
    {
        if (target_) throw error("irq_line bound twice");
        target_ = &in;
        target_->drive(level_);
    }
    /// Drives the level; the input hears only changes.
    void set(bool level)
    {
        level_ = level;
        if (target_) target_->drive(level);
    }
    /// The driven level.
    bool level() const { return level_; }
    /// True once bound to an input.
    bool bound() const { return target_ != nullptr; }

private:
    irq_input* target_ = nullptr;
    bool level_ = false;
};

} // namespace adas::vp
