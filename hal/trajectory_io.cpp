#include "hal/trajectory_io.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "hal/atomic_file.hpp"
#include "hal/text_number.hpp"

namespace testbed::hal {

std::string FormatTrajectory(const std::vector<slam::StampedPose>& poses) {
  std::string out = "# t[s] x[m] y[m] theta[rad]\n";
  for (const slam::StampedPose& p : poses) {
    out += FormatNsAsSeconds(p.stamp_ns) + ' ' + FormatDouble(p.pose.x) + ' ' +
           FormatDouble(p.pose.y) + ' ' + FormatDouble(p.pose.theta) + '\n';
  }
  return out;
}

std::string FormatTrajectoryTum(const std::vector<slam::StampedPose>& poses) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char line[160];
  for (const slam::StampedPose& p : poses) {
    // A rotation by theta about +z: q = (cos(theta / 2), 0, 0, sin(theta / 2)), written x y z w.
    std::snprintf(line, sizeof(line), " %.9f %.9f 0 0 0 %.9f %.9f\n", p.pose.x, p.pose.y,
                  std::sin(0.5 * p.pose.theta), std::cos(0.5 * p.pose.theta));
    out += FormatNsAsSeconds(p.stamp_ns) + line;
  }
  return out;
}

bool WriteTrajectoryTum(const std::string& path, const std::vector<slam::StampedPose>& poses,
                        std::string* error) {
  return WriteFileAtomically(path, FormatTrajectoryTum(poses), error);
}

bool WriteTrajectory(const std::string& path, const std::vector<slam::StampedPose>& poses,
                     std::string* error) {
  return WriteFileAtomically(path, FormatTrajectory(poses), error);
}

bool ReadTrajectory(const std::string& path, std::vector<slam::StampedPose>* poses,
                    std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open the trajectory file";
    return false;
  }
  poses->clear();
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    std::string t, x, y, theta, extra;
    fields >> t;
    if (t.empty() || t[0] == '#') continue;
    fields >> x >> y >> theta;
    slam::StampedPose p;
    if (theta.empty() || (fields >> extra) || !ParseSecondsToNs(t, &p.stamp_ns) ||
        !ParseFiniteDouble(x, &p.pose.x) || !ParseFiniteDouble(y, &p.pose.y) ||
        !ParseFiniteDouble(theta, &p.pose.theta)) {
      *error = path + ":" + std::to_string(number) +
               ": expected 't x y theta' (4 numbers: seconds, metres, metres, radians), got '" +
               line + "'";
      return false;
    }
    poses->push_back(p);
  }
  if (in.bad()) {
    *error = path + ": read error";
    return false;
  }
  return true;
}

}  // namespace testbed::hal
