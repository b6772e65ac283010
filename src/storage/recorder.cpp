#include "aramis/storage/recorder.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>

#include "sample_spool.hpp"
#include "schema.hpp"

namespace aramis::storage {

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

bool Recorder::Producer::push(SampleRow sample) noexcept {
  sample.track = track_;
  sample.seq = next_seq_++;
  generated_.store(generated_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  if (ring_.tryPush(sample)) return true;
  lost_.store(lost_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  return false;
}

// The writer thread: drains the rings, writes batches to the store or the spool.
class Recorder::Writer {
 public:
  Writer(const RecorderConfig& config, Id session, std::vector<std::unique_ptr<Producer>>& producers,
         std::unique_ptr<Store> store, Connector connector, Log log)
      : config_(config),
        session_(session),
        producers_(producers),
        store_(std::move(store)),
        connector_(std::move(connector)),
        log_(std::move(log)),
        spool_(config.spool_path) {
    batch_.reserve(config_.batch_rows);
    thread_ = std::thread([this] { run(); });
  }
  ~Writer() { stop(); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void stop() {
    {
      std::lock_guard<std::mutex> lock(wake_mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  void fill(RecorderCounters& c) const {
    c.stored = stored_.load(std::memory_order_relaxed);
    c.lost += lost_.load(std::memory_order_relaxed);
    c.max_queue = max_queue_.load(std::memory_order_relaxed);
    c.reconnects = reconnects_.load(std::memory_order_relaxed);
    c.spooled = spooled_.load(std::memory_order_relaxed);
    c.spool_failed = spool_failed_.load(std::memory_order_relaxed);
    std::lock_guard<std::mutex> lock(error_mutex_);
    c.last_error = last_error_;
  }
  const std::filesystem::path& spoolPath() const { return spool_.path(); }

 private:
  void run() {
    Clock::time_point last_write = Clock::now();
    for (;;) {
      const bool stopping = isStopping();
      drainRings();
      const bool due =
          batch_.size() >= config_.batch_rows || Clock::now() - last_write >= seconds(config_.flush_interval_s);
      if (!batch_.empty() && (due || stopping)) {
        writeBatch();
        last_write = Clock::now();
        continue;  // more may be queued
      }
      if (stopping && ringsEmpty()) break;
      if (spoolPending()) {
        if (!store_) reconnect();
        flushSpoolChunk();
        if (spoolPending() && store_) continue;  // next chunk at once, after draining the rings
      }
      std::unique_lock<std::mutex> lock(wake_mutex_);
      wake_.wait_for(lock, seconds(std::min(config_.flush_interval_s, 0.01)), [this] { return stopping_; });
    }
    finish();
  }

  bool isStopping() {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    return stopping_;
  }
  bool ringsEmpty() const {
    return std::all_of(producers_.begin(), producers_.end(), [](const auto& p) { return p->ring_.size() == 0; });
  }

  void drainRings() {
    std::int64_t queued = 0;
    for (const auto& p : producers_) queued += static_cast<std::int64_t>(p->ring_.size());
    if (queued > max_queue_.load(std::memory_order_relaxed)) max_queue_.store(queued, std::memory_order_relaxed);
    for (const auto& p : producers_) {
      const std::size_t room = config_.batch_rows - batch_.size();
      if (room == 0) break;
      p->ring_.drain([this](const SampleRow& s) { batch_.push_back(s); }, room);
    }
  }

  // Live insert when the store is up (after the spool, to keep order), else the spool.
  void writeBatch() {
    if (!store_) reconnect();
    if (store_) {
      try {
        store_->insertSamples(session_, batch_.data(), batch_.size());
        stored_.fetch_add(static_cast<std::int64_t>(batch_.size()), std::memory_order_relaxed);
        batch_.clear();
        return;
      } catch (const StoreError& e) {
        lostStore(e);
      }
    }
    spoolBatch();
  }

  void spoolBatch() {
    try {
      spool_.append(batch_.data(), batch_.size());
      spooled_.store(static_cast<std::int64_t>(spool_.count() - flushed_), std::memory_order_relaxed);
    } catch (const StoreError& e) {
      lost_.fetch_add(static_cast<std::int64_t>(batch_.size()), std::memory_order_relaxed);
      if (!spool_failed_.exchange(true)) report(std::string(e.what()) + "; samples are being lost");
      setError(e.what());
    }
    batch_.clear();
  }

  // Inserts the next chunk of the spool (idempotent) and counts it stored once its commit is
  // confirmed; `flushed_` marks the confirmed prefix, so nothing is counted twice. The spool is
  // emptied when all of it is stored. One chunk per call keeps the rings drained meanwhile.
  void flushSpoolChunk() {
    if (!store_ || flushed_ >= spool_.count()) return;
    try {
      const std::vector<SampleRow> rows = spool_.read(flushed_, config_.batch_rows);
      store_->insertSamples(session_, rows.data(), rows.size());
      flushed_ += rows.size();
      stored_.fetch_add(static_cast<std::int64_t>(rows.size()), std::memory_order_relaxed);
    } catch (const StoreError& e) {
      lostStore(e);
      return;
    }
    if (flushed_ < spool_.count()) return;
    const std::size_t n = flushed_;
    try {
      spool_.clear();
      flushed_ = 0;
    } catch (const StoreError& e) {
      setError(e.what());  // all stored; the spool keeps its (flushed) records, flushed_ stays
      report(e.what());
    }
    spooled_.store(static_cast<std::int64_t>(spool_.count() - flushed_), std::memory_order_relaxed);
    report("recorder: flushed " + std::to_string(n) + " spooled samples to " + store_->url());
  }

  bool spoolPending() const { return flushed_ < spool_.count(); }

  void lostStore(const StoreError& e) {
    setError(e.what());
    report(std::string("recorder: store lost (") + kindName(e.kind()) + "): " + e.what() + "; spooling to " +
           spool_.path().string());
    store_.reset();
    next_attempt_ = Clock::now() + seconds(config_.reconnect_interval_s);
  }

  void reconnect() {
    if (Clock::now() < next_attempt_) return;
    next_attempt_ = Clock::now() + seconds(config_.reconnect_interval_s);
    try {
      store_ = connector_();
      reconnects_.fetch_add(1, std::memory_order_relaxed);
      report("recorder: reconnected to " + store_->url());
    } catch (const StoreError& e) {
      setError(e.what());
    }
  }

  // After the last sample: the spool must reach the store before the session ends.
  void finish() {
    const Clock::time_point deadline = Clock::now() + seconds(config_.drain_timeout_s);
    while (spoolPending() && Clock::now() < deadline) {
      if (!store_) reconnect();
      flushSpoolChunk();
      if (!store_) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (spoolPending())
      report("recorder: the store did not come back within " + std::to_string(config_.drain_timeout_s) + " s; " +
             std::to_string(spool_.count() - flushed_) + " samples remain unstored in " + spool_.path().string());
    spool_.removeIfEmpty();
    if (store_) {
      try {
        store_->endSession(session_, unixNow());
      } catch (const StoreError& e) {
        setError(e.what());
      }
    }
  }

  void setError(const std::string& what) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    last_error_ = what;
  }
  void report(const std::string& what) const {
    if (log_) log_(what);
  }

  const RecorderConfig& config_;
  const Id session_;
  std::vector<std::unique_ptr<Producer>>& producers_;
  std::unique_ptr<Store> store_;
  Connector connector_;
  Log log_;
  SampleSpool spool_;
  std::vector<SampleRow> batch_;
  Clock::time_point next_attempt_{};
  std::size_t flushed_ = 0;  // spool records [0, flushed_) are stored

  std::atomic<std::int64_t> stored_{0}, lost_{0}, max_queue_{0}, reconnects_{0}, spooled_{0};
  std::atomic<bool> spool_failed_{false};
  mutable std::mutex error_mutex_;
  std::string last_error_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

Recorder::Recorder(RecorderConfig config, Connector connector, Log log) : config_(std::move(config)) {
  if (!connector) connector = [url = config_.url] { return openStore(url); };
  if (config_.batch_rows == 0) config_.batch_rows = 1;
  std::unique_ptr<Store> store = connector();
  SessionInfo info = config_.session;
  if (info.name.empty()) info.name = "session";
  session_ = store->startSession(info);
  if (config_.spool_path.empty())
    config_.spool_path = std::filesystem::temp_directory_path() /
                         ("aramis-spool-" + std::to_string(::getpid()) + "-" + std::to_string(session_) + ".bin");
  for (int track : config_.tracks)
    producers_.push_back(std::unique_ptr<Producer>(new Producer(track, config_.ring_capacity)));
  writer_ =
      std::make_unique<Writer>(config_, session_, producers_, std::move(store), std::move(connector), std::move(log));
}

Recorder::~Recorder() { stop(); }

Recorder::Producer& Recorder::producer(int track) {
  for (auto& p : producers_)
    if (p->track_ == track) return *p;
  throw std::out_of_range("recorder: no producer for track " + std::to_string(track));
}

void Recorder::stop() {
  if (writer_) writer_->stop();
}

RecorderCounters Recorder::counters() const {
  RecorderCounters c;
  for (const auto& p : producers_) {
    c.generated += p->generated_.load(std::memory_order_relaxed);
    c.lost += p->lost_.load(std::memory_order_relaxed);
  }
  writer_->fill(c);
  return c;
}

const std::filesystem::path& Recorder::spoolPath() const { return writer_->spoolPath(); }

}  // namespace aramis::storage
