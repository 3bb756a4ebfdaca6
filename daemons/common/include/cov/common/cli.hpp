// cli.hpp — the one table-driven command-line parser every C++ program uses.
//
// A program lists its options in a table (name, short letter, argument
// placeholder with its unit, help text, and a setter that converts and checks
// the value); parse() runs getopt_long over it and gives every program the same
// --help layout, --version, the same message for a bad value
// ("covmission: --runs 'abc' is not an integer") and the program's own exit
// status for a bad command line.
//
// Parsing is glibc getopt_long: options may come in any order and between the
// positional arguments, "--name=value" and "--name value" both work, a unique
// prefix of a long name is accepted, and "--" ends the options.
#pragma once

#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace cov::cli {

/// Converts and checks one option's argument (nullptr for a flag). Returns ""
/// when the value is taken, else why it is not, worded to follow "--name 'value' "
/// (e.g. "is not an integer"). May keep state across calls (repeatable options).
using Setter = std::function<std::string(const char *arg)>;

/** One row of the option table; a row with an empty name is a heading or text line of --help. */
struct Option {
    std::string name; ///< long name without "--"; empty: text printed as is in --help
    char letter = 0;  ///< short option letter, 0 for none
    std::string arg;  ///< argument placeholder with its unit ("FILE", "S", "N"); empty: a flag
    std::string help; ///< help text; '\n' starts a continuation line
    Setter set;       ///< nullptr only for text rows
};

/** What --help and the error messages say about the program. */
struct Program {
    std::string name;           ///< "covmission": prefixes every message
    std::string version;        ///< printed by --version as "name version"
    std::string usage;          ///< first line of --help ("usage: covmission [options]")
    std::string about;          ///< paragraph after the usage line ('\n' separated)
    std::string epilog;         ///< text after the options (exit status, files written)
    int usage_exit = 2;         ///< exit status for a bad command line
    size_t max_positional = 0;  ///< positional arguments allowed after the options
    bool help_letter = true;    ///< -h is --help
    bool version_letter = true; ///< -V is --version
};

/** parse() verdict: run the program, or exit now with code. */
struct Parsed {
    bool exit = false;                   ///< true: return code from main()
    int code = 0;                        ///< 0 after --help / --version, usage_exit on an error
    std::vector<std::string> positional; ///< the arguments that are not options
};

/**
 * Parses argv against the table: calls each option's setter in command-line
 * order, prints --help (to out) or --version and returns exit = true with code
 * 0, or prints "name: <why>" and the hint to try --help (to err) and returns
 * exit = true with code usage_exit for an unknown option, a missing argument,
 * a bad value or too many positional arguments. Resets getopt's state, so it
 * may be called more than once in a process (tests). Not thread-safe (getopt).
 */
Parsed parse(const Program &p, const std::vector<Option> &table, int argc, char **argv,
             FILE *out = stdout, FILE *err = stderr);

/** Writes the --help text: usage, about, the table in two columns, the epilog. */
void print_help(const Program &p, const std::vector<Option> &table, FILE *out);

// ---- setters for the common kinds of value

/** Any text, kept as given. */
Setter text(std::string *out);
/** Any text, appended (a repeatable option). */
Setter append(std::vector<std::string> *out);
/** A flag: sets *out = value. */
Setter flag(bool *out, bool value = true);
/** A decimal integer in [lo, hi]. */
Setter integer(long long *out, long long lo, long long hi);
/** A decimal integer in [lo, hi] stored in an int. */
Setter integer(int *out, int lo, int hi);
/** An unsigned decimal integer in [lo, hi]. */
Setter integer(unsigned long long *out, unsigned long long lo, unsigned long long hi);
/** A finite number in [lo, hi] ((lo, hi] when lo_open) with its unit named in the message. */
Setter number(double *out, double lo, double hi, const char *unit, bool lo_open = false);
/** A fraction in [0, 1). */
Setter fraction(double *out);

/** Parses text as a whole decimal integer; false when it is not one (or out of long long). */
bool to_integer(const char *s, long long *out);
/** Parses text as a whole finite number; false when it is not one. */
bool to_number(const char *s, double *out);

} // namespace cov::cli
