#pragma once
// What the skill verbs share (skill_command.cpp, skill_evaluate_command.cpp): reading a demonstration, opening
// the knowledge base, the virtual-obstacle back end, printing a JSON line.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/osmesa/vobs_osmesa.hpp"
#include "aramis/skill/instantiation.hpp"
#include "aramis/storage/store.hpp"
#include "cli.hpp"

namespace aramis::cli {

void printJson(const nlohmann::ordered_json& j);
// Format 1; a malformed file is a UsageError naming file and line.
io::Recording readDemo(const std::string& file);
// A malformed URL is a UsageError naming --db.
std::unique_ptr<storage::Store> openDb(const std::string& url);
// --backend cpu (default, `threads` workers) or osmesa (the context is kept in `gl`).
skill::VobsBackend vobsBackend(const Args& args, std::unique_ptr<osmesa::OsmesaVobs>& gl, int threads);
// The task's combined knowledge; a UsageError naming --db when it holds no demonstration of the task.
nlohmann::json taskKnowledge(storage::Store& store, const skill::Task& task);

int skillPlace(const Args& args);
int skillEvaluate(const Args& args);

}  // namespace aramis::cli
