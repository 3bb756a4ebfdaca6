// lcm_handles.hpp - std::unique_ptr owners for LCM's C event-log handles, the
// counterpart of libcov/handles.hpp (libcov itself has no LCM). C++ code holds
// every lcm_eventlog_t and lcm_eventlog_event_t in one of these; no translation
// unit defines its own deleter. Header only: link lcm::lcm.
#ifndef COV_COMMON_LCM_HANDLES_HPP
#define COV_COMMON_LCM_HANDLES_HPP

#include <memory>

#include <lcm/eventlog.h>

namespace cov {

struct EventLogDeleter {
    void operator()(lcm_eventlog_t *l) const {
        if (l)
            lcm_eventlog_destroy(l);
    }
};
struct EventDeleter {
    void operator()(lcm_eventlog_event_t *e) const {
        if (e)
            lcm_eventlog_free_event(e);
    }
};

/// An open event log (lcm_eventlog_create); closed on destruction.
using EventLogPtr = std::unique_ptr<lcm_eventlog_t, EventLogDeleter>;
/// One event read from a log (lcm_eventlog_read_next_event).
using EventPtr = std::unique_ptr<lcm_eventlog_event_t, EventDeleter>;

} // namespace cov

#endif // COV_COMMON_LCM_HANDLES_HPP
