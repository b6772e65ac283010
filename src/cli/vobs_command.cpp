// aramis-cli vobs (docs/cli.md "vobs"): the virtual-obstacle map of a fluid grid (thesis 5.7.5) by the CPU
// reference or the GLSL pass on OSMesa; MAP.pgm of the samples, the cell summary on stdout.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "aramis/fluid/virtual_obstacles.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/model/scene.hpp"
#include "aramis/osmesa/vobs_osmesa.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

int positiveInt(const Args& args, const std::string& name, int fallback, int max) {
  const std::optional<std::string> text = args.get(name);
  if (!text) return fallback;
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text->size() || v < 1 || v > max)
    throw UsageError("--" + name + " must be an integer from 1 to " + std::to_string(max) + ", got '" + *text + "'");
  return v;
}

// Binary PGM (P5), maxval 255: row r of the file is sample row b = r (along V, starting at the V-minimum
// edge), column c is sample column a = c (along U).
void writePgm(const std::string& file, const fluid::SampleMap& samples, int n) {
  io::AtomicFile out(file);
  std::fprintf(out.handle(), "P5\n%d %d\n255\n", n, n);
  std::vector<unsigned char> row(static_cast<std::size_t>(n));
  for (int b = 0; b < n; ++b) {
    for (int a = 0; a < n; ++a)
      row[static_cast<std::size_t>(a)] =
          samples[static_cast<std::size_t>(b) * static_cast<std::size_t>(n) + static_cast<std::size_t>(a)] ? 255 : 0;
    std::fwrite(row.data(), 1, row.size(), out.handle());
  }
  out.commit();
}

int runVobs(const Args& args) {
  const std::string scene_file = args.require("scene");
  const int track = positiveInt(args, "track", 0, 4);
  if (!args.get("track")) throw UsageError("missing --track N (1 right, 2 left, 3 assistant, 4 camera)");
  const int cells = positiveInt(args, "cells", 50, 1000);
  const int sub = positiveInt(args, "sub", 5, 50);
  if (cells * sub > 4096) throw UsageError("--cells x --sub must be at most 4096 samples per side");
  const int threads =
      positiveInt(args, "threads", static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), 256);
  const std::string backend = args.get("backend").value_or("cpu");
  if (backend != "cpu" && backend != "osmesa")
    throw UsageError("--backend must be cpu or osmesa, got '" + backend + "'");
  const std::string out = args.require("out");
  fluid::GridPlane plane = [&] {
    try {
      return fluid::GridPlane::parse(args.require("grid"), cells);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--grid: ") + e.what());
    }
  }();
  const model::Scene scene = model::Scene::load(scene_file);
  if (!scene.tracks.count(track)) throw UsageError(scene_file + ".tracks: no pose for track " + std::to_string(track));

  std::unique_ptr<osmesa::OsmesaVobs> gpu;
  if (backend == "osmesa") gpu = std::make_unique<osmesa::OsmesaVobs>();  // context and shaders: not timed
  const auto t0 = std::chrono::steady_clock::now();
  fluid::SampleMap samples;
  fluid::FlagGrid grid;
  try {
    const fluid::VirtualObstacleProblem problem(scene, track, plane, sub);
    samples = gpu ? gpu->compute(problem) : fluid::computeSamplesCpu(problem, threads);
    grid = fluid::obstacleCells(samples, cells, sub);
  } catch (const fluid::VobsError& e) {
    throw UsageError(e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  writePgm(out, samples, cells * sub);
  std::printf("{\"cells\":[%d,%d],\"subcells\":[%d,%d],\"obstacle_cells\":%d,\"ms\":%.3f}\n", cells, cells, sub, sub,
              grid.obstacleCount(), ms);
  return kExitOk;
}

}  // namespace

Command vobsCommand() {
  return {
      "vobs",
      "virtual-obstacle map of a fluid grid (CPU or GLSL on OSMesa)",
      "usage: aramis-cli vobs --scene SCENE.json --track N --grid \"CX CY CZ NX NY NZ UX UY UZ SIZE\" --out MAP.pgm\n"
      "                       [--backend cpu|osmesa] [--cells 50] [--sub 5] [--threads N]\n\n"
      "The virtual obstacles of thesis 5.7.5 (docs/cli.md, docs/fluid.md): a square grid of side SIZE mm\n"
      "centred at C, normal N, first axis U (made orthogonal to N), V = N x U, of cells x cells cells with\n"
      "sub x sub samples each. At every sample the tip of track N is placed with the orientation of its\n"
      "scene pose; trocar and robot IK are solved on the branch of the scene pose and the arm is tested for\n"
      "collisions with the other arms at their scene poses and the set-up's scene; samples inside a scene\n"
      "obstacle count too. MAP.pgm: binary PGM (P5) of (cells*sub)^2 samples, 255 where the sample collides\n"
      "or is unreachable, 0 elsewhere; file row r = sample row r along V (first row at the V-minimum edge),\n"
      "column c along U. A cell is an obstacle when any of its samples is, grown by the neighbour rule.\n"
      "Both back ends give the same map bit for bit. --threads: CPU back end threads (default: all cores).\n"
      "stdout: {\"cells\":[W,H],\"subcells\":[w,h],\"obstacle_cells\":K,\"ms\":T}, T the map's time in ms\n"
      "(without loading files or creating the GL context). Exit 2 on bad arguments or malformed input\n"
      "(naming the file and key), also when a scene pose of the set-up cannot be solved.\n",
      {"scene", "track", "grid", "out", "backend", "cells", "sub", "threads"},
      {},
      runVobs};
}

}  // namespace aramis::cli
