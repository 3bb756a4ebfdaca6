#include "import_fixture.hpp"

#include <algorithm>

#include "cov/common/lcmlog.hpp"
#include "cov/wire/lcm_convert.hpp"

namespace cov::test_import {

namespace {
template <typename Msg, typename Sample>
bool decode_into(const replay::LogEvent &ev, std::vector<Sample> *v, int64_t *utime) {
    Msg m;
    if (!decode_lcm(ev.data, ev.size, &m))
        return false;
    v->push_back(from_lcm(m));
    *utime = v->back().utime;
    return true;
}
} // namespace

bool read_import_log(const std::string &path, import::Samples *out,
                     std::vector<LoggedEvent> *events, std::string *err) {
    replay::LogReader r;
    if (!r.open(path, err))
        return false;
    replay::LogEvent ev;
    while (r.next(&ev)) {
        int64_t utime = 0;
        bool ok = false;
        if (ev.channel == "DVL")
            ok = decode_into<dvl_t>(ev, &out->dvl, &utime);
        else if (ev.channel == "HEADING")
            ok = decode_into<heading_t>(ev, &out->heading, &utime);
        else if (ev.channel == "DEPTH")
            ok = decode_into<depth_t>(ev, &out->depth, &utime);
        else if (ev.channel == "GPS")
            ok = decode_into<gps_t>(ev, &out->gps, &utime);
        if (!ok) {
            *err = path + ": event " + std::to_string(ev.eventnum) + " on '" +
                   std::string(ev.channel) + "' does not decode";
            return false;
        }
        if (events != nullptr)
            events->push_back(LoggedEvent{std::string(ev.channel), ev.timestamp, utime});
    }
    if (r.problem_count() > 0) {
        *err = path + ": " + r.problems().front().what;
        return false;
    }
    return true;
}

std::vector<nav::NavEstimate> run_nav(const import::Samples &s, const GeoOrigin &origin) {
    struct Sink : nav::NavSink {
        std::vector<nav::NavEstimate> out;
        void on_nav(const nav::NavEstimate &e) override { out.push_back(e); }
    } sink;
    nav::NavCore core(nav::NavParams{}, origin);
    size_t ih = 0, id = 0, ig = 0;
    for (;;) {
        const int64_t th = ih < s.heading.size() ? s.heading[ih].utime : INT64_MAX;
        const int64_t td = id < s.dvl.size() ? s.dvl[id].utime : INT64_MAX;
        const int64_t tg = ig < s.gps.size() ? s.gps[ig].utime : INT64_MAX;
        if (th == INT64_MAX && td == INT64_MAX && tg == INT64_MAX)
            break;
        if (th <= td && th <= tg)
            core.add_heading(s.heading[ih++]);
        else if (td <= tg)
            core.add_dvl(s.dvl[id++], &sink);
        else
            core.add_gps(s.gps[ig++], &sink);
    }
    return sink.out;
}

} // namespace cov::test_import
