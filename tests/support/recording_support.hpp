#pragma once
// Random recordings for the tests of the io and storage layers: every track's samples in increasing time with
// random poses, grips and forces within the ranges of docs/formats/trajectory.md.
#include "aramis/io/trajectory_csv.hpp"
#include "test_support.hpp"

namespace aramis::test {

// rows_per_track samples on each of tracks 1..tracks, starting at a random time in [-5, 5] s, steps of
// [min_step_s, 0.01] s.
inline io::Recording randomRecording(Random& rnd, int rows_per_track, int tracks = 4, double min_step_s = 0.0005) {
  io::Recording r;
  for (int track = 1; track <= tracks; ++track) {
    double t = rnd.uniform(-5.0, 5.0);
    for (int i = 0; i < rows_per_track; ++i) {
      io::TrajectorySample s;
      t += rnd.uniform(min_step_s, 0.01);
      s.t = t;
      s.position = rnd.unitVector() * rnd.uniform(0.0, 1500.0);
      s.orientation = rnd.rotation();
      s.grip = rnd.uniform(0.0, 1.0) < 0.5 ? 0.0 : 1.0;
      s.force = rnd.unitVector() * rnd.uniform(0.0, 8.0);
      r.tracks[track].push_back(s);
    }
  }
  return r;
}

}  // namespace aramis::test
