// covimport - real sensor logs (Teledyne RDI PD0, NMEA 0183 GPS, a CSV export)
// into one LCM event log on the standard channels DVL, HEADING, DEPTH, GPS,
// which covreplay reads. Reference: docs/import.md.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "civil_time.hpp"
#include "cov/common/cli.hpp"
#include "cov/common/toml_table.hpp"
#include "csv_import.hpp"
#include "nmea.hpp"
#include "output.hpp"
#include "pd0.hpp"

#ifndef COV_VERSION
#define COV_VERSION "dev"
#endif

namespace {

using namespace cov::import;

bool read_file(const std::string &path, std::vector<char> *out, std::string *err) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        *err = path + ": cannot open: " + std::strerror(errno);
        return false;
    }
    out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    if (f.bad()) {
        *err = path + ": read error";
        return false;
    }
    return true;
}

struct Options {
    std::vector<Source> sources;
    std::string output, summary, csv_map, config;
    NmeaOptions nmea;
    Pd0Options pd0;
};

cov::cli::Program program() {
    return {"covimport",
            COV_VERSION,
            "usage: covimport -o OUT.lcmlog SOURCE... [options]",
            "\n"
            "Convert real sensor logs into one LCM event log (time order) with cov::dvl_t on\n"
            "DVL, cov::heading_t on HEADING, cov::depth_t on DEPTH and cov::gps_t on GPS.",
            "Every skipped record is reported on stderr with its file and byte offset or\n"
            "line, and counted per source and reason in the summary. Exit status: 0 when\n"
            "the log was written (the summary says how many records were skipped), 1 on\n"
            "bad options, unreadable or unusable input, or a write error.",
            1,
            0,
            true,
            false};
}

cov::cli::Setter source(const char *kind, std::vector<Source> *sources) {
    return [kind, sources](const char *a) {
        Source src;
        src.kind = kind;
        src.path = a;
        sources->push_back(src);
        return std::string();
    };
}

// --clock-offset-s: shifts the source given just before it.
cov::cli::Setter clock_offset(std::vector<Source> *sources) {
    return [sources](const char *a) {
        double v = 0;
        if (sources->empty())
            return std::string("comes before any source: give it after the source it shifts "
                               "(--pd0/--nmea/--csv FILE)");
        if (!cov::cli::to_number(a, &v) || std::fabs(v) > 1e9)
            return std::string("is not a number of seconds within +-1e9");
        sources->back().clock_offset_s = v;
        return std::string();
    };
}

cov::cli::Setter date(NmeaOptions *nmea) {
    return [nmea](const char *a) {
        if (!parse_date(a, &nmea->date_days))
            return "is not a date YYYY-MM-DD in " + std::to_string(kMinYear) + ".." +
                   std::to_string(kMaxYear);
        nmea->have_date = true;
        return std::string();
    };
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    return {
        {"", 0, "", "Sources (each may be given several times; all are merged):", nullptr},
        {"pd0", 0, "FILE",
         "Teledyne RDI PD0 binary: bottom track -> DVL, heading ->\n"
         "HEADING, depth of transducer -> DEPTH",
         source("pd0", &o->sources)},
        {"nmea", 0, "FILE", "NMEA 0183 text: GGA, RMC, GST -> GPS", source("nmea", &o->sources)},
        {"csv", 0, "FILE", "CSV export, columns mapped by --csv-map or --config",
         source("csv", &o->sources)},
        {"clock-offset-s", 0, "S",
         "seconds added to the times of the source named just\n"
         "before it (e.g. -3600 for a sensor an hour ahead)",
         clock_offset(&o->sources)},
        {"", 0, "", "Options:", nullptr},
        {"output", 'o', "FILE", "the event log to write (required)", cli::text(&o->output)},
        {"summary", 0, "FILE", "also write the import summary as JSON", cli::text(&o->summary)},
        {"csv-map", 0, "FILE", "TOML file with the [import.csv] column map",
         cli::text(&o->csv_map)},
        {"config", 0, "FILE", "libcov.toml holding [import.csv] (when no --csv-map)",
         cli::text(&o->config)},
        {"date", 0, "YYYY-MM-DD", "UTC date of NMEA files without an RMC sentence", date(&o->nmea)},
        {"fom-floor-mps", 0, "X", "lower bound of the PD0 figure of merit, 0..1000 (default 0.01)",
         cli::number(&o->pd0.fom_floor_mps, 0.0, 1000.0, "m/s")},
        {"max-speed-mps", 0, "X", "a faster DVL velocity is an absurd record, 0..1000 (default 20)",
         cli::number(&o->pd0.max_speed_mps, 0.0, 1000.0, "m/s")},
    };
}

// The options, then -o and a source required; -1: run, else the exit status.
int parse_options(int argc, char **argv, Options *o) {
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(o), argc, argv);
    if (args.exit)
        return args.code;
    if (o->output.empty() || o->sources.empty()) {
        std::fprintf(stderr, "covimport: %s\nTry 'covimport --help' for the options.\n",
                     o->output.empty() ? "-o OUT.lcmlog is required" : "no source given");
        return 1;
    }
    return -1;
}

bool load_map(const Options &o, CsvMap *map, std::string *err) {
    const std::string &file = o.csv_map.empty() ? o.config : o.csv_map;
    if (file.empty()) {
        *err = "--csv needs a column map: --csv-map FILE or --config libcov.toml ([import.csv])";
        return false;
    }
    try {
        *map = load_csv_map(cov::parse_toml_file(file));
    } catch (const cov::ConfigError &e) {
        *err = file + ": " + e.what();
        return false;
    }
    return true;
}

// Reads and parses every source; false (reported) on an unreadable or unusable one.
bool parse_sources(Options *o) {
    CsvMap map;
    for (Source &s : o->sources) {
        std::vector<char> bytes;
        std::string err;
        if (!read_file(s.path, &bytes, &err) || (s.kind == "csv" && !load_map(*o, &map, &err))) {
            std::fprintf(stderr, "covimport: %s\n", err.c_str());
            return false;
        }
        if (s.kind == "pd0")
            s.result =
                parse_pd0(reinterpret_cast<const uint8_t *>(bytes.data()), bytes.size(), o->pd0);
        else if (s.kind == "nmea")
            s.result = parse_nmea(bytes.data(), bytes.size(), o->nmea);
        else
            s.result = parse_csv(bytes.data(), bytes.size(), map);
        if (!s.result.fatal.empty()) {
            std::fprintf(stderr, "covimport: %s: %s\n", s.path.c_str(), s.result.fatal.c_str());
            return false;
        }
    }
    return true;
}

} // namespace

int main(int argc, char **argv) {
    Options o;
    const int pr = parse_options(argc, argv, &o);
    if (pr >= 0)
        return pr;
    if (!parse_sources(&o))
        return 1;
    apply_clock_offsets(&o.sources);
    for (const Source &s : o.sources)
        for (const Issue &i : s.result.issues)
            std::fprintf(stderr, "covimport: %s: %s (skipped: %s)\n", s.path.c_str(),
                         format_issue(i).c_str(), i.reason.c_str());
    LogStats st;
    std::string err;
    if (!write_merged_log(o.sources, o.output, &st, &err)) {
        std::fprintf(stderr, "covimport: %s\n", err.c_str());
        return 1;
    }
    std::fputs(summary_text(o.sources, st, o.output).c_str(), stdout);
    if (!o.summary.empty()) {
        std::ofstream f(o.summary, std::ios::binary | std::ios::trunc);
        f << summary_json(o.sources, st, o.output);
        f.close();
        if (!f) {
            std::fprintf(stderr, "covimport: %s: cannot write the summary\n", o.summary.c_str());
            return 1;
        }
    }
    return 0;
}
