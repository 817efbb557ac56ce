#include "tools/testbed/run_loops.hpp"

#include <cstdio>

#ifdef TESTBED_HAVE_LOOP
#include "tools/testbed/loop_closure.hpp"
#endif

namespace testbed::cli {

#ifdef TESTBED_HAVE_LOOP

RunLoops::RunLoops(const hal::RobotConfig& config, Robot* robot, hal::MappingOptions* options) {
  const LoopClosureOptions o;
  if (!config.slam.loop.enabled ||
      !robot->RequestKeyframes(o.keyframe_distance_m, o.keyframe_angle_rad))
    return;
  loops_ = std::make_unique<LoopClosure>(robot->geometry().camera, o);
  LoopClosure* loops = loops_.get();
  options->on_keyframe = [loops](const hal::ScanReading& r, slam::RbpfSlam* slam) {
    loops->OnKeyframe(r, slam);
  };
}

void RunLoops::Score(MappingRunFigures* f) const {
  f->loops_scored = f->scored;  // without loop closure: no loop used, true or false
  if (!loops_) return;
  f->loops_scored = loops_->Scored(&f->true_loops, &f->false_loops);
  for (const LoopEvent& e : loops_->events()) {
    if (e.outcome.used())
      f->used_loops.push_back({e.keyframe_stamp_ns, e.query_stamp_ns, e.scored, e.correct});
  }
}

bool RunLoops::Output(const std::string& tag, std::string* metrics, hal::OutputSet* outputs,
                      std::string* error) const {
  if (!loops_) return true;
  *metrics += loops_->MetricsJson();
  std::fprintf(stderr, "%s%s\n", tag.c_str(), loops_->Summary().c_str());
  return outputs->Add("loops.csv", loops_->Csv(), error);
}

#else  // no OpenCV: no loop closure

class LoopClosure {};  // never made; complete so that ~RunLoops can be defined

RunLoops::RunLoops(const hal::RobotConfig&, Robot*, hal::MappingOptions*) {}
void RunLoops::Score(MappingRunFigures* f) const { f->loops_scored = f->scored; }
bool RunLoops::Output(const std::string&, std::string*, hal::OutputSet*, std::string*) const {
  return true;
}

#endif

RunLoops::~RunLoops() = default;

}  // namespace testbed::cli
