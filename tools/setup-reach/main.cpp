// setup-reach: how much of the required surgical workspace a set-up reaches,
// per track, and (with --search) a grid search for a track's gantry mounting.
//   setup-reach [--setup NAME] [--samples N] [--search TRACK]
#include <cstdlib>
#include <iostream>
#include <string>

#include "aramis/io/command_line.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/model/workspace_reach.hpp"

using namespace aramis;

namespace {

model::WorkspaceReach evaluate(const model::Track& track, const kinematics::Vector3& situs, int samples) {
  return model::measureReach(track, {situs, 60.0, kinematics::deg2rad(40.0)}, samples, 7);
}

void search(model::SetUp& setup, int id, int samples) {
  model::Track* track = nullptr;
  for (model::Track& t : setup.tracks)
    if (t.id == id) track = &t;
  if (!track) throw model::ConfigError("no track " + std::to_string(id));
  const kinematics::Vector3 start = track->mounting.basis_T_mount.translation();
  int best = -1;
  kinematics::Vector3 best_pos = start;
  for (double dx = -400; dx <= 400; dx += 100)
    for (double dy = -300; dy <= 300; dy += 100)
      for (double dz = -400; dz <= 400; dz += 100) {
        track->mounting.basis_T_mount.translation() = start + kinematics::Vector3(dx, dy, dz);
        const model::WorkspaceReach r = evaluate(*track, setup.situs_center_mm, samples);
        if (r.solved > best) {
          best = r.solved;
          best_pos = track->mounting.basis_T_mount.translation();
          std::cout << "  " << best_pos.transpose() << ": " << r.solved << "/" << r.samples << "\n";
        }
      }
  std::cout << "track " << id << " best mount " << best_pos.transpose() << " reaches " << best << "/" << samples
            << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage = "usage: setup-reach [--setup NAME] [--samples N] [--search TRACK]\n";
  std::string setup_name = "default";
  int samples = 2000, search_track = 0;
  try {
    const io::CommandLine cl(io::CommandLine::arguments(argc, argv), {"setup", "samples", "search"});
    if (cl.help()) {
      std::cout << kUsage;
      return 0;
    }
    cl.noPositional();
    setup_name = cl.value("setup", setup_name);
    samples = static_cast<int>(cl.integer("samples", samples, 1, 10000000));
    search_track = static_cast<int>(cl.integer("search", search_track, 1, 100));
  } catch (const io::UsageError& e) {
    std::cerr << "setup-reach: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    model::SetUp setup = model::SetUp::loadNamed(setup_name);
    if (search_track) {
      search(setup, search_track, samples);
      return 0;
    }
    for (const model::Track& t : setup.tracks) {
      const model::WorkspaceReach r = evaluate(t, setup.situs_center_mm, samples);
      std::cout << "track " << t.id << " (" << t.name << "): " << r.solved << "/" << r.samples
                << (r.first_failure.empty() ? "" : "  first failure: " + r.first_failure) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "setup-reach: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
