// `testbed record`: records every stream of the robot a robot file names (simulation, real robot,
// or a recording again) into a testbed recording (hal/recording.hpp, docs/RECORDING.md), which the
// replay backend (robots/replay.yaml) reads back frame for frame.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hal/recording.hpp"
#include "hal/robot_config.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/mapping_run.hpp"
#include "tools/testbed/robot_factory.hpp"
#include "tools/testbed/stop_signals.hpp"

namespace testbed::cli {
namespace {

struct RecordCounts {
  long frames = 0, colors = 0, encoder_samples = 0, gyro_samples = 0;
};

// One depth frame into the recording: the encoder and gyro samples up to its stamp, in stamp
// order, its ground truth (from a simulation), the frame, and its color when `color` is given
// and was read (docs/RECORDING.md). False with *error when a device or the writer fails.
bool WriteFrame(Robot& robot, const hal::DepthFrame& depth, const hal::ColorFrame* color,
                hal::RecordingWriter* writer, RecordCounts* counts, std::string* error) {
  std::vector<hal::WheelEncoderSample> encoders;
  std::vector<hal::GyroSample> gyros;
  if (robot.gyro() && robot.gyro()->Read(depth.stamp_ns, &gyros) == hal::ReadStatus::kError) {
    *error = "gyro: " + robot.gyro()->LastError();
    return false;
  }
  if (robot.base()->ReadEncoders(depth.stamp_ns, &encoders) == hal::ReadStatus::kError) {
    *error = "base: " + robot.base()->LastError();
    return false;
  }
  struct Timed {
    std::int64_t stamp_ns;
    int kind;  // 0 encoder, 1 gyro
    std::size_t index;
  };
  std::vector<Timed> order;
  for (std::size_t i = 0; i < encoders.size(); ++i) order.push_back({encoders[i].stamp_ns, 0, i});
  for (std::size_t i = 0; i < gyros.size(); ++i) order.push_back({gyros[i].stamp_ns, 1, i});
  std::stable_sort(order.begin(), order.end(),
                   [](const Timed& a, const Timed& b) { return a.stamp_ns < b.stamp_ns; });
  bool ok = true;
  for (const Timed& t : order)
    ok = ok && (t.kind == 0 ? writer->WriteEncoders(encoders[t.index])
                            : writer->WriteGyro(gyros[t.index]));
  slam::Pose2 truth;
  if (robot.GroundTruthAt(depth.stamp_ns, &truth))
    ok = ok && writer->WriteGroundTruth({depth.stamp_ns, truth});
  ok = ok && writer->WriteDepth(depth);
  if (ok && color && !color->rgb.empty()) {
    ok = writer->WriteColor(*color);
    ++counts->colors;
  }
  if (!ok) {
    *error = writer->error();
    return false;
  }
  ++counts->frames;
  counts->encoder_samples += static_cast<long>(encoders.size());
  counts->gyro_samples += static_cast<long>(gyros.size());
  return true;
}

// What was recorded and how it ended.
struct RecordOutcome {
  RecordCounts counts;
  std::int64_t first_stamp_ns = 0, last_stamp_ns = 0;
  std::string stop_reason = "end of stream";
  bool failed = false;
  std::string error;  // when failed
};

// Frames into `writer` until the stream ends, `duration_s` of sensor time passed (0: no limit)
// or a stop signal; the color of every `color_every`-th frame when `want_color`.
RecordOutcome RecordFrames(Robot& robot, bool want_color, int color_every, double duration_s,
                           hal::RecordingWriter* writer) {
  RecordOutcome o;
  hal::DepthFrame depth;
  hal::ColorFrame color;
  for (;;) {
    if (StopRequested()) {
      o.stop_reason = "interrupted";
      break;
    }
    const bool this_color = want_color && o.counts.frames % color_every == 0;
    const hal::ReadStatus status = robot.camera()->Read(&depth, this_color ? &color : nullptr);
    if (status == hal::ReadStatus::kEndOfStream) break;
    if (status == hal::ReadStatus::kError) {
      o.error = "camera: " + robot.camera()->LastError();
      o.failed = true;
      break;
    }
    if (o.counts.frames == 0) o.first_stamp_ns = depth.stamp_ns;
    o.last_stamp_ns = depth.stamp_ns;
    if (duration_s > 0 && (depth.stamp_ns - o.first_stamp_ns) * 1e-9 > duration_s) {
      o.stop_reason = "--duration reached";
      break;
    }
    if (!WriteFrame(robot, depth, this_color ? &color : nullptr, writer, &o.counts, &o.error)) {
      o.failed = true;
      break;
    }
    if (o.counts.frames % 300 == 0)
      std::fprintf(stderr, "testbed record: %ld frames, %.1f MB\n", o.counts.frames,
                   writer->bytes() / 1e6);
  }
  return o;
}

// The robot file's robot, seeded as `testbed map --seed` seeds it, with its stop signals blocked;
// 0, or the exit code after printing why not.
int OpenRobot(const Args& args, unsigned long long seed, hal::RobotConfig* config,
              std::unique_ptr<Robot>* robot) {
  std::string error;
  if (!hal::LoadRobotConfig(args.Get("robot"), args.GetAll("set"), config, &error)) {
    args.PrintError(error);
    return 2;
  }
  SeedSimulation(seed, config, "record");  // the same data as `testbed map --seed S`
  BlockStopSignals();
  *robot = MakeRobot(*config, &error);
  if (!*robot) {
    args.PrintError(error);
    return 1;
  }
  if (!(*robot)->camera()) {
    args.PrintError(config->path +
                    ": a CARMEN log holds laser scans, not the depth streams a recording "
                    "keeps: map it directly (testbed map)");
    return 2;
  }
  std::fprintf(stderr, "testbed record: %s\n", (*robot)->Description().c_str());
  for (const std::string& note : (*robot)->Notes())
    std::fprintf(stderr, "testbed record: note: %s\n", note.c_str());
  return 0;
}

}  // namespace

int RunRecord(int argc, char** argv) {
  Args args(
      "record",
      "testbed record --robot ROBOT.yaml --out FILE [--duration S] [--no-color] [--color-every N] "
      "[--set key=value ...]",
      "Records the depth frames (16-bit millimetres, losslessly delta coded), color frames, wheel\n"
      "encoder and gyro samples and, from a simulation, the true poses of the robot a robot file\n"
      "names into FILE (docs/RECORDING.md), written atomically. Replay it with robots/replay.yaml\n"
      "(--set replay.file=FILE). Ctrl-C ends the recording and keeps it.");
  args.AddOption("robot", "robot file (robots/*.yaml)", "", true);
  args.AddOption("out", "recording to write (e.g. out/run.tbrec)", "", true);
  args.AddOption("duration", "seconds of sensor time to record; 0: until the stream ends", "0");
  args.AddFlag("no-color", "do not record color frames");
  args.AddOption("color-every",
                 "record the color of every n-th depth frame (color is 3 bytes a pixel, "
                 "raw)",
                 "1");
  args.AddOption("seed", "seed of the simulation (as `testbed map --seed` derives it)", "1");
  args.AddRepeated("set", "override: section.key=value for the robot file");
  if (!args.Parse(argc, argv)) return args.exit_code();
  double duration_s = 0;
  int color_every = 1;
  unsigned long long seed = 1;
  if (!args.GetDouble("duration", &duration_s) || !args.GetInt("color-every", &color_every) ||
      !args.GetUint64("seed", &seed))
    return 2;
  if (!(duration_s >= 0) || color_every < 1) {
    args.PrintError("--duration must be >= 0 and --color-every >= 1");
    return 2;
  }
  const bool want_color = !args.Flag("no-color");
  hal::RobotConfig config;
  std::unique_ptr<Robot> robot;
  if (const int code = OpenRobot(args, seed, &config, &robot); code != 0) return code;
  std::string error;

  hal::RecordingHeader header;
  header.robot_name = config.name;
  header.geometry = robot->geometry();
  header.intrinsics = robot->camera()->Intrinsics();
  header.has_ground_truth = robot->knows_ground_truth();
  const std::string out = args.Get("out");
  auto writer = hal::RecordingWriter::Create(out, header, &error);
  if (!writer) {
    args.PrintError(error);
    return 1;
  }

  const auto start = std::chrono::steady_clock::now();
  const RecordOutcome o = RecordFrames(*robot, want_color, color_every, duration_s, writer.get());
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.failed) {
    // Keep what was recorded up to the failure: a device that dies mid-run still leaves its data.
    std::fprintf(stderr, "testbed record: %s\n", o.error.c_str());
  }
  if (!writer->Finish()) {
    args.PrintError(writer->error());
    return 1;
  }
  const RecordCounts& counts = o.counts;
  const double sensor_s = counts.frames > 0 ? (o.last_stamp_ns - o.first_stamp_ns) * 1e-9 : 0.0;
  const double raw_mb = counts.frames * static_cast<double>(header.intrinsics.width) *
                        header.intrinsics.height * 2 / 1e6;
  std::fprintf(
      stderr,
      "testbed record: %s after %ld depth frames (%.1f s of sensor time, %.1f s wall), %ld color "
      "frames, %ld encoder and %ld gyro samples%s -> %s (%.1f MB; raw 16-bit depth alone would "
      "be %.1f MB)\n",
      o.stop_reason.c_str(), counts.frames, sensor_s, wall_s, counts.colors, counts.encoder_samples,
      counts.gyro_samples, header.has_ground_truth ? ", ground truth" : "", out.c_str(),
      writer->bytes() / 1e6, raw_mb);
  return o.failed ? 1 : 0;
}

}  // namespace testbed::cli
