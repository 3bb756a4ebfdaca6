// recovery.cpp - see recovery.hpp.
#include "cov/common/recovery.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <stdexcept>

#include "cov/common/daemon.hpp"
#include "cov/common/lcmlog.hpp"

namespace cov {
namespace {

/// Messages the bridge's own subscription may hold: one flush of the shell can
/// publish a whole map (hundreds of tiles) before the bridge drains it.
constexpr int kInnerQueueCapacity = 1000000;

/// Reads complete events appended to a log that another process is writing.
class TailReader {
  public:
    ~TailReader() {
        if (fd_ >= 0)
            ::close(fd_);
    }
    /// 1 opened, 0 no such file, -1 error (*err).
    int open(const std::string &path, std::string *err) {
        fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd_ >= 0)
            return 1;
        if (errno == ENOENT)
            return 0;
        *err = "cannot open the recovery log " + path + ": " + std::strerror(errno);
        return -1;
    }
    /// The next complete event, or false if the file ends (for now) before one.
    /// Bytes that are not an event header are skipped to the next magic.
    /// *at: the offset of its header.
    bool next(std::string *channel, std::string *data, uint64_t *at = nullptr) {
        for (;;) {
            uint8_t h[replay::kHeaderLen];
            if (!read_at(off_, h, sizeof h))
                return false;
            const uint32_t c = replay::be32(h + 20), d = replay::be32(h + 24);
            if (replay::be32(h) != replay::kLogMagic || c < 1 || c > replay::kMaxChannelLen ||
                d > replay::kMaxDataLen) {
                off_++; // damage (a torn write of an earlier process): resynchronise
                skipped_++;
                continue;
            }
            channel->resize(c);
            data->resize(d);
            if (!read_at(off_ + sizeof h, channel->data(), c))
                return false;
            if (d > 0 && !read_at(off_ + sizeof h + c, data->data(), d))
                return false;
            if (at)
                *at = off_;
            off_ += sizeof h + c + d;
            return true;
        }
    }
    /// The data of the complete event at offset `at` (its channel is c_len bytes).
    bool data_at(uint64_t at, uint32_t c_len, uint32_t d_len, std::string *data) {
        data->resize(d_len);
        return d_len == 0 || read_at(at + replay::kHeaderLen + c_len, data->data(), d_len);
    }
    uint64_t offset() const { return off_; }
    uint64_t skipped() const { return skipped_; }

  private:
    bool read_at(uint64_t off, void *buf, size_t n) {
        size_t got = 0;
        while (got < n) {
            ssize_t r = ::pread(fd_, static_cast<char *>(buf) + got, n - got,
                                static_cast<off_t>(off + got));
            if (r < 0 && errno == EINTR)
                continue;
            if (r <= 0)
                return false;
            got += static_cast<size_t>(r);
        }
        return true;
    }
    int fd_ = -1;
    uint64_t off_ = 0;
    uint64_t skipped_ = 0;
};

/// An input event of the log, by where it is: the events are read again from
/// the file when fed, so that recovering from a day's log (GB) does not hold it.
struct LoggedInput {
    uint64_t at;      ///< offset of its header
    uint32_t channel; ///< index into the input channels seen
    uint32_t c_len, d_len;
    size_t hash; ///< of its data (std::hash): the splice search reads only candidates
};

size_t hash_of(const std::string &d) {
    return std::hash<std::string>{}(d);
}

} // namespace

LcmBridge::LcmBridge(lcm::LCM *bus, BridgeChannels ch)
    : bus_(bus), inner_(new lcm::LCM("memq://")), ch_(std::move(ch)) {
    if (!inner_->good())
        throw std::runtime_error("cannot create the in-process LCM (memq://)");
    inputs_.insert(ch_.inputs.begin(), ch_.inputs.end());
    catch_up_.insert(ch_.catch_up.begin(), ch_.catch_up.end());
    for (const std::string &c : ch_.inputs) {
        lcm::Subscription *s = bus_->subscribe(c, &LcmBridge::on_bus, this);
        s->setQueueCapacity(kLcmQueueCapacity);
        bus_subs_.push_back(s);
    }
    inner_sub_ = inner_->subscribe(".*", &LcmBridge::on_inner, this);
    inner_sub_->setQueueCapacity(kInnerQueueCapacity);
}

LcmBridge::~LcmBridge() {
    for (auto *s : bus_subs_)
        bus_->unsubscribe(s);
    inner_->unsubscribe(inner_sub_);
}

void LcmBridge::drain() {
    while (lcm_handle_timeout(inner_->getUnderlyingLCM(), 0) > 0) {
    }
}

void LcmBridge::feed(const std::string &ch, const std::string &data) {
    inner_->publish(ch, data.data(), static_cast<unsigned>(data.size()));
    drain();
}

void LcmBridge::on_bus(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    std::string data(static_cast<const char *>(rb->data), rb->data_size);
    if (recovering_) {
        live_.push_back({ch, std::move(data)});
        return;
    }
    feed(ch, data);
}

void LcmBridge::on_inner(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    if (inputs_.count(ch))
        return; // what the bridge itself delivered to the shell
    if (recovering_) {
        if (!catch_up_.count(ch)) {
            rep_->outputs_suppressed++;
            return;
        }
        auto last = last_logged_.find(ch);
        if (last != last_logged_.end() && !matched_.count(ch)) {
            rep_->outputs_suppressed++;
            if (last->second.size() == rb->data_size &&
                std::memcmp(last->second.data(), rb->data, rb->data_size) == 0)
                matched_.insert(ch); // everything after this one is new
            return;
        }
        rep_->outputs_resent++;
    }
    bus_->publish(ch, rb->data, rb->data_size);
}

bool LcmBridge::recover(const std::string &log_path, RecoveryReport *rep, std::string *err,
                        int64_t quiet_us, int64_t max_wait_us) {
    *rep = RecoveryReport();
    rep->attempted = true;
    TailReader log;
    const int o = log.open(log_path, err);
    if (o < 0)
        return false;
    if (o == 0) {
        rep->exact = true;
        rep->how = "no log at " + log_path + " (a first start): nothing to recover";
        return true;
    }
    rep_ = rep;
    recovering_ = true;
    last_logged_.clear();
    matched_.clear();
    live_.clear();
    const int64_t t0 = monotonic_us();
    int64_t last_growth = t0, first_live = -1;
    std::vector<LoggedInput> pending; // the log's input events, in order
    std::vector<std::string> channels;
    std::string c, d;
    uint64_t at = 0;
    lcm_t *bus = bus_->getUnderlyingLCM();
    size_t splice = std::string::npos; // index into pending of the first live message
    for (;;) {
        bool grew = false;
        while (log.next(&c, &d, &at)) {
            grew = true;
            rep->log_events++;
            if (inputs_.count(c)) {
                const size_t k = static_cast<size_t>(
                    std::find(channels.begin(), channels.end(), c) - channels.begin());
                if (k == channels.size())
                    channels.push_back(c);
                pending.push_back({at, static_cast<uint32_t>(k), static_cast<uint32_t>(c.size()),
                                   static_cast<uint32_t>(d.size()), hash_of(d)});
            } else if (catch_up_.count(c)) {
                last_logged_[c] = d;
            }
        }
        const int64_t now = monotonic_us();
        if (grew)
            last_growth = now;
        while (lcm_handle_timeout(bus, 0) > 0) {
        }
        if (!live_.empty()) {
            if (first_live < 0)
                first_live = now;
            const Msg &m0 = live_.front();
            const size_t h0 = hash_of(m0.data);
            for (size_t i = pending.size(); i-- > 0;) {
                const LoggedInput &e = pending[i];
                if (e.hash == h0 && e.d_len == m0.data.size() &&
                    channels[e.channel] == m0.channel && log.data_at(e.at, e.c_len, e.d_len, &d) &&
                    d == m0.data) {
                    splice = i;
                    break;
                }
            }
            if (splice != std::string::npos) {
                rep->exact = true;
                rep->how = "spliced: the first live message was found in the log";
                break;
            }
            if (now - first_live > max_wait_us) {
                rep->how = "the log never caught up with the live bus (lcm-logger down or "
                           "behind): fed the log, then the live messages";
                break;
            }
        } else if (now - last_growth >= quiet_us && now - t0 >= quiet_us) {
            rep->exact = true;
            rep->how = "the log stopped growing and nothing arrived live";
            break;
        }
        pollfd p{lcm_get_fileno(bus), POLLIN, 0};
        poll(&p, 1, 10);
    }
    const size_t n = splice == std::string::npos ? pending.size() : splice;
    for (size_t i = 0; i < n; i++) {
        const LoggedInput &e = pending[i];
        if (!log.data_at(e.at, e.c_len, e.d_len, &d)) { // the file shrank under us
            *err = "the recovery log " + log_path + " could not be read again at byte " +
                   std::to_string(e.at);
            recovering_ = false;
            rep_ = nullptr;
            return false;
        }
        feed(channels[e.channel], d);
        rep->inputs_replayed++;
    }
    pending.clear();
    // live messages that arrived while the log was fed are buffered too
    while (lcm_handle_timeout(bus, 0) > 0) {
    }
    while (!live_.empty()) {
        Msg m = std::move(live_.front());
        live_.pop_front();
        feed(m.channel, m.data);
        rep->live_buffered++;
        if (live_.empty())
            while (lcm_handle_timeout(bus, 0) > 0) {
            }
    }
    recovering_ = false;
    rep_ = nullptr;
    rep->log_bytes = static_cast<int64_t>(log.offset());
    rep->wall_s = static_cast<double>(monotonic_us() - t0) * 1e-6;
    return true;
}

bool recover_or_report(const char *program, LcmBridge *bridge, const std::string &log_path) {
    RecoveryReport r;
    std::string err;
    if (!bridge->recover(log_path, &r, &err)) {
        std::fprintf(stderr, "%s: %s\n", program, err.c_str());
        return false;
    }
    std::fprintf(stderr,
                 "%s: recovery from %s: %s; %lld events (%lld bytes) read, %lld inputs "
                 "replayed, %lld live inputs buffered, %lld outputs already sent, %lld re-sent, "
                 "%.2f s%s\n",
                 program, log_path.c_str(), r.how.c_str(), (long long)r.log_events,
                 (long long)r.log_bytes, (long long)r.inputs_replayed, (long long)r.live_buffered,
                 (long long)r.outputs_suppressed, (long long)r.outputs_resent, r.wall_s,
                 r.exact ? "" : " (NOT EXACT)");
    return true;
}

} // namespace cov
