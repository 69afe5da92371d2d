#pragma once
//! The stand-in facade robot (robots/hephaestus_standin.yaml) and the paper's trajectory
//! (scenarios/paper_disturbance.yaml), built in code so that tests of the model, control and sim
//! layers do not depend on the YAML loaders. tests/sim/paper_setup_test.cpp checks them against the
//! two files field by field: keep them in step.
#include <memory>

#include "cdpr/model/robot_model.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

namespace cdpr::test {

//! robots/hephaestus_standin.yaml, written out (tension limits overridable).
inline model::RobotDescription standin_description(double tension_min = 100.0,
                                                   double tension_max = 14000.0) {
  model::RobotDescription d;
  d.name = "hephaestus-standin";
  d.gravity = 9.81;
  d.mass = 1000.0;
  d.com_platform = Vector3(0.0, 0.5, 0.0);
  d.inertia_com_platform = Vector3(400.0, 100.0, 400.0).asDiagonal();
  const double anchors[8][3] = {{0, -7, 13}, {4, -7, 13}, {0, 7, 13}, {4, 7, 13},
                                {0, -7, 0},  {4, -7, 0},  {0, 7, 0},  {4, 7, 0}};
  const double attachments[8][3] = {{-0.5, -1, -0.5}, {0.5, -1, -0.5}, {-0.5, 1, -0.5},
                                    {0.5, 1, -0.5},   {-0.5, -1, 0.5}, {0.5, -1, 0.5},
                                    {-0.5, 1, 0.5},   {0.5, 1, 0.5}};
  for (int i = 0; i < 8; ++i) {
    model::CableDescription c;
    c.anchor_world = Vector3(anchors[i][0], anchors[i][1], anchors[i][2]);
    c.attachment_platform = Vector3(attachments[i][0], attachments[i][1], attachments[i][2]);
    c.tension_min = tension_min;
    c.tension_max = tension_max;
    d.cables.push_back(c);
  }
  return d;
}

inline std::shared_ptr<const model::RobotModel> standin_robot(double tension_min = 100.0,
                                                              double tension_max = 14000.0) {
  return std::make_shared<const model::RobotModel>(standin_description(tension_min, tension_max));
}

//! scenarios/paper_disturbance.yaml's trajectory.
inline trajectory::LineTrajectoryConfig paper_trajectory() {
  trajectory::LineTrajectoryConfig c;
  c.start << 2.0, -1.0, 4.0, 0.0, 0.0, 0.0;
  c.goal << 2.0, 0.0, 4.5, 0.0, 0.0, 0.0;
  c.limits = {0.3, 0.3, 1.0};
  c.hold = 1.0;
  return c;
}

}  // namespace cdpr::test
