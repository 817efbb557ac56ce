// Hardware in the loop in one process (robots/sim-kobuki.yaml): the simulated robot's wheels and
// gyro reach the mapping code through the real Kobuki driver, which talks over a pseudo-terminal to
// the Kobuki emulator fed by the same simulation. The camera stays simulated.
//
// Threads: the mapping thread reads the camera, which advances the simulation (paced to the wall
// clock: the emulator and the driver run on it); the emulator's thread reads the simulation's
// latest encoder ticks and gyro under the same lock and sends them as Kobuki feedback; the driver's
// reader thread stamps them on a clock that follows the simulated time without taking that lock.
#pragma once

#include <memory>
#include <string>

#include "drivers/kobuki/kobuki_base.hpp"
#include "hal/devices.hpp"
#include "sim/sim_devices.hpp"

namespace testbed::cli {

class SimKobukiLoop {
 public:
  /// Starts the emulator on a pty and connects the driver to it (`options.port` is ignored).
  /// `robot` must be paced to real time and outlive the loop. Null with `*error` on failure.
  static std::unique_ptr<SimKobukiLoop> Start(sim::SimRobot* robot,
                                              const drivers::KobukiOptions& options,
                                              std::string* error);
  ~SimKobukiLoop();

  hal::DepthCamera& camera();  ///< the simulated camera (feeds the emulator)
  hal::Base& base();           ///< the Kobuki driver
  hal::Gyro& gyro();           ///< the Kobuki driver's gyro
  const std::string& pty_path() const;
  drivers::KobukiStats driver_stats() const;

  struct Parts;

 private:
  explicit SimKobukiLoop(std::unique_ptr<Parts> parts);
  std::unique_ptr<Parts> parts_;
};

}  // namespace testbed::cli
