// bench_codec — zlib against zstd and lz4 on the COVERAGE_TILE payloads of a
// real mission: compression ratio, compress MB/s and inflate MB/s per codec,
// with zlib at the level the wire used before format 2 (1) as the baseline
// measured in the same run.
//
// The tiles: by default the bench runs covmission (seed 1, the repository's
// daemons/etc/libcov.toml or --config) into a temporary folder and reads every
// COVERAGE_TILE of the log it writes; --log reads an existing log instead.
// Each tile is decoded to its raw payload (1024 * K uint16, little-endian:
// 32 KiB at K = 16), which is what every codec compresses. MB/s counts raw
// bytes (1e6) both ways, so compress and inflate figures compare directly.
//
// Codecs (contexts reused across tiles, as the wire codec does):
//   zlib-1   compress2 level 1 (format 1's codec)     / uncompress
//   zstd-1   ZSTD_compressCCtx level 1                 / ZSTD_decompressDCtx
//   zstd-3   ZSTD_compressCCtx level 3 (zstd default)  / ZSTD_decompressDCtx
//   lz4      LZ4_compress_default                      / LZ4_decompress_safe
//   lz4hc    LZ4_compress_HC, LZ4HC_CLEVEL_DEFAULT (9) / LZ4_decompress_safe
// and "wire": cov::encode_tile_values / decode_tile_values, the path covmap
// and every mirror take per tile (LE16 packing, allocation and the codec).
#include <benchmark/benchmark.h>

#include <lz4.h>
#include <lz4hc.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cov/common/cli.hpp"
#include "cov/common/lcmlog.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/tile_codec.hpp"

namespace {

using Bytes = std::vector<uint8_t>;

struct Corpus {
    std::vector<cov::coverage_tile_t> tiles; ///< as logged (their own format and codec)
    std::vector<Bytes> raw;                  ///< each tile's LE16 payload
    std::vector<std::vector<cov_q16_t>> values;
    double raw_bytes = 0;
};
Corpus g_corpus;
std::map<std::string, double> g_rate;  ///< "BM_Compress/zstd-1" -> raw bytes per CPU second
std::map<std::string, double> g_ratio; ///< "zstd-1" -> raw bytes / compressed bytes

struct Codec {
    const char *name;
    std::function<size_t(const Bytes &in, Bytes *out)> pack;                   ///< 0: failed
    std::function<bool(const Bytes &in, uint8_t *out, size_t out_len)> unpack; ///< exact size
};

struct ZstdCtx {
    std::unique_ptr<ZSTD_CCtx, size_t (*)(ZSTD_CCtx *)> c{ZSTD_createCCtx(), ZSTD_freeCCtx};
    std::unique_ptr<ZSTD_DCtx, size_t (*)(ZSTD_DCtx *)> d{ZSTD_createDCtx(), ZSTD_freeDCtx};
};
ZstdCtx g_zstd;

size_t zlib_pack(const Bytes &in, Bytes *out) {
    uLongf cap = compressBound(static_cast<uLong>(in.size()));
    out->resize(cap);
    return compress2(out->data(), &cap, in.data(), static_cast<uLong>(in.size()), 1) == Z_OK ? cap
                                                                                             : 0;
}
bool zlib_unpack(const Bytes &in, uint8_t *out, size_t n) {
    uLongf len = static_cast<uLongf>(n);
    return uncompress(out, &len, in.data(), static_cast<uLong>(in.size())) == Z_OK && len == n;
}
size_t zstd_pack(const Bytes &in, Bytes *out, int level) {
    out->resize(ZSTD_compressBound(in.size()));
    const size_t r =
        ZSTD_compressCCtx(g_zstd.c.get(), out->data(), out->size(), in.data(), in.size(), level);
    return ZSTD_isError(r) ? 0 : r;
}
bool zstd_unpack(const Bytes &in, uint8_t *out, size_t n) {
    return ZSTD_decompressDCtx(g_zstd.d.get(), out, n, in.data(), in.size()) == n;
}
size_t lz4_pack(const Bytes &in, Bytes *out, int hc_level) {
    const int n = static_cast<int>(in.size());
    out->resize(static_cast<size_t>(LZ4_compressBound(n)));
    const char *src = reinterpret_cast<const char *>(in.data());
    char *dst = reinterpret_cast<char *>(out->data());
    const int cap = static_cast<int>(out->size());
    const int r = hc_level > 0 ? LZ4_compress_HC(src, dst, n, cap, hc_level)
                               : LZ4_compress_default(src, dst, n, cap);
    return r > 0 ? static_cast<size_t>(r) : 0;
}
bool lz4_unpack(const Bytes &in, uint8_t *out, size_t n) {
    return LZ4_decompress_safe(reinterpret_cast<const char *>(in.data()),
                               reinterpret_cast<char *>(out), static_cast<int>(in.size()),
                               static_cast<int>(n)) == static_cast<int>(n);
}

const std::vector<Codec> &codecs() {
    static const std::vector<Codec> c = {
        {"zlib-1", zlib_pack, zlib_unpack},
        {"zstd-1", [](const Bytes &i, Bytes *o) { return zstd_pack(i, o, 1); }, zstd_unpack},
        {"zstd-3", [](const Bytes &i, Bytes *o) { return zstd_pack(i, o, 3); }, zstd_unpack},
        {"lz4", [](const Bytes &i, Bytes *o) { return lz4_pack(i, o, 0); }, lz4_unpack},
        {"lz4hc", [](const Bytes &i, Bytes *o) { return lz4_pack(i, o, LZ4HC_CLEVEL_DEFAULT); },
         lz4_unpack},
    };
    return c;
}

// Every tile compressed by codec c (computed once, for the ratio and the inflate runs).
const std::vector<Bytes> &packed(size_t c) {
    static std::map<size_t, std::vector<Bytes>> cache;
    auto it = cache.find(c);
    if (it != cache.end())
        return it->second;
    std::vector<Bytes> out(g_corpus.raw.size());
    for (size_t i = 0; i < out.size(); i++) {
        const size_t n = codecs()[c].pack(g_corpus.raw[i], &out[i]);
        if (n == 0)
            throw std::runtime_error(std::string(codecs()[c].name) + ": tile " + std::to_string(i) +
                                     " does not compress");
        out[i].resize(n);
    }
    return cache.emplace(c, std::move(out)).first->second;
}

double ratio(size_t c) {
    double z = 0;
    for (const Bytes &b : packed(c))
        z += static_cast<double>(b.size());
    return g_corpus.raw_bytes / z;
}

void BM_Compress(benchmark::State &state, size_t c) {
    Bytes out;
    for (auto _ : state)
        for (const Bytes &r : g_corpus.raw)
            benchmark::DoNotOptimize(codecs()[c].pack(r, &out));
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                            static_cast<int64_t>(g_corpus.raw_bytes));
    g_ratio[codecs()[c].name] = ratio(c);
}

void BM_Inflate(benchmark::State &state, size_t c) {
    const std::vector<Bytes> &z = packed(c);
    Bytes out;
    for (auto _ : state)
        for (size_t i = 0; i < z.size(); i++) {
            out.resize(g_corpus.raw[i].size());
            if (!codecs()[c].unpack(z[i], out.data(), out.size())) {
                state.SkipWithError("inflate failed");
                return;
            }
            benchmark::DoNotOptimize(out.data());
        }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                            static_cast<int64_t>(g_corpus.raw_bytes));
}

// The wire path of this build, per tile: what covmap does to publish and a mirror to apply.
void BM_WireEncode(benchmark::State &state) {
    cov::coverage_tile_t t;
    double bytes = 0;
    for (auto _ : state) {
        bytes = 0;
        for (const auto &v : g_corpus.values) {
            cov::encode_tile_values(v.data(), v.size(), &t);
            bytes += t.n_bytes;
        }
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                            static_cast<int64_t>(g_corpus.raw_bytes));
    g_ratio["wire"] = g_corpus.raw_bytes / bytes;
}

void BM_WireDecode(benchmark::State &state) {
    std::vector<cov::coverage_tile_t> wire(g_corpus.values.size());
    for (size_t i = 0; i < wire.size(); i++)
        cov::encode_tile_values(g_corpus.values[i].data(), g_corpus.values[i].size(), &wire[i]);
    std::vector<cov_q16_t> out;
    std::string err;
    for (auto _ : state)
        for (const auto &t : wire)
            if (!cov::decode_tile_values(t, &out, &err)) {
                state.SkipWithError(err.c_str());
                return;
            }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                            static_cast<int64_t>(g_corpus.raw_bytes));
}

// The console output, and each run's raw bytes per CPU second into g_rate for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run> &runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const auto &r : runs)
            if (r.run_type == Run::RT_Iteration && !r.error_occurred &&
                r.counters.count("bytes_per_second"))
                g_rate[r.run_name.function_name] = r.counters.at("bytes_per_second").value;
    }
};

} // namespace

namespace {

struct Options {
    std::string log, config, keep;
    long long stride = 1;
};

// covmission --seed 1 into dir (its mission.lcmlog); false and *err on failure.
bool run_mission(const Options &o, const std::string &dir, std::string *err) {
    std::vector<std::string> args = {COV_COVMISSION, "--seed", "1", "--no-images",
                                     "--quiet",      "--out",  dir};
    if (!o.config.empty())
        args.insert(args.end(), {"--config", o.config});
    std::vector<char *> argv;
    for (auto &a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fprintf(stderr, "bench_codec: running %s --seed 1 --out %s%s%s\n", COV_COVMISSION,
                 dir.c_str(), o.config.empty() ? "" : " --config ", o.config.c_str());
    const pid_t pid = fork();
    if (pid == 0) {
        execv(argv[0], argv.data());
        _exit(127);
    }
    int st = 0;
    if (pid < 0 || waitpid(pid, &st, 0) != pid || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        *err = std::string(COV_COVMISSION) + " failed (status " + std::to_string(st) + ")";
        return false;
    }
    return true;
}

// Every stride-th COVERAGE_TILE of the log into g_corpus.
bool load_tiles(const std::string &path, long long stride, std::string *err) {
    cov::replay::LogReader rd;
    if (!rd.open(path, err))
        return false;
    cov::replay::LogEvent ev;
    long long n = 0;
    while (rd.next(&ev)) {
        if (ev.channel != "COVERAGE_TILE" || n++ % stride != 0)
            continue;
        cov::coverage_tile_t t;
        std::vector<cov_q16_t> v;
        if (!cov::decode_lcm(ev.data, ev.size, &t) || !cov::decode_tile_values(t, &v, err)) {
            *err = path + ": COVERAGE_TILE at byte " + std::to_string(ev.offset) + ": " +
                   (err->empty() ? "does not decode" : *err);
            return false;
        }
        Bytes raw(2 * v.size());
        for (size_t i = 0; i < v.size(); i++) {
            raw[2 * i] = static_cast<uint8_t>(v[i] & 0xFFu);
            raw[2 * i + 1] = static_cast<uint8_t>(v[i] >> 8);
        }
        g_corpus.raw_bytes += static_cast<double>(raw.size());
        g_corpus.raw.push_back(std::move(raw));
        g_corpus.values.push_back(std::move(v));
        g_corpus.tiles.push_back(std::move(t));
    }
    if (g_corpus.raw.empty()) {
        *err = path + ": no COVERAGE_TILE";
        return false;
    }
    return true;
}

void register_benchmarks() {
    for (size_t c = 0; c < codecs().size(); c++) {
        const std::string n = codecs()[c].name;
        benchmark::RegisterBenchmark(("BM_Compress/" + n).c_str(), BM_Compress, c)
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("BM_Inflate/" + n).c_str(), BM_Inflate, c)
            ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark("BM_WireEncode", BM_WireEncode)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_WireDecode", BM_WireDecode)->Unit(benchmark::kMillisecond);
}

void print_summary() {
    const double zc = g_rate["BM_Compress/zlib-1"], zi = g_rate["BM_Inflate/zlib-1"];
    std::printf("\nsummary (same run): %zu COVERAGE_TILE payloads, %.1f MB raw; MB = 1e6 raw "
                "bytes\n",
                g_corpus.raw.size(), g_corpus.raw_bytes / 1e6);
    std::printf("%-8s %8s %14s %14s %10s %10s\n", "codec", "ratio", "compress MB/s", "inflate MB/s",
                "c x zlib", "i x zlib");
    std::string line = "bench_codec:";
    for (const Codec &c : codecs()) {
        const double pc = g_rate[std::string("BM_Compress/") + c.name];
        const double pi = g_rate[std::string("BM_Inflate/") + c.name];
        if (pc == 0 || pi == 0)
            continue;
        std::printf("%-8s %8.2f %14.0f %14.0f %10.2f %10.2f\n", c.name, g_ratio[c.name], pc / 1e6,
                    pi / 1e6, zc > 0 ? pc / zc : 0.0, zi > 0 ? pi / zi : 0.0);
        char buf[160];
        std::snprintf(buf, sizeof buf, " %s %.2fx %.0f/%.0f MB/s;", c.name, g_ratio[c.name],
                      pc / 1e6, pi / 1e6);
        line += buf;
    }
    const double we = g_rate["BM_WireEncode"], wd = g_rate["BM_WireDecode"];
    if (we > 0 && wd > 0) {
        std::printf("%-8s %8.2f %14.0f %14.0f %10.2f %10.2f   (encode/decode_tile_values, "
                    "format %d)\n",
                    "wire", g_ratio["wire"], we / 1e6, wd / 1e6, zc > 0 ? we / zc : 0.0,
                    zi > 0 ? wd / zi : 0.0, cov::coverage_tile_t::FORMAT_VERSION);
        char buf[160];
        std::snprintf(buf, sizeof buf, " wire (format %d) %.2fx %.0f/%.0f MB/s",
                      cov::coverage_tile_t::FORMAT_VERSION, g_ratio["wire"], we / 1e6, wd / 1e6);
        line += buf;
    }
    std::printf("%s (ratio, compress/inflate MB/s of raw tile bytes)\n", line.c_str());
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    return {
        {"log", 0, "FILE", "read the tiles of this LCM log instead of running covmission",
         cli::text(&o->log)},
        {"config", 0, "FILE", "libcov.toml for the covmission run (default: covmission's own)",
         cli::text(&o->config)},
        {"stride", 0, "N", "use every N-th tile of the log (default 1: all)",
         cli::integer(&o->stride, 1, 1000000)},
        {"keep", 0, "DIR", "run covmission into DIR and keep it (default: a temporary folder)",
         cli::text(&o->keep)},
        {"", 0, "", "and Google Benchmark's --benchmark_* options", nullptr},
    };
}

const cov::cli::Program kProgram = {
    "bench_codec",
    "1",
    "usage: bench_codec [options] [--benchmark_...]",
    "zlib, zstd and lz4 on the COVERAGE_TILE payloads of a seed-1 covmission log:\n"
    "compression ratio, compress and inflate MB/s, zlib-1 the same-run baseline.",
    "",
    2,
    0,
    true,
    true};

int load_corpus(const Options &o) {
    std::string err, log = o.log, tmp;
    if (log.empty()) {
        std::string dir = o.keep;
        if (dir.empty()) {
            char tmpl[] = "/tmp/bench_codec.XXXXXX";
            if (!mkdtemp(tmpl)) {
                std::perror("bench_codec: mkdtemp");
                return 1;
            }
            dir = tmp = tmpl;
        }
        if (!run_mission(o, dir, &err)) {
            std::fprintf(stderr, "bench_codec: %s\n", err.c_str());
            return 1;
        }
        log = dir + "/mission.lcmlog";
    }
    const bool ok = load_tiles(log, o.stride, &err);
    if (!tmp.empty()) // the tiles are in memory now
        std::filesystem::remove_all(tmp);
    if (!ok) {
        std::fprintf(stderr, "bench_codec: %s\n", err.c_str());
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    Options o;
    const auto table = option_table(&o);
    for (int i = 1; i < argc; i++)
        if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
            cov::cli::print_help(kProgram, table, stdout);
            return 0;
        }
    benchmark::Initialize(&argc, argv);
    const cov::cli::Parsed args = cov::cli::parse(kProgram, table, argc, argv);
    if (args.exit)
        return args.code;
    if (const int rc = load_corpus(o))
        return rc;
    register_benchmarks();
    SummaryReporter rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    benchmark::Shutdown();
    print_summary();
    return 0;
}
