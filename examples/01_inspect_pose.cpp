// Cable lengths, wrench matrix and the tensions that hold the platform at rest at one pose.
//   01_inspect_pose robots/hephaestus_standin.yaml
#include <cdpr/core/error.hpp>
#include <cdpr/io/robot_file.hpp>
#include <cdpr/model/dynamics.hpp>
#include <cdpr/model/kinematics.hpp>
#include <cdpr/tension/tension_distribution.hpp>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: 01_inspect_pose ROBOT.yaml\n";
    return 2;
  }
  try {
    const cdpr::model::RobotModel robot = cdpr::io::load_robot(argv[1]);
    cdpr::PoseVector x;
    x << 2.0, -1.0, 4.0, 0.0, 0.0, 0.0;  // m, rad
    const auto pose = cdpr::model::PlatformPose::from_vector(x);

    cdpr::model::CableState cables = cdpr::model::cable_state(robot, pose);
    cdpr::model::DynamicsTerms dynamics;
    cdpr::model::compute_mass_and_gravity(robot, pose, dynamics);

    cdpr::tension::TensionDistributor distributor(robot);
    cdpr::VectorX tensions;
    const auto result = distributor.solve(cables.wrench_matrix, -dynamics.gravity_wrench, tensions);
    std::cout << "lengths [m]:  " << cables.lengths.transpose() << "\n"
              << "tensions [N]: " << tensions.transpose() << "\n"
              << "case: " << cdpr::tension::to_string(result.kind)
              << ", |W tau + g| = " << (cables.wrench_matrix * tensions + dynamics.gravity_wrench).norm()
              << " N\n";
  } catch (const cdpr::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
