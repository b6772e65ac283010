// aramis-cli db (docs/storage.md "aramis-cli db"): import and export of format-1 trajectories,
// listings of the store, and record-bench, which drives the real recorder with
// synthetic samples at the online mode's rates.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "aramis/io/csv.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/storage/recorder.hpp"
#include "aramis/storage/store.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

using json = nlohmann::ordered_json;
using storage::StoreError;

void printJson(const json& j) { std::printf("%s\n", j.dump().c_str()); }

std::string dbUrl(const Args& args) { return args.require("db"); }

int runImport(const Args& args) {
  if (args.positional().size() != 2)
    throw UsageError("db import needs exactly one CSV file (db import --db URL DEMO.csv)");
  const std::string file = args.positional()[1];
  io::Recording recording;
  try {
    recording = io::readTrajectoryCsv(file);
  } catch (const io::CsvError& e) {
    throw UsageError(std::string(e.what()) + " (nothing imported)");
  }
  const std::string name = args.get("name").value_or(std::filesystem::path(file).stem().string());
  auto store = storage::openStore(dbUrl(args));
  const storage::Id id = store->importTrajectory(name, recording);
  printJson({{"trajectory", id}, {"rows", recording.rowCount()}});
  return kExitOk;
}

// The annotation channels of a sample that comment lines carry (they change rarely; format 1 has no column).
struct Channel {
  const char* name;
  long long (*of)(const storage::SampleRow&);
};
const Channel kChannels[] = {
    {"activity", [](const storage::SampleRow& s) { return static_cast<long long>(s.activity); }},
    {"pedals", [](const storage::SampleRow& s) { return static_cast<long long>(s.pedals); }},
    {"switches", [](const storage::SampleRow& s) { return static_cast<long long>(s.switches); }},
};

std::string sessionComment(const storage::SessionInfo& s) {
  json meta = {{"name", s.name},
               {"setup", s.setup},
               {"program", s.program},
               {"operator", s.operator_name},
               {"started", s.started},
               {"ended", s.ended ? json(*s.ended) : json(nullptr)},
               {"tags", json::parse(s.tags_json)}};
  return "# aramis session " + std::to_string(s.id) + ": " + meta.dump() + "\n";
}

// One comment line per change of each annotation channel (and its first value), then one per event.
std::string annotationComments(const std::map<int, std::vector<storage::SampleRow>>& samples,
                               const std::vector<storage::EventRecord>& events) {
  std::string text;
  for (const Channel& c : kChannels)
    for (const auto& [track, rows] : samples)
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (i == 0 || c.of(rows[i]) != c.of(rows[i - 1]))
          text += std::string("# ") + c.name + " track=" + std::to_string(track) + " t=" + io::formatNumber(rows[i].t) +
                  " value=" + std::to_string(c.of(rows[i])) + "\n";
  for (const storage::EventRecord& e : events)
    text += "# event track=" + std::to_string(e.track) + " t=" + io::formatNumber(e.t) + " kind=" + e.kind +
            " data=" + e.data_json + "\n";
  return text;
}

io::TrajectorySample formatOneSample(const storage::SampleRow& s) {
  io::TrajectorySample out;
  out.t = s.t;
  out.position = {s.pose[0], s.pose[1], s.pose[2]};
  out.orientation = kinematics::Quaternion(s.pose[3], s.pose[4], s.pose[5], s.pose[6]);
  out.grip = s.grip;
  out.force = {s.force[0], s.force[1], s.force[2]};
  return out;
}

// db export --session: every recorded sample in format 1 (t since the session start), the session and its
// annotations (activity, pedals, switches, events) as comment lines that readers skip (docs/storage.md).
int runExportSession(const Args& args) {
  const long long id = args.integer("session", 0, 1, std::numeric_limits<storage::Id>::max());
  const std::string out = args.require("out");
  auto store = storage::openStore(dbUrl(args));
  const std::vector<storage::SessionInfo> sessions = store->listSessions();
  const auto session = std::find_if(sessions.begin(), sessions.end(), [&](const auto& s) { return s.id == id; });
  if (session == sessions.end()) throw UsageError("--session " + std::to_string(id) + ": no such session in the store");
  std::map<int, std::vector<storage::SampleRow>> samples;
  io::Recording recording;
  for (int track = 1; track <= 16; ++track) {  // the recorder's tracks (record-bench: up to 16)
    std::vector<storage::SampleRow> rows = store->loadSamples(session->id, track);
    if (rows.empty()) continue;
    if (track > io::kMaxTrack)
      throw UsageError("--session " + std::to_string(id) + ": track " + std::to_string(track) +
                       " has samples, and format 1 has tracks 1..4 only (nothing written)");
    for (const storage::SampleRow& s : rows) recording.tracks[track].push_back(formatOneSample(s));
    samples.emplace(track, std::move(rows));
  }
  io::AtomicFile file(out);
  const std::string comments = sessionComment(*session) + annotationComments(samples, store->loadEvents(session->id));
  if (std::fputs(comments.c_str(), file.handle()) < 0 || !io::writeTrajectoryCsv(file.handle(), recording))
    throw io::OutputError(out + ": write failed");
  file.commit();
  printJson({{"session", session->id}, {"rows", recording.rowCount()}, {"out", out}});
  return kExitOk;
}

int runExport(const Args& args) {
  if (args.get("session") && args.get("trajectory")) throw UsageError("db export: --trajectory or --session, not both");
  if (args.get("session")) return runExportSession(args);
  if (!args.get("trajectory")) throw UsageError("db export needs --trajectory ID or --session ID (a positive integer)");
  const long long id = args.integer("trajectory", 0, 1, std::numeric_limits<storage::Id>::max());
  const std::string out = args.require("out");
  auto store = storage::openStore(dbUrl(args));
  const io::Recording recording = store->loadTrajectory(static_cast<storage::Id>(id));
  io::writeTrajectoryCsv(out, recording);
  printJson({{"trajectory", static_cast<storage::Id>(id)}, {"rows", recording.rowCount()}, {"out", out}});
  return kExitOk;
}

int runList(const Args& args) {
  if (args.positional().size() != 2) throw UsageError("db list needs one of: sessions, trajectories, knowledge, plans");
  const std::string what = args.positional()[1];
  auto store = storage::openStore(dbUrl(args));
  json items = json::array();
  if (what == "sessions") {
    for (const auto& s : store->listSessions())
      items.push_back({{"id", s.id},
                       {"name", s.name},
                       {"setup", s.setup},
                       {"program", s.program},
                       {"operator", s.operator_name},
                       {"started", s.started},
                       {"ended", s.ended ? json(*s.ended) : json(nullptr)},
                       {"samples", s.samples},
                       {"tags", json::parse(s.tags_json)}});
  } else if (what == "trajectories") {
    for (const auto& t : store->listTrajectories())
      items.push_back({{"id", t.id}, {"name", t.name}, {"rows", t.rows}, {"created", t.created}});
  } else if (what == "knowledge") {
    for (const auto& k : store->listKnowledge())
      items.push_back({{"demonstration", k.demonstration_id},
                       {"trajectory", k.trajectory_id},
                       {"task", k.task_name},
                       {"accepted", k.accepted},
                       {"primitives", k.primitives}});
  } else if (what == "plans") {
    for (const auto& p : store->listKeyframePlans())
      items.push_back({{"id", p.id}, {"name", p.name}, {"track", p.track}});
  } else {
    throw UsageError("db list: unknown listing '" + what + "' (sessions, trajectories, knowledge or plans)");
  }
  printJson({{what, items}});
  return kExitOk;
}

// What a teleoperated track produces each cycle: a tip on a slow circle, joints,
// grip, a force, pedal and switch states and the current-activity annotation.
storage::SampleRow syntheticSample(int track, std::int64_t i, double rate) {
  storage::SampleRow s;
  const double t = static_cast<double>(i) / rate;
  const double a = 0.5 * t + track;
  s.t = t;
  s.pose[0] = 40.0 * std::cos(a);
  s.pose[1] = 120.0 + 5.0 * track;
  s.pose[2] = 40.0 * std::sin(a);
  s.pose[3] = std::cos(0.5 * a);
  s.pose[4] = std::sin(0.5 * a);
  s.has_joints = true;
  for (int k = 0; k < 6; ++k) s.joints[k] = 0.3 * std::sin(a + k);
  s.grip = std::fmod(t, 4.0) < 2.0 ? 0.0 : 1.0;
  s.force[1] = 0.5 * std::sin(3.0 * t);
  s.pedals = (i / 500) % 2 == 0 ? 0U : 1U;
  s.switches = static_cast<std::uint32_t>(track);
  s.activity = static_cast<std::int32_t>(t / 10.0);
  return s;
}

// Fails unless `path` can be created or appended to; leaves no file behind that was not there.
void probeWritable(const std::string& path) {
  std::error_code ec;
  const bool existed = std::filesystem::exists(path, ec);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
  if (fd < 0) throw UsageError("--spool " + path + ": cannot be written (" + std::strerror(errno) + ")");
  ::close(fd);
  if (!existed) ::unlink(path.c_str());
}

int runRecordBench(const Args& args) {
  const double rate = args.number("rate", 1000);
  const double tracks = args.number("tracks", 4);
  const double seconds = args.number("seconds", 10);
  if (rate < 1 || rate > 20000) throw UsageError("--rate must be between 1 and 20000 Hz");
  if (tracks < 1 || tracks > 16 || tracks != std::floor(tracks)) throw UsageError("--tracks must be 1 to 16");
  if (seconds <= 0 || seconds > 86400) throw UsageError("--seconds must be positive (at most 86400)");
  // A spool over RLIMIT_FSIZE must fail with EFBIG (reported), not kill the process.
  std::signal(SIGXFSZ, SIG_IGN);

  storage::RecorderConfig config;
  config.url = dbUrl(args);
  config.session = {0, args.get("name").value_or("record-bench"), "default", "record-bench", "", 0, {}, 0};
  config.tracks.clear();
  for (int k = 1; k <= static_cast<int>(tracks); ++k) config.tracks.push_back(k);
  config.batch_rows = static_cast<std::size_t>(args.integer("batch", 2000, 1, 1000000));
  config.drain_timeout_s = args.numberIn("drain-timeout", 120, 0.0, 86400.0);
  if (const auto spool = args.get("spool")) {
    config.spool_path = *spool;
    probeWritable(*spool);  // now, not when the store first goes down
  }

  storage::Recorder recorder(config, {}, [](const std::string& line) { std::cerr << "aramis-cli: " << line << "\n"; });
  const auto per_track = static_cast<std::int64_t>(std::llround(rate * seconds));
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> producers;
  for (int track : config.tracks)
    producers.emplace_back([&recorder, track, per_track, rate, start] {
      storage::Recorder::Producer& p = recorder.producer(track);
      for (std::int64_t i = 0; i < per_track; ++i) {
        std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>(static_cast<double>(i) / rate)));
        p.push(syntheticSample(track, i, rate));
      }
    });
  for (auto& t : producers) t.join();
  recorder.stop();
  const storage::RecorderCounters c = recorder.counters();
  printJson({{"generated", c.generated},
             {"stored", c.stored},
             {"lost", c.generated - c.stored},
             {"max_queue", c.max_queue},
             {"reconnects", c.reconnects},
             {"session", recorder.session()}});
  if (c.generated == c.stored) return kExitOk;
  std::cerr << "aramis-cli: db record-bench: " << (c.generated - c.stored) << " samples not stored"
            << (c.spool_failed ? " (the spool could not be written: " + c.last_error + ")"
                : c.spooled > 0
                    ? " (the store did not come back; they remain in the spool " + recorder.spoolPath().string() + ")"
                    : " (the writer fell behind the rings)")
            << "\n";
  return kExitLinkLost;
}

int runDb(const Args& args) {
  if (args.positional().empty()) throw UsageError("db needs a subcommand: import, export, list or record-bench");
  const std::string& sub = args.positional()[0];
  if (sub == "import") return runImport(args);
  if (sub == "export") return runExport(args);
  if (sub == "list") return runList(args);
  if (sub == "record-bench") return runRecordBench(args);
  throw UsageError("db: unknown subcommand '" + sub + "' (import, export, list or record-bench)");
}

}  // namespace

int storeExitCode(const StoreError& e) {
  switch (e.kind()) {
    case StoreError::Kind::kUnreachable: return kExitLinkLost;
    default: return kExitBadInput;  // the URL, the credentials, the schema, the store file or the data is wrong
  }
}

Command dbCommand() {
  return {
      "db",
      "recording and knowledge-base store: import, export, list, record-bench",
      "usage: aramis-cli db import --db URL DEMO.csv [--name NAME]\n"
      "       aramis-cli db export --db URL --trajectory ID|--session ID --out OUT.csv\n"
      "       aramis-cli db list --db URL sessions|trajectories|knowledge|plans\n"
      "       aramis-cli db record-bench --db URL --rate HZ --tracks N --seconds S\n"
      "                                  [--spool FILE] [--batch ROWS] [--drain-timeout S] [--name NAME]\n\n"
      "URL: sqlite:PATH or mysql://USER[:PASSWORD]@HOST[:PORT]/DATABASE (password also from\n"
      "ARAMIS_DB_PASSWORD; never printed). The schema is created or migrated on open.\n"
      "import: reads a format-1 CSV whole (malformed: exit 2, nothing imported), stores it in one\n"
      "  transaction, prints {\"trajectory\":ID,\"rows\":N}. NAME defaults to the file's stem.\n"
      "export: writes the trajectory back in format 1 (atomically), prints {\"trajectory\":ID,\"rows\":N,...}.\n"
      "  --session: every recorded sample of the session in format 1 (t since its start, forces as recorded),\n"
      "  the session and its annotations (activity, pedals, switches, events) as '#' comment lines; prints\n"
      "  {\"session\":ID,\"rows\":N,\"out\":...}.\n"
      "list: one JSON object with the listing.\n"
      "record-bench: drives the real recorder with N synthetic 1-kHz-style tracks for S seconds, keeps\n"
      "  going while the server is down (local spool, reconnects), prints\n"
      "  {\"generated\":G,\"stored\":K,\"lost\":G-K,\"max_queue\":Q,\"reconnects\":R,\"session\":ID}; exit 0 when\n"
      "  nothing was lost, 5 otherwise (the reason on stderr).\n"
      "Exit codes: 2 bad arguments, input, URL, credentials or schema; 5 server unreachable.\n",
      {"db", "name", "trajectory", "session", "out", "rate", "tracks", "seconds", "spool", "batch", "drain-timeout"},
      {},
      runDb};
}

}  // namespace aramis::cli
