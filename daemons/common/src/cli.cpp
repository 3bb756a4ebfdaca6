// cli.cpp — the option table over glibc getopt_long (cli.hpp).
#include "cov/common/cli.hpp"

#include <getopt.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace cov::cli {
namespace {

constexpr size_t kHelpColumn = 30; // where the help text of every option starts
constexpr int kFirstIndex = 256;   // getopt_long values above any short letter
constexpr int kHelpIndex = -1, kVersionIndex = -2;

// The left column of an option row: "  -c, --config=FILE".
std::string left_column(const Option &o) {
    std::string s = o.letter ? std::string("  -") + o.letter + ", " : std::string("      ");
    s += "--" + o.name;
    if (!o.arg.empty())
        s += "=" + o.arg;
    return s;
}

void print_block(const std::string &text, size_t indent, FILE *out) {
    size_t start = 0;
    while (start <= text.size()) {
        size_t nl = text.find('\n', start);
        if (nl == std::string::npos)
            nl = text.size();
        std::fprintf(out, "%*s%.*s\n", static_cast<int>(indent), "", static_cast<int>(nl - start),
                     text.c_str() + start);
        start = nl + 1;
    }
}

void print_row(const Option &o, FILE *out) {
    if (o.name.empty()) {
        print_block(o.help, 0, out);
        return;
    }
    const std::string left = left_column(o);
    if (left.size() + 1 >= kHelpColumn) {
        std::fprintf(out, "%s\n", left.c_str());
        print_block(o.help, kHelpColumn, out);
        return;
    }
    const size_t nl = o.help.find('\n');
    std::fprintf(out, "%-*s%s\n", static_cast<int>(kHelpColumn), left.c_str(),
                 o.help.substr(0, nl).c_str());
    if (nl != std::string::npos)
        print_block(o.help.substr(nl + 1), kHelpColumn, out);
}

std::vector<Option> with_builtins(const Program &p, const std::vector<Option> &table) {
    std::vector<Option> all = table;
    all.push_back({"help", p.help_letter ? 'h' : '\0', "", "this help", nullptr});
    all.push_back({"version", p.version_letter ? 'V' : '\0', "", "print the version", nullptr});
    return all;
}

// getopt_long's tables: every named row, value kFirstIndex + its row.
void getopt_tables(const std::vector<Option> &all, std::vector<option> *longs,
                   std::string *shorts) {
    *shorts = ":"; // ':' for a missing argument, and getopt prints nothing
    for (size_t i = 0; i < all.size(); i++) {
        const Option &o = all[i];
        if (o.name.empty())
            continue;
        const int has_arg = o.arg.empty() ? no_argument : required_argument;
        longs->push_back({o.name.c_str(), has_arg, nullptr, kFirstIndex + static_cast<int>(i)});
        if (o.letter) {
            *shorts += o.letter;
            if (has_arg == required_argument)
                *shorts += ':';
        }
    }
    longs->push_back({nullptr, 0, nullptr, 0});
}

// The table row getopt_long's return value c names, or -1.
int row_of(int c, const std::vector<Option> &all) {
    if (c >= kFirstIndex)
        return c - kFirstIndex;
    for (size_t i = 0; i < all.size(); i++)
        if (!all[i].name.empty() && all[i].letter == c)
            return static_cast<int>(i);
    return -1;
}

Parsed usage_error(const Program &p, const std::string &why, FILE *err) {
    std::fprintf(err, "%s: %s\nTry '%s --help' for the options.\n", p.name.c_str(), why.c_str(),
                 p.name.c_str());
    return {true, p.usage_exit, {}};
}

// The message for getopt_long's '?' or ':' on argv[optind - 1].
std::string getopt_error(int c, char **argv) {
    const std::string bad = argv[optind - 1];
    if (c == ':')
        return optopt && optopt < kFirstIndex && bad.rfind("--", 0) != 0
                   ? std::string("option '-") + static_cast<char>(optopt) + "' needs an argument"
                   : "option '" + bad + "' needs an argument";
    if (optopt && optopt < kFirstIndex && bad.rfind("--", 0) != 0)
        return std::string("unrecognized option '-") + static_cast<char>(optopt) + "'";
    return "unrecognized or ambiguous option '" + bad + "'";
}

} // namespace

void print_help(const Program &p, const std::vector<Option> &table, FILE *out) {
    std::fprintf(out, "%s\n", p.usage.c_str());
    if (!p.about.empty())
        print_block(p.about, 0, out);
    std::fprintf(out, "\n");
    for (const Option &o : with_builtins(p, table))
        print_row(o, out);
    if (!p.epilog.empty()) {
        std::fprintf(out, "\n");
        print_block(p.epilog, 0, out);
    }
}

Parsed parse(const Program &p, const std::vector<Option> &table, int argc, char **argv, FILE *out,
             FILE *err) {
    const std::vector<Option> all = with_builtins(p, table);
    const int help_row = static_cast<int>(all.size()) - 2;
    std::vector<option> longs;
    std::string shorts;
    getopt_tables(all, &longs, &shorts);
    optind = 0; // glibc: a full re-initialisation
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, shorts.c_str(), longs.data(), nullptr)) != -1) {
        const int row = (c == '?' || c == ':') ? -1 : row_of(c, all);
        if (row < 0)
            return usage_error(p, getopt_error(c, argv), err);
        if (row == help_row) {
            print_help(p, table, out);
            return {true, 0, {}};
        }
        if (row == help_row + 1) {
            std::fprintf(out, "%s %s\n", p.name.c_str(), p.version.c_str());
            return {true, 0, {}};
        }
        const Option &o = all[static_cast<size_t>(row)];
        const std::string why = o.set(o.arg.empty() ? nullptr : optarg);
        if (!why.empty())
            return usage_error(
                p,
                "--" + o.name + (o.arg.empty() ? "" : " '" + std::string(optarg) + "'") + " " + why,
                err);
    }
    Parsed r;
    for (int i = optind; i < argc; i++)
        r.positional.emplace_back(argv[i]);
    if (r.positional.size() > p.max_positional)
        return usage_error(p, "unexpected argument '" + r.positional[p.max_positional] + "'", err);
    return r;
}

bool to_integer(const char *s, long long *out) {
    char *end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0')
        return false;
    *out = v;
    return true;
}

bool to_number(const char *s, double *out) {
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (errno == ERANGE || end == s || *end != '\0' || !std::isfinite(v))
        return false;
    *out = v;
    return true;
}

Setter text(std::string *out) {
    return [out](const char *a) {
        *out = a;
        return std::string();
    };
}

Setter append(std::vector<std::string> *out) {
    return [out](const char *a) {
        out->emplace_back(a);
        return std::string();
    };
}

Setter flag(bool *out, bool value) {
    return [out, value](const char *) {
        *out = value;
        return std::string();
    };
}

Setter integer(long long *out, long long lo, long long hi) {
    return [out, lo, hi](const char *a) {
        long long v = 0;
        if (!to_integer(a, &v))
            return std::string("is not an integer");
        if (v < lo || v > hi)
            return "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
        *out = v;
        return std::string();
    };
}

Setter integer(int *out, int lo, int hi) {
    return [out, lo, hi](const char *a) {
        long long v = 0;
        const std::string why = integer(&v, lo, hi)(a);
        if (why.empty())
            *out = static_cast<int>(v);
        return why;
    };
}

Setter integer(unsigned long long *out, unsigned long long lo, unsigned long long hi) {
    return [out, lo, hi](const char *a) {
        const long long cap = std::numeric_limits<long long>::max();
        long long v = 0;
        const std::string why = integer(
            &v, static_cast<long long>(lo),
            hi > static_cast<unsigned long long>(cap) ? cap : static_cast<long long>(hi))(a);
        if (why.empty())
            *out = static_cast<unsigned long long>(v);
        return why;
    };
}

Setter number(double *out, double lo, double hi, const char *unit, bool lo_open) {
    const std::string u = unit;
    return [out, lo, hi, u, lo_open](const char *a) {
        double v = 0;
        if (!to_number(a, &v))
            return "is not a number (" + u + ")";
        if (!((lo_open ? v > lo : v >= lo) && v <= hi)) {
            char b[128];
            std::snprintf(b, sizeof b, "must be in %c%g, %g] (%s)", lo_open ? '(' : '[', lo, hi,
                          u.c_str());
            return std::string(b);
        }
        *out = v;
        return std::string();
    };
}

Setter fraction(double *out) {
    return [out](const char *a) {
        double v = 0;
        if (!to_number(a, &v) || v < 0 || v >= 1)
            return std::string("must be a fraction in [0, 1) (e.g. 0.3)");
        *out = v;
        return std::string();
    };
}

} // namespace cov::cli
