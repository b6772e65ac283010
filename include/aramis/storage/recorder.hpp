#pragma once
// The recorder of thesis 3.4.1: everything the online mode produces (poses,
// joints, forces, pedal and switch states, the current-activity annotation) is
// written to the store without ever blocking a real-time loop.
//
// Each producing thread (one per track) owns a Producer and pushes samples into
// its own lock-free bounded SPSC ring (wait-free, no allocation, no lock, no
// system call). One writer thread drains the rings, batches the samples into
// transactions and inserts them. While the store is unreachable it appends
// each batch to a local spool file (fsync'd per batch) and reconnects; when the
// store is back it flushes the spool, then goes on live. Inserts are
// idempotent ((session, track, seq) is unique), so a batch whose commit
// acknowledgement was lost is simply written again: at the end every sample is
// stored exactly once. A sample is lost only when its ring is full (the writer
// fell behind by a whole ring) or when the spool cannot be written (disk full);
// both are counted and reported, never silent. docs/storage.md.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "aramis/concurrency/spsc_ring.hpp"
#include "aramis/storage/store.hpp"

namespace aramis::storage {

struct RecorderConfig {
  std::string url;                      // store URL (docs/formats/database.md)
  SessionInfo session;                  // the session row written at start
  std::vector<int> tracks{1, 2, 3, 4};  // one producer per track
  std::size_t ring_capacity = 32768;    // samples per producer ring (32 s at 1 kHz)
  std::size_t batch_rows = 2000;        // most samples per transaction
  double flush_interval_s = 0.05;       // a partial batch is written at least this often
  double reconnect_interval_s = 0.2;    // between attempts while the store is unreachable
  std::filesystem::path spool_path;     // empty: <tmp>/aramis-spool-<pid>-<session>.bin
  double drain_timeout_s = 120.0;       // stop(): how long to wait for an unreachable store
};

struct RecorderCounters {
  std::int64_t generated = 0;   // samples pushed by the producers
  std::int64_t stored = 0;      // samples whose insert committed (each counted once)
  std::int64_t lost = 0;        // ring full, or spool not writable
  std::int64_t max_queue = 0;   // most samples waiting in the rings at once (seen by the writer)
  std::int64_t reconnects = 0;  // successful reconnections after a lost store
  std::int64_t spooled = 0;     // samples in the spool now (waiting for the store)
  bool spool_failed = false;    // the spool could not be written (e.g. disk full)
  std::string last_error;       // the last store or spool error (masked URL), empty if none
};

class Recorder {
 public:
  using Connector = std::function<std::unique_ptr<Store>()>;
  using Log = std::function<void(const std::string&)>;

  // Opens the store (through `connector`, default openStore(config.url)), writes the
  // session row and starts the writer. Throws StoreError when the store cannot be
  // opened now: a recording starts only against a reachable store.
  explicit Recorder(RecorderConfig config, Connector connector = {}, Log log = {});
  ~Recorder();  // stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // The hand-off of one producing thread. push() is wait-free and never blocks:
  // it numbers the sample (seq), sets its track and queues it, or counts it lost.
  class Producer {
   public:
    bool push(SampleRow sample) noexcept;
    int track() const { return track_; }

   private:
    friend class Recorder;
    Producer(int track, std::size_t capacity) : track_(track), ring_(capacity) {}
    int track_;
    std::int64_t next_seq_ = 0;  // producer thread only
    concurrency::SpscRing<SampleRow> ring_;
    std::atomic<std::int64_t> generated_{0};  // written by the producer only
    std::atomic<std::int64_t> lost_{0};       // written by the producer only
  };

  Producer& producer(int track);  // throws std::out_of_range for a track not configured
  Id session() const { return session_; }

  // Waits for the writer to store everything pushed so far (flushing the spool once
  // the store is back, at most drain_timeout_s), ends the session, joins the writer.
  // Call it after the producers have stopped pushing. Idempotent.
  void stop();

  RecorderCounters counters() const;
  const std::filesystem::path& spoolPath() const;

 private:
  class Writer;
  RecorderConfig config_;
  Id session_ = 0;
  std::vector<std::unique_ptr<Producer>> producers_;
  std::unique_ptr<Writer> writer_;
};

}  // namespace aramis::storage
