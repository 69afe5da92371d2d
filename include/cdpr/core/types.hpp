#pragma once
//! Fixed-size Eigen aliases used across cdpr. SI units everywhere (m, rad, kg, N, s).
#include <Eigen/Core>

namespace cdpr {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using MatrixX6 = Eigen::Matrix<double, Eigen::Dynamic, 6>;

//! Pose vector x = [x, y, z, roll, pitch, yaw] (m, rad), orientation R = Rz(yaw)·Ry(pitch)·Rx(roll).
using PoseVector = Vector6;
//! Twist ẋ = [ṗ; ω] (m/s, rad/s), ω the angular velocity in the world frame (not Euler rates).
using TwistVector = Vector6;

}  // namespace cdpr
