// core_status.hpp — how every core (NavCore, MapCore, PlanCore, SimCore and the
// MissionSequencer) reports bad configuration, bad input and its outputs.
//
// One convention, so that a shell, covmission and covreplay handle all cores
// alike (docs/design.md, "How a core reports"):
//
// 1. Configuration. A core's constructor (or static create()) validates its
//    whole config and throws ConfigError naming the key, the value with its
//    unit and what is allowed. Nothing else in a core throws: after
//    construction a core cannot fail, only refuse input.
// 2. Input. Every input call (on_*() / add_*()) returns an Input verdict. A
//    refused input leaves the core's state unchanged, is counted in the core's
//    counters, and its reason is a static string naming the check that failed
//    ("utime went backwards", "non-finite velocity"). The shell logs it with the
//    channel and the message's utime; a core never prints.
// 3. Output. Streamed outputs (NAV, COVERAGE_*, sensor messages) go to the sink
//    the caller passes into the input call, synchronously, before the call
//    returns. A query (PlanCore::decide, MissionSequencer::next) returns its
//    result by value. A core keeps no queue of outputs and no last-error string.
#pragma once

#include <stdexcept>
#include <string>

namespace cov {

/** A configuration value a core cannot run with (thrown only at construction). */
class ConfigError : public std::invalid_argument {
  public:
    using std::invalid_argument::invalid_argument;
};

/** The verdict on one input message. */
struct Input {
    bool accepted = true;
    const char *reason = ""; ///< static string, empty when accepted

    static Input ok() { return {}; }
    static Input refused(const char *why) { return {false, why}; }
    explicit operator bool() const { return accepted; }
};

} // namespace cov
