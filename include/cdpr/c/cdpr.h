/* cdpr's C API: a controller (and, for closed loops without a robot, the scenario's plant and the
 * static tension distribution) behind opaque handles, for any host that speaks C — a ROS 2 node,
 * a Simulink S-function, an EtherCAT master, a lab's own program (docs/deployment.md).
 *
 * Plain C (C99 and C++). No exception crosses it. Every int function returns CDPR_OK (0) on
 * success and a nonzero status otherwise; the create/load functions write a one-line message into
 * the caller's buffer, the others keep it for cdpr_last_error() of their handle.
 *
 * Units and frames are the library's: m, rad, s, N; world frame with z up; a pose is
 * [x y z roll pitch yaw] with R = Rz(yaw)·Ry(pitch)·Rx(roll) (docs/conventions.md).
 *
 * Real-time use: cdpr_controller_step, cdpr_controller_step_state and cdpr_robot_static_tensions
 * allocate nothing and take no lock; create, reset and destroy may allocate. A handle is not
 * thread-safe: one thread per handle. */
#ifndef CDPR_C_CDPR_H
#define CDPR_C_CDPR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Statuses (every int function). */
#define CDPR_OK 0
#define CDPR_ERROR_INPUT 1     /* a bad file, field or name (the message says which) */
#define CDPR_ERROR_ARGUMENT 2  /* a null pointer, a non-finite number, a wrong size */
#define CDPR_ERROR_NUMERICAL 3 /* the computation did not give a usable answer */
#define CDPR_ERROR_INTERNAL 4  /* anything else (out of memory, a bug): the message says what */

/* The library's version, e.g. "0.1.0" (static storage). */
const char* cdpr_version(void);

/* The text of a status (static storage). */
const char* cdpr_status_text(int status);

/* A measured platform state in the library's own form (what cdpr_controller_step_state takes and
 * the plant functions give): exactly what the simulator hands its controllers, so a loop built of
 * these calls reproduces `cdpr simulate` bit for bit. */
typedef struct cdpr_state {
  double position[3]; /* reference point, m, world frame */
  double rotation[9]; /* platform -> world rotation matrix, row-major */
  double twist[6];    /* [p_dot; omega_world], m/s, rad/s */
  /* Winch encoders, or NULL when the robot has none: each cable's paid-out length change since the
   * start (m, + = paid out) and its rate (m/s), one per cable. */
  const double* cable_length_changes;
  const double* cable_length_change_rates;
} cdpr_state;

/* ---- the controller ---------------------------------------------------------------------- */

typedef struct cdpr_controller cdpr_controller;

/* Builds controller `controller` ("pid_plus", "smc" or "mpc") of a scenario file, with the
 * scenario's robot, reference trajectory and control period, and resets it at the reference's
 * start, at rest (as `cdpr simulate` starts). On failure *out is NULL and `error` (error_size
 * bytes, may be 0) holds the message. */
int cdpr_controller_create(const char* scenario_path, const char* controller, cdpr_controller** out,
                           char* error, size_t error_size);

/* The tensions (one per cable, N) to hold over [t, t + period), for the state at time t (s):
 * state[0..5] is the pose x, y, z, roll, pitch, yaw (m, rad) and state[6..11] its time derivative
 * (m/s, rad/s). Allocation-free. Fails (CDPR_ERROR_ARGUMENT) on a null pointer, a non-finite
 * state or a pitch at ±pi/2 (where the roll-pitch-yaw rates do not give the angular velocity). */
int cdpr_controller_step(cdpr_controller* c, double t, const double state[12], double* tensions);

/* The same from the library's state form (exact: no Euler round trip). Allocation-free. */
int cdpr_controller_step_state(cdpr_controller* c, double t, const cdpr_state* state,
                               double* tensions);

/* Starts the controller afresh at time t0 (s) from the first measured state (integrators,
 * observer, the MPC's warm start: as a newly created one). cdpr_controller_create already did so
 * at the reference's start at rest; call this when the robot starts from another measured state.
 * May allocate. */
int cdpr_controller_reset(cdpr_controller* c, double t0, const cdpr_state* state);

int cdpr_controller_cable_count(const cdpr_controller* c); /* m; 0 for NULL */
double cdpr_controller_period(const cdpr_controller* c);   /* s; 0 for NULL */
/* The reference trajectory's duration (s, motion + hold); 0 for NULL. */
double cdpr_controller_duration(const cdpr_controller* c);
/* Why the last failing call on this handle failed ("" when none); valid until the next call. */
const char* cdpr_controller_last_error(const cdpr_controller* c);
void cdpr_controller_destroy(cdpr_controller* c); /* NULL is fine */

/* ---- the scenario's plant: a closed loop without a robot ---------------------------------- */

typedef struct cdpr_plant cdpr_plant;

/* The scenario's plant as `cdpr simulate` builds it: the ideal rigid loop, or the robot as built
 * of its `plant` block (true robot, cables and winches, sensing noise, measurement delay). */
int cdpr_plant_create(const char* scenario_path, cdpr_plant** out, char* error, size_t error_size);
/* At rest at the reference's start; `first` (may be NULL) receives the first measurement. */
int cdpr_plant_reset(cdpr_plant* p, cdpr_state* first);
/* What the controller gets at tick t (s): a new measurement (the first tick after a reset reuses
 * the reset's) through the delay line. The encoder pointers stay valid until the next call. */
int cdpr_plant_measure(cdpr_plant* p, double t, cdpr_state* out);
/* One control period [t, t + period) with the tension command held (one per cable, N). */
int cdpr_plant_advance(cdpr_plant* p, double t, const double* tensions);
/* The true pose [x y z roll pitch yaw] (m, rad) and twist [p_dot; omega_world] (m/s, rad/s);
 * either may be NULL. */
int cdpr_plant_true_state(const cdpr_plant* p, double pose[6], double twist[6]);
int cdpr_plant_cable_count(const cdpr_plant* p);
double cdpr_plant_period(const cdpr_plant* p);
/* The run's length (s): the scenario's `duration`, else the reference's. */
double cdpr_plant_duration(const cdpr_plant* p);
const char* cdpr_plant_last_error(const cdpr_plant* p);
void cdpr_plant_destroy(cdpr_plant* p);

/* ---- a robot: the static tension distribution --------------------------------------------- */

typedef struct cdpr_robot cdpr_robot;

/* A robot file (YAML), with the default tension distribution settings. */
int cdpr_robot_load(const char* robot_path, cdpr_robot** out, char* error, size_t error_size);
int cdpr_robot_cable_count(const cdpr_robot* r);
/* The tensions (one per cable, N) within the robot's limits that hold the platform at rest at
 * `pose` against gravity (the minimum-norm solution of W·tau = -g). Allocation-free. Returns
 * CDPR_ERROR_NUMERICAL, with the least-squares tensions written, when no tensions within the
 * limits hold the pose exactly. */
int cdpr_robot_static_tensions(cdpr_robot* r, const double pose[6], double* tensions);
/* Forward kinematics (docs/kinematics.md): the pose [x y z roll pitch yaw] (m, rad) from the m
 * measured cable lengths (m, as an encoder reads them: geometric length + length_offset).
 * `guess`: the last pose (a warm start) or NULL for the default cold-start guess. Writes `pose`
 * and, where not NULL, `max_residual` (m, max |l(pose) + offset - L|) and `covariance` (36,
 * row-major, the pose's covariance per 1 m^2 of independent length-noise variance).
 * Allocation-free with a guess. CDPR_ERROR_NUMERICAL, with the best pose found written, when it
 * did not converge or the lengths do not determine the pose there (ill-conditioned). */
int cdpr_robot_forward_kinematics(cdpr_robot* r, const double* lengths, const double guess[6],
                                  double pose[6], double* max_residual, double covariance[36]);
const char* cdpr_robot_last_error(const cdpr_robot* r);
void cdpr_robot_destroy(cdpr_robot* r);

#ifdef __cplusplus
}
#endif

#endif /* CDPR_C_CDPR_H */
