// Sustained sample-insert throughput of the store (docs/storage.md): batched
// (one multi-row transaction per batch, as the recorder writes) against
// row-by-row (one transaction per sample), into MariaDB and SQLite, in one
// binary. Items are samples, so Google Benchmark's items_per_second is
// samples/s. MariaDB: the server of the ctest fixture (ARAMIS_TEST_MARIADB_ENV
// file), or, run standalone, a private server this binary starts with
// tests/storage/mariadb_server.sh and stops at exit.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "aramis/storage/store.hpp"
#include "bench_support.hpp"

using namespace aramis::storage;

namespace {

std::map<std::string, std::string> readEnv(const std::string& file) {
  std::map<std::string, std::string> m;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (const auto eq = line.find('='); eq != std::string::npos) m[line.substr(0, eq)] = line.substr(eq + 1);
  return m;
}

// The MariaDB URL, starting a private server if no fixture runs.
class MariadbServer {
 public:
  MariadbServer() {
    std::string env = ARAMIS_TEST_MARIADB_ENV;
    if (!std::filesystem::exists(env)) {
      own_dir_ = std::filesystem::temp_directory_path() / ("aramis_bench_mariadb_" + std::to_string(getpid()));
      const std::string cmd = std::string(ARAMIS_MARIADB_SCRIPT) + " start " + own_dir_.string() + " >&2";
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("could not start a MariaDB server for the benchmark");
      env = (own_dir_ / "env").string();
    }
    const auto e = readEnv(env);
    pid_file_ = e.at("ARAMIS_TEST_MARIADB_DIR") + "/mariadbd.pid";
    url_ = "mysql://" + e.at("ARAMIS_TEST_MARIADB_USER") + ":" + e.at("ARAMIS_TEST_MARIADB_PASSWORD") +
           "@127.0.0.1:" + e.at("ARAMIS_TEST_MARIADB_PORT") + "/aramis_test";
  }
  ~MariadbServer() {
    if (!own_dir_.empty()) {
      const std::string cmd = std::string(ARAMIS_MARIADB_SCRIPT) + " stop " + own_dir_.string() + " >&2";
      [[maybe_unused]] const int rc = std::system(cmd.c_str());
    }
  }
  MariadbServer(const MariadbServer&) = delete;
  MariadbServer& operator=(const MariadbServer&) = delete;
  const std::string& url() const { return url_; }

  // CPU seconds (user + system) the server process has used so far, from /proc; -1 if unknown.
  double serverCpuSeconds() const {
    std::ifstream pid_in(pid_file_);
    long pid = 0;
    if (!(pid_in >> pid)) return -1;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string text;
    std::getline(stat, text);
    const auto close = text.rfind(')');
    if (close == std::string::npos) return -1;
    std::istringstream fields(text.substr(close + 2));
    std::string f;
    double utime = 0, stime = 0;
    for (int i = 3; i <= 15 && fields >> f; ++i) {  // fields 14 and 15: utime, stime (clock ticks)
      if (i == 14) utime = std::stod(f);
      if (i == 15) stime = std::stod(f);
    }
    return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
  }

 private:
  std::filesystem::path own_dir_;
  std::string url_;
  std::string pid_file_;
};

MariadbServer& mariadb() {
  static MariadbServer server;
  return server;
}

const std::string& mariadbUrl() { return mariadb().url(); }

// Adds server_cpu_us (server CPU time per sample, load-independent unlike wall time) for MariaDB runs.
class ServerCpu {
 public:
  explicit ServerCpu(bool on) : on_(on), start_(on ? mariadb().serverCpuSeconds() : 0.0) {}
  void report(benchmark::State& state, std::int64_t samples) const {
    if (!on_ || start_ < 0 || samples == 0) return;
    state.counters["server_cpu_us"] = (mariadb().serverCpuSeconds() - start_) * 1e6 / static_cast<double>(samples);
  }

 private:
  bool on_;
  double start_;
};

std::string sqliteUrl() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("aramis_bench_" + std::to_string(getpid()) + ".db")).string();
  return "sqlite:" + path;
}

SampleRow sample(int track, std::int64_t seq) {
  SampleRow s;
  s.track = track;
  s.seq = seq;
  s.t = static_cast<double>(seq) * 1e-3;
  for (int i = 0; i < 7; ++i) s.pose[i] = 0.25 * i + s.t;
  s.has_joints = true;
  for (int i = 0; i < 6; ++i) s.joints[i] = 0.1 * i - s.t;
  s.grip = static_cast<double>(seq % 2);
  s.force[0] = 0.5;
  s.activity = 3;
  return s;
}

// Fills `rows` with the next fresh samples of 4 tracks (new keys: nothing is skipped as a duplicate).
void nextBatch(std::vector<SampleRow>& rows, std::int64_t& seq) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i] = sample(1 + static_cast<int>(i % 4), seq);
    if (i % 4 == 3) ++seq;
  }
}

void insertBatched(benchmark::State& state, const std::string& url) {
  auto store = openStore(url);
  const Id session = store->startSession({0, "bench-batched", "default", "bench", "", 0, {}, 0});
  std::vector<SampleRow> rows(static_cast<std::size_t>(state.range(0)));
  std::int64_t seq = 0;
  const ServerCpu cpu(url.rfind("mysql:", 0) == 0);
  for (auto _ : state) {
    state.PauseTiming();
    nextBatch(rows, seq);
    state.ResumeTiming();
    store->insertSamples(session, rows.data(), rows.size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  cpu.report(state, state.iterations() * state.range(0));
}

void insertRowByRow(benchmark::State& state, const std::string& url) {
  auto store = openStore(url);
  const Id session = store->startSession({0, "bench-row-by-row", "default", "bench", "", 0, {}, 0});
  std::int64_t seq = 0;
  const ServerCpu cpu(url.rfind("mysql:", 0) == 0);
  for (auto _ : state) {
    const SampleRow row = sample(1, seq++);
    store->insertSamples(session, &row, 1);  // one statement and one commit per sample
  }
  state.SetItemsProcessed(state.iterations());
  cpu.report(state, state.iterations());
}

void BM_MariadbInsertBatched(benchmark::State& s) { insertBatched(s, mariadbUrl()); }
void BM_MariadbInsertRowByRow(benchmark::State& s) { insertRowByRow(s, mariadbUrl()); }
void BM_SqliteInsertBatched(benchmark::State& s) { insertBatched(s, sqliteUrl()); }
void BM_SqliteInsertRowByRow(benchmark::State& s) { insertRowByRow(s, sqliteUrl()); }

}  // namespace

BENCHMARK(BM_MariadbInsertBatched)
    ->Arg(200)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_MariadbInsertRowByRow)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime()
    ->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_SqliteInsertBatched)
    ->Arg(200)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_SqliteInsertRowByRow)->Unit(benchmark::kMicrosecond)->UseRealTime()->Apply(aramis::bench::withPercentiles);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(sqliteUrl().substr(7) + suffix);
  return 0;
}
