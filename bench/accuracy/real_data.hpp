// The real-data table: the Pose2Sim demo (BODY_25B, TOML calibration, the
// balancing trial) fitted end to end; reprojection error of the fitted model
// keypoints against the detections, per camera.
#pragma once

#include <string>

namespace bench {

// Returns a Markdown block (table + notes), or a note saying why it was skipped
// when `demo_dir` (../shared/data/pose2sim-demo) is absent.
std::string real_data_report(const std::string& demo_dir, int max_frames);

}  // namespace bench
