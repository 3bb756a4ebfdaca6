// cov::cli::parse: exit codes and messages of the one option table.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "cov/common/cli.hpp"

namespace {

struct CliRun {
    cov::cli::Parsed parsed;
    std::string out, err;
};

std::string slurp(FILE *f) {
    std::rewind(f);
    std::string s;
    char b[512];
    size_t n;
    while ((n = std::fread(b, 1, sizeof b, f)) > 0)
        s.append(b, n);
    std::fclose(f);
    return s;
}

struct Values {
    int runs = 1;
    double frac = 0;
    std::string out = "out";
    bool quiet = false;
};

// A covmission-like program: --runs N (1..100), --drop F, -o DIR, --quiet, one positional.
CliRun run_parse(std::vector<std::string> args, Values *v) {
    const cov::cli::Program p{"prog",
                              "1.2.3",
                              "usage: prog [options] [FILE]",
                              "About it.",
                              "Exit status: 0, or 2 on a bad option.",
                              2,
                              1};
    const std::vector<cov::cli::Option> table = {
        {"runs", 0, "N", "missions (default 1)", cov::cli::integer(&v->runs, 1, 100)},
        {"drop", 0, "F", "fraction dropped (default 0)", cov::cli::fraction(&v->frac)},
        {"out", 'o', "DIR", "output folder\n(default out)", cov::cli::text(&v->out)},
        {"quiet", 0, "", "no progress", cov::cli::flag(&v->quiet)},
    };
    args.insert(args.begin(), "prog");
    std::vector<char *> argv;
    for (std::string &a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    FILE *out = std::tmpfile(), *err = std::tmpfile();
    CliRun r;
    r.parsed = cov::cli::parse(p, table, static_cast<int>(args.size()), argv.data(), out, err);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

} // namespace

TEST(CliTable, BadValueExitsTwoNamingTheOptionAndTheValue) {
    // GIVEN the table WHEN --runs gets a word, a value out of range, and --drop 1
    const struct {
        std::vector<std::string> args;
        std::string message;
    } cases[] = {
        {{"--runs", "abc"}, "prog: --runs 'abc' is not an integer"},
        {{"--runs=0"}, "prog: --runs '0' must be an integer in 1..100"},
        {{"--runs", "7x"}, "prog: --runs '7x' is not an integer"},
        {{"--drop", "1"}, "prog: --drop '1' must be a fraction in [0, 1)"},
        {{"--bogus"}, "prog: unrecognized or ambiguous option '--bogus'"},
        {{"--out"}, "prog: option '--out' needs an argument"},
        {{"a", "b"}, "prog: unexpected argument 'b'"},
    };
    for (const auto &c : cases) {
        Values v;
        const CliRun r = run_parse(c.args, &v);
        // THEN the program exits 2 and stderr names the option and the value
        EXPECT_TRUE(r.parsed.exit) << c.message;
        EXPECT_EQ(r.parsed.code, 2) << c.message;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
        // AND a rejected value leaves the default
        EXPECT_EQ(v.runs, 1);
    }
}

TEST(CliTable, HelpExitsZeroListingEveryOptionAndVersionNamesTheProgram) {
    // GIVEN the table WHEN --help and -V run
    Values v;
    const CliRun h = run_parse({"--runs", "3", "--help"}, &v);
    const CliRun ver = run_parse({"-V"}, &v);
    // THEN both exit 0 on stdout; --help has the usage, every option, its
    // continuation line under the help column, and the epilog
    EXPECT_TRUE(h.parsed.exit);
    EXPECT_EQ(h.parsed.code, 0);
    EXPECT_EQ(h.out.rfind("usage: prog [options] [FILE]\nAbout it.\n", 0), 0u) << h.out;
    for (const char *line : {"      --runs=N                missions (default 1)\n",
                             "  -o, --out=DIR               output folder\n",
                             "                              (default out)\n",
                             "      --quiet                 no progress\n",
                             "  -h, --help                  this help\n",
                             "  -V, --version               print the version\n",
                             "\nExit status: 0, or 2 on a bad option.\n"})
        EXPECT_NE(h.out.find(line), std::string::npos) << line << "in:\n" << h.out;
    EXPECT_TRUE(h.err.empty());
    EXPECT_TRUE(ver.parsed.exit);
    EXPECT_EQ(ver.parsed.code, 0);
    EXPECT_EQ(ver.out, "prog 1.2.3\n");
}

TEST(CliTable, GoodValuesAreSetInAnyOrderAroundPositionals) {
    // GIVEN the table WHEN options come before and after the positional, in both spellings
    Values v;
    const CliRun r =
        run_parse({"--runs=5", "log.lcmlog", "-o", "dir", "--drop", "0.25", "--qui"}, &v);
    // THEN it runs with each value set and the positional kept
    EXPECT_FALSE(r.parsed.exit) << r.err;
    ASSERT_EQ(r.parsed.positional.size(), 1u);
    EXPECT_EQ(r.parsed.positional[0], "log.lcmlog");
    EXPECT_EQ(v.runs, 5);
    EXPECT_EQ(v.out, "dir");
    EXPECT_DOUBLE_EQ(v.frac, 0.25);
    EXPECT_TRUE(v.quiet);
}
