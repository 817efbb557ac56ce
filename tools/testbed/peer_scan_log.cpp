#include "tools/testbed/peer_scan_log.hpp"

#include <cmath>

namespace testbed::cli {

void PeerScanLog::Add(const hal::ScanReading& reading) {
  slam::LaserScan scan = reading.scan;
  for (float& r : scan.ranges) {
    if (std::isnan(r) || r == -INFINITY) r = INFINITY;
  }
  log_.scans.push_back(std::move(scan));
  log_.scan_odometry.push_back(reading.odometry);
  log_.scan_poses.push_back(reading.odometry.pose);  // FLASER's first triple; the truth is not
                                                     // the peer's to read
}

bool PeerScanLog::Format(std::string* text, std::string* error) const {
  return hal::FormatCarmenLog(log_, text, error);
}

bool PeerScanLog::Stage(hal::OutputSet* outputs, std::string* error) const {
  std::string text;
  return Format(&text, error) && outputs->Add("scans.clf", text, error);
}

}  // namespace testbed::cli
