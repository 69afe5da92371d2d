#pragma once
//! Recorded trajectories: a CSV file of timed poses with the header `t,x,y,z,roll,pitch,yaw`
//! (s, m, rad; the contract's Euler convention), one pose per row, times strictly increasing, at
//! least 2 rows. Blank lines and lines starting with '#' are skipped. Errors are one-line
//! cdpr::InputErrors naming the file, the line and the column ("FILE:LINE: t: got ...").
#include <string>
#include <vector>

#include "cdpr/trajectory/sampled_trajectory.hpp"

namespace cdpr::io {

std::vector<trajectory::TimedPose> parse_trajectory_csv(const std::string& text,
                                                        const std::string& file_name = "<string>");
std::vector<trajectory::TimedPose> load_trajectory_csv(const std::string& path);

}  // namespace cdpr::io
