// lcmlog.hpp - the event-log reader and writer moved to daemons/common (the
// daemons read the mission log to recover after a restart); this header keeps
// the tools' includes working.
#ifndef COV_COVREPLAY_LCMLOG_FWD_HPP
#define COV_COVREPLAY_LCMLOG_FWD_HPP
#include "cov/common/lcmlog.hpp"
#endif
