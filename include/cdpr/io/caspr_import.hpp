#pragma once
//! Import of a CASPR model (github.com/darwinlau/CASPR, data/model_config/models/SCDM): a bodies
//! XML file with one rigid link and a cables XML file, into a cdpr robot description.
//!
//! CASPR's conventions and how they map:
//!   - World frame = CASPR's base frame (link 0); gravity 9.81 m/s² along −z as in CASPR.
//!   - Platform frame = the joint frame of link 1. `com_location` (joint frame origin → CoM) is
//!     cdpr's platform.com; `inertia ref="com"` is about the CoM in the link frame (cdpr's
//!     platform.inertia), `ref="joint"` about the joint origin, moved to the CoM by the parallel
//!     axis theorem (as CASPR's BodyModelRigid does). Products Ixy, Ixz, Iyz enter the matrix
//!     with their sign as written ([Ixx Ixy Ixz; Ixy Iyy Iyz; Ixz Iyz Izz]).
//!   - Cable attachments: the link-0 location is the drawing point (world frame), the link-1
//!     location the attachment point (joint frame for attachment_reference="joint", from the CoM
//!     for "com"). force_min / force_max become the cable's tension limits.
//!   - Poses: CASPR's SPATIAL_EULER_XYZ q = [x y z a b g] has R = Rx(a)·Ry(b)·Rz(g); cdpr's pose
//!     uses R = Rz(yaw)·Ry(pitch)·Rx(roll). The positions agree; orientations convert through R.
//!   - `end_location` (the end effector) and display attributes do not affect the model.
//!
//! Refused with one-line cdpr::InputErrors naming the file, the line, where and what: more (or
//! fewer) than one link, a joint that is not a 6-DoF spatial joint, a parent other than the base
//! at its origin, pulleys or routing through more than two attachment points, cable models other
//! than cable_ideal, a missing cable set, a `unit`/`units` attribute that is not SI, numbers that
//! are not finite, and anything RobotModel refuses (fewer than 6 cables, bad inertia, ...).
#include <string>
#include <vector>

#include "cdpr/model/robot_model.hpp"

namespace cdpr::io {

struct CasprModel {
  model::RobotDescription robot;  //!< validated: RobotModel accepts it
  std::string cable_set;          //!< the cable set used (the requested or the default one)
};

//! `cable_set` empty: the cables file's default_cable_set.
CasprModel parse_caspr(const std::string& bodies_xml, const std::string& bodies_file,
                       const std::string& cables_xml, const std::string& cables_file,
                       const std::string& cable_set = {});
CasprModel load_caspr(const std::string& bodies_path, const std::string& cables_path,
                      const std::string& cable_set = {});

}  // namespace cdpr::io

namespace cdpr::io {

//! What an imported model probably needs a look at, one line each "FIELD: VALUE … (did you mean
//! …?)" (the cables file's): a cable with force_min ≤ 0 (CASPR's force_min 0 becomes τmin = 0:
//! static tensions put cables at exactly 0 N and an elastic plant starts slack). Empty once
//! set_tension_min() has replaced the limits.
std::vector<std::string> caspr_import_warnings(const CasprModel& model,
                                               const std::string& cables_file);

//! Sets every cable's lower tension limit to `tension_min` (N; `cdpr import caspr --tension-min`).
//! Throws InputError("--tension-min", …) unless 0 ≤ tension_min < every cable's tension_max.
void set_tension_min(CasprModel& model, double tension_min);

}  // namespace cdpr::io
