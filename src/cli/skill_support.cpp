// What the skill verbs share (skill_support.hpp).
#include "skill_support.hpp"

#include <cstdio>

#include "aramis/io/csv.hpp"
#include "aramis/skill/knowledge_base.hpp"

namespace aramis::cli {

void printJson(const nlohmann::ordered_json& j) { std::printf("%s\n", j.dump().c_str()); }

io::Recording readDemo(const std::string& file) {
  try {
    return io::readTrajectoryCsv(file);
  } catch (const io::CsvError& e) {
    throw UsageError(e.what());
  }
}

std::unique_ptr<storage::Store> openDb(const std::string& url) {
  try {
    return storage::openStore(url);
  } catch (const storage::StoreError& e) {
    if (e.kind() == storage::StoreError::Kind::kBadUrl) throw UsageError(std::string("--db: ") + e.what());
    throw;
  }
}

skill::VobsBackend vobsBackend(const Args& args, std::unique_ptr<osmesa::OsmesaVobs>& gl, int threads) {
  const std::string backend = args.get("backend").value_or("cpu");
  if (backend == "cpu") return skill::cpuVobsBackend(threads);  // apply.threads workers, kept for every map
  if (backend != "osmesa") throw UsageError("--backend must be cpu or osmesa, got '" + backend + "'");
  gl = std::make_unique<osmesa::OsmesaVobs>();
  osmesa::OsmesaVobs* ctx = gl.get();
  return [ctx](const fluid::VirtualObstacleProblem& p) { return ctx->compute(p); };
}

nlohmann::json taskKnowledge(storage::Store& store, const skill::Task& task) {
  skill::KnowledgeBase kb(store);
  nlohmann::json knowledge = kb.knowledge(task);
  if (knowledge.value("demonstrations", 0) == 0)
    throw UsageError("--db: the knowledge base holds no demonstrations of task '" + task.name + "'");
  return knowledge;
}

}  // namespace aramis::cli
