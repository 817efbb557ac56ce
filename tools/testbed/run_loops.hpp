// Loop closure in a mapping run (tools/testbed/loop_closure.hpp, docs/LOOP_CLOSURE.md), or nothing
// in a build without OpenCV: the one place mapping_run asks about loops.
#pragma once

#include <memory>
#include <string>

#include "hal/mapping_loop.hpp"
#include "hal/output_set.hpp"
#include "hal/robot_config.hpp"
#include "tools/testbed/mapping_run.hpp"
#include "tools/testbed/robot_factory.hpp"

namespace testbed::cli {

class LoopClosure;

class RunLoops {
 public:
  /// On when the robot file's slam.loop_closure is and the robot has camera frames: asks the
  /// robot for keyframes and sets options->on_keyframe. Otherwise inert.
  RunLoops(const hal::RobotConfig& config, Robot* robot, hal::MappingOptions* options);
  ~RunLoops();
  /// The used loops into `f` (true and false ones, for the expectations and report.png); without
  /// loop closure, none used (scored when the run knows its truth).
  void Score(MappingRunFigures* f) const;
  /// metrics.json's "loop_closure" block appended to `metrics`, loops.csv staged, the summary line
  /// printed. False with `*error` when staging fails.
  bool Output(const std::string& tag, std::string* metrics, hal::OutputSet* outputs,
              std::string* error) const;

 private:
  std::unique_ptr<LoopClosure> loops_;
};

}  // namespace testbed::cli
