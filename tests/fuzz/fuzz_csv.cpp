// The CSV readers: format-1 trajectories, master-console scripts, JIGSAWS kinematics, study measures (read and
// their statistics computed and written as JSON). Anything but a CsvError escaping is a finding.
#include <cstddef>
#include <cstdint>

#include "aramis/io/csv.hpp"
#include "aramis/io/master_script.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/skill/jigsaws.hpp"
#include "aramis/study/measures.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& file = aramis::fuzz::writeInput(data, size, ".csv");
  try {
    (void)aramis::io::readTrajectoryCsv(file);
  } catch (const aramis::io::CsvError&) {
  }
  try {
    (void)aramis::io::readMasterScript(file);
  } catch (const aramis::io::CsvError&) {
  }
  try {
    (void)aramis::skill::importJigsaws(file, aramis::skill::JigsawsOptions{});
  } catch (const aramis::io::CsvError&) {
  } catch (const aramis::model::ConfigError&) {
  }
  try {
    (void)aramis::study::studyStats(aramis::study::readMeasuresCsv(file)).dump();
  } catch (const aramis::io::CsvError&) {
  }
  return 0;
}
