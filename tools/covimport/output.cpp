#include "output.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cov/common/lcmlog.hpp"
#include "cov/wire/lcm_convert.hpp"

namespace cov::import {

namespace {

template <typename V> void drop_implausible(V *v, int64_t *dropped) {
    const auto bad = [](const auto &s) { return !utime_plausible(s.utime); };
    *dropped += std::count_if(v->begin(), v->end(), bad);
    v->erase(std::remove_if(v->begin(), v->end(), bad), v->end());
}

struct Item {
    int64_t utime;
    int rank; // 0 heading, 1 depth, 2 dvl, 3 gps
    size_t source, index;
};

template <typename Msg>
bool encode_write(replay::LogWriter &w, const char *ch, int64_t t, const Msg &m,
                  std::vector<uint8_t> *buf) {
    const int n = m.getEncodedSize();
    buf->resize(static_cast<size_t>(n));
    if (m.encode(buf->data(), 0, n) != n)
        return false;
    return w.write(ch, t, buf->data(), static_cast<uint32_t>(n));
}

std::string json_str(const std::string &s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(c));
            o += b;
        } else {
            o += c;
        }
    }
    return o + "\"";
}

std::string json_counts(const std::map<std::string, int64_t> &m) {
    std::string o = "{";
    for (const auto &kv : m)
        o += (o.size() > 1 ? ", " : "") + json_str(kv.first) + ": " + std::to_string(kv.second);
    return o + "}";
}

std::map<std::string, int64_t> sample_counts(const Samples &s) {
    return {{kChannelDvl, int64_t(s.dvl.size())},
            {kChannelHeading, int64_t(s.heading.size())},
            {kChannelDepth, int64_t(s.depth.size())},
            {kChannelGps, int64_t(s.gps.size())}};
}

int64_t written(const Samples &s) {
    return int64_t(s.dvl.size() + s.heading.size() + s.depth.size() + s.gps.size());
}

std::string fmt_offset(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6f", s);
    return b;
}

} // namespace

void apply_clock_offsets(std::vector<Source> *sources) {
    for (Source &src : *sources) {
        Samples &s = src.result.samples;
        shift_times(&s, std::llround(src.clock_offset_s * 1e6));
        int64_t dropped = 0;
        drop_implausible(&s.dvl, &dropped);
        drop_implausible(&s.heading, &dropped);
        drop_implausible(&s.depth, &dropped);
        drop_implausible(&s.gps, &dropped);
        if (dropped > 0)
            src.result.issues.push_back(Issue{"time_range", Where::kNone, 0,
                                              std::to_string(dropped) +
                                                  " samples outside 1970..2^62 us after a clock "
                                                  "offset of " +
                                                  fmt_offset(src.clock_offset_s) + " s"});
    }
}

int64_t total_skipped(const std::vector<Source> &sources) {
    int64_t n = 0;
    for (const Source &s : sources)
        n += int64_t(s.result.issues.size());
    return n;
}

bool write_merged_log(const std::vector<Source> &sources, const std::string &path, LogStats *stats,
                      std::string *err) {
    std::vector<Item> items;
    for (size_t k = 0; k < sources.size(); ++k) {
        const Samples &s = sources[k].result.samples;
        for (size_t i = 0; i < s.heading.size(); ++i)
            items.push_back(Item{s.heading[i].utime, 0, k, i});
        for (size_t i = 0; i < s.depth.size(); ++i)
            items.push_back(Item{s.depth[i].utime, 1, k, i});
        for (size_t i = 0; i < s.dvl.size(); ++i)
            items.push_back(Item{s.dvl[i].utime, 2, k, i});
        for (size_t i = 0; i < s.gps.size(); ++i)
            items.push_back(Item{s.gps[i].utime, 3, k, i});
    }
    std::sort(items.begin(), items.end(), [](const Item &a, const Item &b) {
        if (a.utime != b.utime)
            return a.utime < b.utime;
        if (a.rank != b.rank)
            return a.rank < b.rank;
        if (a.source != b.source)
            return a.source < b.source;
        return a.index < b.index;
    });
    replay::LogWriter w;
    if (!w.open(path, err))
        return false;
    std::vector<uint8_t> buf;
    *stats = LogStats{};
    bool ok = true;
    for (const Item &it : items) {
        const Samples &s = sources[it.source].result.samples;
        const char *ch = nullptr;
        switch (it.rank) {
        case 0:
            ch = kChannelHeading;
            ok = encode_write(w, ch, it.utime, to_lcm(s.heading[it.index]), &buf);
            break;
        case 1:
            ch = kChannelDepth;
            ok = encode_write(w, ch, it.utime, to_lcm(s.depth[it.index]), &buf);
            break;
        case 2:
            ch = kChannelDvl;
            ok = encode_write(w, ch, it.utime, to_lcm(s.dvl[it.index]), &buf);
            break;
        default:
            ch = kChannelGps;
            ok = encode_write(w, ch, it.utime, to_lcm(s.gps[it.index]), &buf);
            break;
        }
        if (!ok)
            break;
        ++stats->per_channel[ch];
        if (stats->events == 0)
            stats->first_utime = it.utime;
        stats->last_utime = it.utime;
        ++stats->events;
    }
    std::string cerr;
    if (!w.close(&cerr) || !ok) {
        *err = cerr.empty() ? path + ": write failed" : cerr;
        return false;
    }
    return true;
}

std::string summary_text(const std::vector<Source> &sources, const LogStats &st,
                         const std::string &out_path) {
    std::ostringstream o;
    for (const Source &s : sources) {
        const SourceResult &r = s.result;
        o << "covimport: " << s.kind << " " << s.path << " (clock offset "
          << fmt_offset(s.clock_offset_s) << " s): " << r.records_read << " records read, "
          << written(r.samples) << " samples written, " << r.issues.size() << " skipped";
        for (const auto &kv : count_reasons(r.issues))
            o << " [" << kv.first << " " << kv.second << "]";
        for (const auto &kv : r.notes)
            o << " (" << kv.first << " " << kv.second << ")";
        o << "\n";
    }
    char span[128];
    std::snprintf(span, sizeof span, "%" PRId64 " .. %" PRId64 " us (%.3f s)", st.first_utime,
                  st.last_utime, dt_s(st.first_utime, st.last_utime));
    o << "covimport: wrote " << st.events << " events to " << out_path << ", time " << span;
    for (const auto &kv : st.per_channel)
        o << ", " << kv.first << " " << kv.second;
    o << "\ncovimport: " << total_skipped(sources) << " records skipped\n";
    return o.str();
}

std::string summary_json(const std::vector<Source> &sources, const LogStats &st,
                         const std::string &out_path) {
    std::ostringstream o;
    o << "{\n  \"output\": " << json_str(out_path) << ",\n  \"events_written\": " << st.events
      << ",\n  \"first_utime\": " << st.first_utime << ",\n  \"last_utime\": " << st.last_utime
      << ",\n  \"channels\": " << json_counts(st.per_channel)
      << ",\n  \"records_skipped\": " << total_skipped(sources) << ",\n  \"sources\": [";
    for (size_t k = 0; k < sources.size(); ++k) {
        const Source &s = sources[k];
        const SourceResult &r = s.result;
        o << (k ? "," : "") << "\n    {\"kind\": " << json_str(s.kind)
          << ", \"path\": " << json_str(s.path)
          << ", \"clock_offset_s\": " << fmt_offset(s.clock_offset_s)
          << ", \"records_read\": " << r.records_read
          << ", \"samples_written\": " << written(r.samples)
          << ", \"samples\": " << json_counts(sample_counts(r.samples))
          << ", \"records_skipped\": " << r.issues.size()
          << ", \"skipped_by_reason\": " << json_counts(count_reasons(r.issues))
          << ", \"notes\": " << json_counts(r.notes) << "}";
    }
    o << "\n  ]\n}\n";
    return o.str();
}

} // namespace cov::import
