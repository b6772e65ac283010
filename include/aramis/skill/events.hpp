#pragma once
// Event detection and smoothing (thesis 5.7.1). Every track is first brought onto a
// uniform time grid with a Gaussian low-pass (time-based, so any sampling rate from
// 30 Hz to 1 kHz gives the same signal and 8-12 Hz tremor is suppressed); events are
// then found in time and distance units: movement clusters, gripper changes and
// turning points. The leading and trailing idle chunks are cut (TrackSpan).
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/skill/task.hpp"

namespace aramis::skill {

// One track on a uniform grid (the CSV's own time base).
struct Signal {
  int track = 0;
  double dt = 0.01;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;     // low-passed tip position, mm
  std::vector<Eigen::Quaterniond> q;  // orientation of frame V (nearest raw sample)
  std::vector<int> grip;              // 0 open, 1 closed
  std::vector<Eigen::Vector3d> f;     // low-passed force, N

  std::size_t size() const { return t.size(); }
  std::size_t index(double time) const;  // nearest grid index
  Eigen::Vector3d positionAt(double time) const;
};

Signal resampleTrack(int track, const std::vector<io::TrajectorySample>& samples, const Thresholds& th);

struct Event {
  EventType type = EventType::kNone;
  double t = 0.0;         // the event instant (clusters: arrival, when the tip comes to rest)
  double t_leave = 0.0;   // clusters: when the tip moves on; else = t
  double weakness = 0.0;  // clusters: 0 a rest at every scale, 1 found only at cluster_radius_mm (slow motion)
  std::string str() const;
};

// Movement clusters, over-detected on purpose (thesis 5.8: sensitivity first). Windows of
// cluster_min_s whose points lie within a radius of their reference point (the window's
// centroid or its first sample, Thresholds::cluster_reference) are marked at the radii
// cluster_radius_mm / 2^k, k = 0 .. cluster_levels - 1; marked windows merge into stretches.
// At 1.5 mm a slow motion (up to 2r / cluster_min_s = 15 mm/s) is one long stretch that
// swallows the real stops inside it; at the finer radii it falls apart into the rests. The
// events are the leaves of that nesting: every stretch that holds no finer one, with
// `weakness` k-from-the-finest over levels - 1, so a real rest weighs 0 and a slowly
// moving stretch 1. The search (decomposition.hpp) lets the tasklet patterns decide.
std::vector<Event> movementClusters(const Signal& s, const Thresholds& th);
// The thesis' single-radius rule (stretches of windows within cluster_radius_mm of the
// reference point, merged): the greedy scan's events and the idle chunks.
std::vector<Event> plainClusters(const Signal& s, const Thresholds& th, double radius_mm);
// The departure out of each movement cluster (its t_leave): where the tip moves on after a pause.
std::vector<Event> departures(const std::vector<Event>& clusters);
std::vector<Event> gripChanges(const Signal& s);
// Extrema of the angle between consecutive displacement vectors (arc-length steps of
// turn_step_mm) and `up`: >= turn_runs ascents then descents (or the reverse), with at
// most turn_disturbances disturbances in each run.
std::vector<Event> turningPoints(const Signal& s, const Eigen::Vector3d& up, const Thresholds& th);

// The part of a track that belongs to the task: from the departure out of the idle
// chunk in which the initial condition first holds, to the arrival in the trailing idle chunk.
struct TrackSpan {
  double t0 = 0.0, t1 = 0.0;
};

// The task frame of docs/skill.md "The shipped knot task": origin at the first learned track's start, x towards
// the second learned track's start, y orthogonalised towards basis up (+y, Coin).
Eigen::Isometry3d taskFrame(const Eigen::Vector3d& first, const Eigen::Vector3d& second);

// Everything decomposition needs about a demonstration.
struct Prepared {
  std::map<int, Signal> signals;
  std::map<int, TrackSpan> spans;
  std::map<int, std::vector<Event>> events;  // per track, sorted by t, inside the span
  // Tracks with a lead-in (task.md "Lead-in") that start outside their initial grip state: from
  // the departure out of the recording's first rest to the gripper's first change into the state.
  std::map<int, TrackSpan> lead_ins;
  Eigen::Isometry3d basis_T_task = Eigen::Isometry3d::Identity();
  double condition_t = 0.0;  // when the initial condition first holds
};

// Resamples the learned tracks, checks the initial condition, cuts the idle chunks and
// detects the events. A demonstration that fails here gets `reason` set (track named).
struct PrepareResult {
  Prepared prepared;
  std::string reason;  // empty: ok
};
PrepareResult prepare(const Task& task, const io::Recording& recording);

// Spline approximation that keeps the event points: a Catmull-Rom spline through knots
// every `knot_spacing_s` plus the given event instants (exact interpolation points),
// sampled at n points evenly in time over [t0, t1].
std::vector<Eigen::Vector3d> smoothPath(const Signal& s, double t0, double t1, const std::vector<double>& keep, int n,
                                        double knot_spacing_s = 0.1);

}  // namespace aramis::skill
