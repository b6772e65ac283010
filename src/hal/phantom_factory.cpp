#include "aramis/hal/phantom_factory.hpp"

#include <cmath>

#include "aramis/hal/kernel_driver_phantom.hpp"
#include "aramis/hal/robot.hpp"
#include "aramis/hal/simulated_phantom.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/model/json_reader.hpp"
#include "aramis/model/phantom_description.hpp"

namespace aramis::hal {

namespace {

class UnavailablePhantom final : public PhantomDevice {
 public:
  UnavailablePhantom(std::string name, double peak) : name_(std::move(name)), peak_(peak) {}
  std::string name() const override { return name_; }
  void open() override {
    throw LinkError(name_ +
                    ": backend 'openhaptics-unavailable': the OpenHaptics HD API is not part of this build "
                    "(it is not in the package registries); use backend 'simulated' or 'kernel'");
  }
  void close() noexcept override {}
  StylusState servoFrame(const kinematics::Vector3& /*force_N*/) override { throw LinkError(name_ + ": not open"); }
  double peakForceN() const override { return peak_; }

 private:
  std::string name_;
  double peak_;
};

template <std::size_t N>
std::array<double, N> triple(const model::JsonReader& r, const std::string& key) {
  return r.numbers<N>(key);
}

std::filesystem::path relativeTo(const std::filesystem::path& file, const std::string& p) {
  const std::filesystem::path path = p;
  return path.is_absolute() ? path : file.parent_path() / path;
}

// The simulated back end: a script's rows, a HandStylus (`hand` and no script) or the rest pose.
MadePhantomDevice makeSimulatedPhantom(const model::JsonReader& root, const std::filesystem::path& device_file,
                                       const std::string& name, const kinematics::PhantomGeometry& geometry,
                                       const std::shared_ptr<HandStylus>& hand) {
  SimulatedPhantomConfig c;
  c.name = name;
  c.geometry = geometry;
  c.workspace_center_mm = defaultWorkspaceCenter(geometry);
  std::vector<io::MasterScriptRow> rows;
  bool scripted = false;
  if (root.has("simulated")) {
    const model::JsonReader sim = root.child("simulated");
    if (sim.has("workspace_center_mm")) {
      const auto v = sim.numbers<3>("workspace_center_mm");
      c.workspace_center_mm = kinematics::Vector3(v[0], v[1], v[2]);
    }
    const double capacity = sim.numberIn("record_capacity", static_cast<double>(c.record_capacity), 0, 1e7);
    if (capacity != std::floor(capacity)) sim.child("record_capacity").fail("must be a whole number");
    c.record_capacity = static_cast<std::size_t>(capacity);
    if (sim.has("script")) {
      scripted = true;
      try {
        rows = io::readMasterScript(relativeTo(device_file, sim.string("script")));
      } catch (const io::CsvError& e) {
        sim.child("script").fail(e.what());
      }
    }
  }
  if (hand && !scripted) return {std::make_unique<SimulatedPhantom>(c, handScript(hand)), hand};
  return {std::make_unique<SimulatedPhantom>(c, rows), nullptr};
}

}  // namespace

std::unique_ptr<PhantomDevice> makePhantomDevice(const std::filesystem::path& device_file, bool simulated) {
  return makePhantomDevice(device_file, PhantomDeviceOptions{simulated, nullptr}).device;
}

MadePhantomDevice makePhantomDevice(const std::filesystem::path& device_file, const PhantomDeviceOptions& options) {
  const bool simulated = options.simulated;
  const model::JsonReader root = model::JsonReader::fromFile(device_file);
  root.expectSchema("aramis.phantom-device/1");
  const std::string name = root.string("name");
  if (name != "phantom-left" && name != "phantom-right")
    root.child("name").fail("expected phantom-left or phantom-right");
  const kinematics::PhantomGeometry geometry =
      model::loadPhantomGeometry(model::resolveModel("phantoms", root.string("model", "premium15")));
  const std::string backend = simulated ? "simulated" : root.string("backend");
  if (backend == "simulated") return makeSimulatedPhantom(root, device_file, name, geometry, options.hand);
  if (backend == "kernel") {
    const model::JsonReader k = root.child("kernel");
    KernelPhantomConfig c;
    c.name = name;
    c.geometry = geometry;
    c.device = k.string("device");
    c.calibration.counts_per_rad = triple<6>(k, "counts_per_rad");
    for (double v : c.calibration.counts_per_rad)
      if (v == 0.0) k.child("counts_per_rad").fail("a zero scale");
    c.calibration.zero_counts = triple<6>(k, "zero_counts");
    c.calibration.dac_per_sigma = triple<3>(k, "dac_per_sigma");
    const double limit = k.number("dac_limit", 2047);
    if (!(limit > 0) || limit > 2147483647.0) k.child("dac_limit").fail("must be a positive 32-bit value");
    c.calibration.dac_limit = static_cast<std::int32_t>(limit);
    return {std::make_unique<KernelDriverPhantom>(c), nullptr};
  }
  if (backend == "openhaptics-unavailable")
    return {std::make_unique<UnavailablePhantom>(name, geometry.max_force_n), nullptr};
  root.child("backend").fail("unknown backend '" + backend + "' (simulated, kernel, openhaptics-unavailable)");
}

}  // namespace aramis::hal
