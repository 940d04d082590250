/**
 * @file dustwake.h
 * @brief dustwake's C API: a rotor's free-vortex wake in ground effect and the dust it lifts,
 *        stepped from a host program's frame loop (a flight simulator, a coupling master).
 *
 * This header is the library's stable interface (plain C99; the C++ headers may change
 * between minor versions). A simulation lives behind an opaque ::dw_sim handle made from a
 * TOML case (the same files as the `dustwake` command reads). Every function returns a
 * ::dw_status; results come back through out-parameters. No function prints, exits, aborts
 * or lets a C++ exception out. A call that fails changes nothing (except where a function
 * says otherwise), and dw_last_error() tells why.
 *
 * Units are SI everywhere: metres, seconds, kilograms, newtons, watts; angles in degrees
 * where a name says `deg`; the ground is the plane z = 0, +z up. Points and vectors are
 * packed x0 y0 z0 x1 y1 z1 ... (3 doubles per point). Rotors are numbered from 0 in the
 * order of the case's [[rotor]] tables (also from Fortran).
 *
 * Threads: a handle may be used by one thread at a time; separate handles are independent
 * and may step concurrently on different threads (each owns all of its state, its SUNDIALS
 * context included). A step runs OpenMP loops with `run.threads` threads (0: the calling
 * thread's OpenMP setting), each loop's own count: the host's OpenMP setting is never changed.
 *
 * Ownership: the library owns the handle (free it with dw_sim_destroy()) and every string it
 * returns; the caller owns every array it passes in, which the library reads or writes only
 * during the call.
 */
#ifndef DUSTWAKE_H
#define DUSTWAKE_H

#include <stddef.h>
#include <stdint.h>

#include "dustwake_export.h"
#include "dustwake_version.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The statuses, one list: X(name, value, message). The enum and dw_status_string() are both
 * generated from it, so a code and its message cannot drift apart. Values below zero are
 * errors.
 */
#define DW_STATUS_LIST(X)                                                                      \
  X(DW_OK, 0, "success")                                                                       \
  X(DW_DISCARD, 1, "step discarded: the state is as before the call; retry with a smaller step") \
  X(DW_ERR_NULL, -1, "a required handle or pointer is NULL")                                   \
  X(DW_ERR_ARGUMENT, -2, "an argument is not finite, out of range or of the wrong size")       \
  X(DW_ERR_CASE, -3, "the case is not valid TOML, breaks a rule of the case, or cannot be run") \
  X(DW_ERR_STATE, -4, "call out of order: re-entered from a callback, before the first step, or after a failure") \
  X(DW_ERR_NUMERICAL, -5, "numerical failure that could not be undone (the handle cannot step any more)") \
  X(DW_ERR_STOPPED_BY_CALLBACK, -6, "an event callback returned non-zero")                     \
  X(DW_ERR_IO, -7, "a file could not be read or written")                                      \
  X(DW_ERR_MEMORY, -8, "out of memory")                                                        \
  X(DW_ERR_INTERNAL, -9, "internal error (a bug in dustwake: please report it)")

#define DW_STATUS_ENUM_ENTRY_(name, value, message) name = value,
/**
 * What a call did. DW_DISCARD (> 0, not an error) is returned by dw_sim_step(),
 * dw_sim_step_budget() and dw_sim_advance_to() when an internal step failed numerically and the whole call was undone
 * (see dw_sim_advance_to()): the caller may retry with a smaller dt or changed controls.
 */
typedef enum dw_status { DW_STATUS_LIST(DW_STATUS_ENUM_ENTRY_) } dw_status;
#undef DW_STATUS_ENUM_ENTRY_

/** Where a dust cluster is (dw_sim_export_clusters()'s `state`). */
typedef enum dw_cluster_state {
  DW_CLUSTER_BED = 0,            /**< resting on the sediment bed, never moved */
  DW_CLUSTER_BOUNDARY_LAYER = 1, /**< moving inside the boundary layer, 0 < z < delta */
  DW_CLUSTER_AIRBORNE = 2,       /**< moving above the boundary layer */
  DW_CLUSTER_DEPOSITED = 3       /**< back at rest on the ground after a flight */
} dw_cluster_state;

/** Event kinds, as bits of the mask given to dw_sim_set_event_callback(). */
typedef enum dw_event_kind {
  DW_EVENT_ENTRAINMENT = 1, /**< clusters lifted off from rest (bed or deposited) */
  DW_EVENT_DEPOSITION = 2,  /**< clusters whose path reached the ground and stopped there */
  DW_EVENT_EXIT = 4,        /**< clusters that left the dust domain (their mass is "exited") */
  DW_EVENT_IMPACT = 8,      /**< paths that reached the ground (with [dust.bombardment]: craters) */
  DW_EVENT_REBOUND = 16,    /**< impacting clusters that left the ground again (Eq. 20) */
  DW_EVENT_EJECTION = 32,   /**< clusters of ejecta spawned at impacts (Eqs. 18-30) */
  DW_EVENT_MERGE = 64       /**< groups of clusters merged into two (SPEC 6) */
} dw_event_kind;
#define DW_EVENT_ALL 127

/** The opaque simulation handle. */
typedef struct dw_sim dw_sim;

/**
 * An event callback. Called after an internal step (see dw_sim_advance_to()) once for each
 * kind in the mask whose count in that step is not zero, in the order entrainment,
 * deposition, exit, impact, rebound, ejection, merge.
 * @param kind       one ::dw_event_kind
 * @param count      how many clusters it happened to in that step, > 0
 * @param time_s     the end of that internal step, s (dw_sim_time() during the call)
 * @param user_data  the pointer given to dw_sim_set_event_callback(), unchanged
 * @return 0 to go on; anything else stops the advance after this step (the remaining kinds of
 *         the step are not delivered; dw_sim_event_counts() still has them) and the call that
 *         stepped returns DW_ERR_STOPPED_BY_CALLBACK.
 * A callback may call the query functions on the handle (times, loads, velocity, clusters,
 * ledger, counts, event records: there, those of this step); a call that would change it
 * returns DW_ERR_STATE.
 */
typedef int (*dw_event_fn)(int kind, int64_t count, double time_s, void* user_data);

/* ---------------------------------------------------------------------------------------- */
/** @name Version and errors */
/**@{*/

/** The library's version as DW_VERSION_NUMBER (MAJOR * 10000 + MINOR * 100 + PATCH), so that a
 *  host can check that the header it was compiled with matches the library it runs with. */
DW_API int dw_version_number(void);
/** The library's version as "MAJOR.MINOR.PATCH"; a static string. */
DW_API const char* dw_version_string(void);
/** The fixed message of a status; a static string ("unknown dw_status" for other values). */
DW_API const char* dw_status_string(dw_status status);
/**
 * The message of the last failed call on `sim` (it names the function and, for a bad case,
 * the key, the value and the allowed range); "" if none has failed. With sim == NULL: the
 * last failure on this thread of a call that had no handle (a failed create, a NULL handle).
 * The string belongs to the library and stays valid until the next failing call on the same
 * handle (or thread) or dw_sim_destroy(). Never returns NULL.
 */
DW_API const char* dw_last_error(const dw_sim* sim);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Creating and destroying */
/**@{*/

/**
 * Makes a simulation from the text of a TOML case (the `dustwake` command's case format;
 * `dustwake check` validates one). Each rotor with `trim_thrust_N` is first trimmed out of
 * ground effect to that thrust (as `dustwake run` does: the case's wake without ground
 * images, 2 wake.turns revolutions of start-up and then 15 per held collective, at most 45
 * after the start-up, which can take seconds to minutes for a large wake); then every
 * collective is held where it is and the simulation starts at t = 0. `run.duration_s`,
 * `[output]` and `[ground_effect]` are not used: the caller drives time.
 * @param toml  NUL-terminated UTF-8 text
 * @param[out] sim  the new handle on success; NULL on failure
 * @return DW_OK; DW_ERR_NULL; DW_ERR_CASE (bad TOML, unknown key, value out of range, a case
 *         with neither a [[rotor]] nor [dust], which has nothing to simulate (an empty
 *         string among them), a trim that does not converge: dw_last_error(NULL) says
 *         which); DW_ERR_MEMORY.
 */
DW_API dw_status dw_sim_create_from_string(const char* toml, dw_sim** sim);
/** As dw_sim_create_from_string() from a file; DW_ERR_IO when `path` cannot be read. */
DW_API dw_status dw_sim_create_from_file(const char* path, dw_sim** sim);
/**
 * Frees a handle and everything it owns. NULL is a harmless no-op (DW_OK). From inside an
 * event callback of that handle it returns DW_ERR_STATE and frees nothing.
 */
DW_API dw_status dw_sim_destroy(dw_sim* sim);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Time
 * The wake is advanced only in whole internal steps of length dw_sim_internal_step() (the
 * emission step: `wake.azimuth_step_deg` of rotation of the fastest rotor; 5.9 ms for the
 * Bo105 at 424 rpm and 15 deg). The handle keeps two clocks: the *requested time*, the
 * caller's clock, which dw_sim_step(), dw_sim_advance_to() and dw_sim_step_budget() set;
 * and the *simulated time* dw_sim_time(), a whole number of internal steps, where the state
 * is. An advance to a target T takes internal steps while the next one ends at or before
 * T + 1e-9 s, so after dw_sim_step() and dw_sim_advance_to()
 *   dw_sim_time() <= requested time < dw_sim_time() + dw_sim_internal_step() + 1e-9 s,
 * and the remainder is carried into the next call: 60 Hz frames of 16.7 ms take 2 or 3 steps
 * of 5.9 ms each, and never drift from the caller's clock. With a time budget
 * (dw_sim_step_budget()) a call may stop before T, so the simulated time may lag the
 * requested time by more than one internal step (dw_sim_behind()); what holds always is
 *   dw_sim_time() <= requested time (+ 1e-9 s),
 * and the next call takes the steps still owed first. Dust moves in each internal step in
 * the air velocity at its start (one-way coupling: dust does not change the wake).
 */
/**@{*/

/**
 * Advances the requested time by dt_s (> 0, finite, s): dw_sim_advance_to(sim, requested +
 * dt_s).
 */
DW_API dw_status dw_sim_step(dw_sim* sim, double dt_s);
/**
 * Sets the requested time to t_s (finite, s; not before the requested time now, though up to
 * 1e-9 s before it counts as the requested time itself) and takes the
 * internal steps described above (possibly none). Before stepping it checks that every hub
 * stays above the ground (z > 0, when the case has ground images) at the start of each step
 * it would take; if not it returns DW_ERR_ARGUMENT and changes nothing (the message names
 * the first of those steps that would start at or below the ground, its time and the z).
 * @return DW_OK; DW_ERR_NULL; DW_ERR_ARGUMENT; DW_ERR_STATE (from a callback, or after a
 *         failure); DW_ERR_STOPPED_BY_CALLBACK (the steps before and including the one whose
 *         callback stopped are done and the requested time is set back to dw_sim_time());
 *         DW_DISCARD (an internal step failed numerically, e.g. the wake integrator needed
 *         more than `wake.max_substeps` steps: the whole call is undone, state and both
 *         clocks are as before it, and dw_last_error() says which step failed and why; the
 *         caller may retry with a smaller dt_s, which stops before the failing step, or after
 *         changing the controls. Callbacks may have been called for the undone steps);
 *         DW_ERR_MEMORY (out of memory inside a step; also undone);
 *         DW_ERR_NUMERICAL only where undoing itself failed: the state is then that of a
 *         half-done step, so every later call but dw_sim_destroy() and dw_last_error()
 *         returns DW_ERR_STATE.
 */
DW_API dw_status dw_sim_advance_to(dw_sim* sim, double t_s);
/** The simulated time, s: where the state is (a whole number of internal steps). */
DW_API dw_status dw_sim_time(const dw_sim* sim, double* t_s);
/** The requested time, s: the caller's clock, the sum of its dt_s (or its last target). */
DW_API dw_status dw_sim_requested_time(const dw_sim* sim, double* t_s);
/** The internal step, s. It changes only with dw_sim_set_rpm(). */
DW_API dw_status dw_sim_internal_step(const dw_sim* sim, double* dt_s);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Rotors
 * `rotor` is 0 .. dw_sim_rotor_count() - 1; any other value returns DW_ERR_ARGUMENT.
 */
/**@{*/

/** The number of rotors in the case. */
DW_API dw_status dw_sim_rotor_count(const dw_sim* sim, size_t* count);
/**
 * The loads of one rotor from the lifting-line solution of the last internal step (solved at
 * that step's start, dw_sim_loads_time()): instantaneous, not averaged.
 * @param[out] thrust_N   along the shaft axis (dw_sim_hub_attitude()'s `shaft_axis`: +z for a
 *                        level hub), N
 * @param[out] torque_Nm  shaft torque, N m
 * @param[out] power_W    shaft power Omega Q, W
 * @param[out] CT         thrust coefficient T / (rho pi R^2 (Omega R)^2)
 * @return DW_OK; DW_ERR_NULL (any pointer NULL); DW_ERR_ARGUMENT; DW_ERR_STATE before the
 *         first internal step (there are no loads yet).
 */
DW_API dw_status dw_sim_rotor_loads(const dw_sim* sim, size_t rotor, double* thrust_N,
                                    double* torque_Nm, double* power_W, double* CT);
/** Holds the collective pitch theta_0 (at r/R = rotor.collective_ref) at `collective_deg`,
 *  [-20, 40] deg, from the next internal step on. */
DW_API dw_status dw_sim_set_collective(dw_sim* sim, size_t rotor, double collective_deg);
/** The collective pitch the next internal step uses, deg (after creation: the trimmed one). */
DW_API dw_status dw_sim_collective(const dw_sim* sim, size_t rotor, double* collective_deg);
/**
 * Flies a rotor's hub: it is at `position_m` (m) at the requested time and moves from there in
 * a straight line with `velocity_mps` (m/s, each |component| <= 1000) until the next call.
 * The blades turn about the hub, their lift sees the hub's motion, and the wake is emitted
 * from where the blades are. Call it every frame with the aircraft's state (and
 * dw_sim_set_hub_attitude() with its attitude). A position that jumps away from the path of the previous call moves the blades at once and
 * stretches only the newest wake cell, so feed positions consistent with the velocities.
 * The dust bed and the dust domain stay where the case put them.
 * @return DW_ERR_ARGUMENT for a non-finite value or, with ground images, position z <= 0.
 */
DW_API dw_status dw_sim_set_hub_motion(dw_sim* sim, size_t rotor, const double position_m[3],
                                       const double velocity_mps[3]);
/** The hub's position at the requested time (m) and its velocity (m/s). */
DW_API dw_status dw_sim_hub_motion(const dw_sim* sim, size_t rotor, double position_m[3],
                                   double velocity_mps[3]);
/**
 * Tilts and turns a rotor's hub: at the requested time its attitude is roll, pitch, yaw
 * (`roll_pitch_yaw_deg`, deg, each finite and |.| <= 360) and it turns from there at the
 * constant `angular_velocity_rad_s` (rad/s, case frame, each |component| <= 100) until the
 * next call. Case frame: x forward, y left, z up; the hub frame is
 * R = Rz(yaw) Ry(-pitch) Rx(roll), so pitch > 0 is nose up and tilts the shaft (and the
 * thrust) aft, axis (-sin pitch, 0, cos pitch); roll > 0 is right side down, axis
 * (0, -sin roll, cos roll); yaw > 0 turns counterclockwise seen from above. The blades turn
 * in the hub plane, their sections see the frame's turning (w x r), the thrust of
 * dw_sim_rotor_loads() is along the shaft axis, and the wake is shed from where the blades
 * are. A hub created level stays level until this is called.
 * @return DW_ERR_ARGUMENT for a non-finite or out-of-range value.
 */
DW_API dw_status dw_sim_set_hub_attitude(dw_sim* sim, size_t rotor,
                                         const double roll_pitch_yaw_deg[3],
                                         const double angular_velocity_rad_s[3]);
/**
 * A rotor's attitude at the requested time (roll and yaw in (-180, 180], pitch in [-90, 90],
 * deg), its angular velocity (rad/s) and its unit shaft axis; any output may be NULL.
 */
DW_API dw_status dw_sim_hub_attitude(const dw_sim* sim, size_t rotor,
                                     double roll_pitch_yaw_deg[3],
                                     double angular_velocity_rad_s[3], double shaft_axis[3]);
/**
 * Sets a rotor's speed, (0, 1e5] rpm, from dw_sim_time() on (the blade azimuth is
 * continuous). The internal step becomes `wake.azimuth_step_deg` at the fastest rotor's new
 * speed, so the number of internal steps per frame changes with it.
 * @return DW_ERR_ARGUMENT for a non-finite or out-of-range rpm.
 */
DW_API dw_status dw_sim_set_rpm(dw_sim* sim, size_t rotor, double rpm);
/** A rotor's speed, rpm. */
DW_API dw_status dw_sim_rpm(const dw_sim* sim, size_t rotor, double* rpm);
/**
 * Holds a rotor's cyclic pitch from the next internal step on: the blade pitch is
 * theta = theta_0 + theta_1c cos psi + theta_1s sin psi (plus the twist), psi the blade's
 * azimuth measured in the hub frame from over the tail (-x) in the rotor's sense of rotation,
 * so psi = 90 deg is the advancing side in forward flight along +x. The blades are rigid (no
 * flapping or lag): the pitch changes the lift at once, and a cyclic gives a hub moment in
 * phase with it (theta_1c > 0, more lift over the tail: a nose-down pitch moment, +y in the
 * hub frame; theta_1s > 0 for a "ccw" rotor, more lift on the right: a moment rolling left
 * side down, -x). The case keys are rotor.N.cyclic_1c_deg and rotor.N.cyclic_1s_deg.
 * @param cyclic_1c_deg  theta_1c, [-20, 20] deg
 * @param cyclic_1s_deg  theta_1s, [-20, 20] deg
 * @return DW_ERR_ARGUMENT for a non-finite or out-of-range angle (nothing changes).
 */
DW_API dw_status dw_sim_set_cyclic(dw_sim* sim, size_t rotor, double cyclic_1c_deg,
                                   double cyclic_1s_deg);
/** The cyclic pitch the next internal step uses, deg (after creation: the case's). */
DW_API dw_status dw_sim_cyclic(const dw_sim* sim, size_t rotor, double* cyclic_1c_deg,
                               double* cyclic_1s_deg);

/** The frame of dw_sim_rotor_hub_loads()'s vectors. */
typedef enum dw_frame {
  DW_FRAME_WORLD = 0, /**< the case frame: x forward, y left, z up (the ground's normal) */
  DW_FRAME_HUB = 1    /**< the hub frame: x, y in the disk plane, z the shaft axis */
} dw_frame;

/** Which loads dw_sim_rotor_hub_loads() gives. */
typedef enum dw_loads_average {
  DW_LOADS_INSTANT = 0,         /**< the last internal step's (as dw_sim_rotor_loads()) */
  DW_LOADS_REVOLUTION_MEAN = 1  /**< the mean over the last completed turn of rotor 0 */
} dw_loads_average;

/**
 * The full hub loads of one rotor: the resultant of the blades' aerodynamic section forces
 * (lift and drag of every lifting-line panel) and its moment about the hub. In the hub frame
 * the components are the H force (x), the Y force (y) and the thrust (z, as
 * dw_sim_rotor_loads()); the roll (x) and pitch (y) moments and the yaw moment about the
 * shaft, which is -torque for a "ccw" rotor and +torque for a "cw" one (the air resists the
 * rotation). Instantaneous loads are those of the lifting line solved at the start of the
 * last internal step (dw_sim_time() - dw_sim_internal_step()); the blades' weight and
 * inertia are not included.
 * @param frame    a ::dw_frame
 * @param average  a ::dw_loads_average
 * @param[out] force_N    3 doubles, N
 * @param[out] moment_Nm  3 doubles, N m, about the hub
 * @return DW_OK; DW_ERR_NULL; DW_ERR_ARGUMENT (rotor, frame or average out of range);
 *         DW_ERR_STATE before the first internal step (DW_LOADS_INSTANT) or before the first
 *         completed revolution (DW_LOADS_REVOLUTION_MEAN).
 */
DW_API dw_status dw_sim_rotor_hub_loads(const dw_sim* sim, size_t rotor, int frame, int average,
                                        double force_N[3], double moment_Nm[3]);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Wind
 * The uniform wind of the case (`air.wind_mps`), changed at run time: it carries the wake's
 * free markers and its far wake, the blades' sections see it, dw_sim_velocity() adds it and
 * the dust moves in it (with `dust.velocity_grid`, the grid is sampled anew at the next dust
 * step after a change). It is part of the state (dw_sim_get_state()).
 */
/**@{*/

/**
 * Sets the wind, m/s (each component finite and |.| <= 100, the range of `air.wind_mps`),
 * from the next internal step on: the steps a later call takes, those that catch up a lag
 * behind the requested time (dw_sim_step_budget()) included. Setting the wind the handle
 * has changes nothing.
 * @return DW_OK; DW_ERR_NULL; DW_ERR_ARGUMENT (a component not finite or out of range: the
 *         message names it; nothing changed); DW_ERR_STATE (from a callback).
 */
DW_API dw_status dw_sim_set_wind(dw_sim* sim, const double wind_mps[3]);
/** The wind the next internal step uses, m/s (after creation: the case's `air.wind_mps`). */
DW_API dw_status dw_sim_wind(const dw_sim* sim, double wind_mps[3]);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Frames with a time budget
 * For a frame loop that must not stall: a step that gives up when its wall time runs out and
 * lets the simulated time fall behind the requested time, to catch up in later calls.
 */
/**@{*/

/**
 * Advances the requested time by dt_s (> 0, finite, s) as dw_sim_step() does, but takes the
 * internal steps it owes (to that requested time, a lag from earlier calls included) only
 * while the wall time since the call began (a steady clock) is below `max_wall_s` (>= 0,
 * finite, s), and always at least one when one is due, so that every frame makes progress.
 * It then returns DW_OK with the requested time advanced in full and dw_sim_time() where
 * the steps got: the lag, requested time - dw_sim_time(), may exceed one internal step. The
 * next call (dw_sim_step_budget(), dw_sim_step() or dw_sim_advance_to()) takes the steps
 * still owed first. The steps are those dw_sim_step() would take, one by one: a budgeted
 * run that has caught up is, bit for bit, the run without a budget. The budget is checked
 * between internal steps, so a call takes up to one internal step's time past it.
 * The checks before stepping (the hubs above the ground), the callbacks and the failures
 * (DW_DISCARD undoes the whole call, both clocks included) are those of
 * dw_sim_advance_to(), for the steps the call takes.
 * @param max_wall_s  the wall time the call may start internal steps in, s; 0: one step
 * @param[out] behind_s  the lag after the call, s, >= 0 (may be NULL; written on DW_OK only)
 * @return as dw_sim_advance_to(); DW_ERR_ARGUMENT also for a bad dt_s or max_wall_s.
 */
DW_API dw_status dw_sim_step_budget(dw_sim* sim, double dt_s, double max_wall_s,
                                    double* behind_s);
/**
 * How far the simulated time is behind the requested time, s: requested time -
 * dw_sim_time(), >= 0 (0 up to rounding when the last step ended within 1e-9 s past the
 * requested time). Below dw_sim_internal_step() without a budget; more only after
 * dw_sim_step_budget() stopped early.
 */
DW_API dw_status dw_sim_behind(const dw_sim* sim, double* behind_s);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Queries for a host
 * What a host's display or coupling needs besides the loads: a rotor's geometry and
 * controls, the dust in motion, and the time the loads belong to.
 */
/**@{*/

/**
 * A rotor's geometry and controls: the case's `radius_m`, `blades`, `chord_m`, the hub at
 * the requested time (m, as dw_sim_hub_motion()), the speed (rpm, as dw_sim_rpm()) and the
 * collective the next internal step uses (deg, as dw_sim_collective()). Any output may be
 * NULL to skip it.
 * @return DW_OK; DW_ERR_NULL (sim); DW_ERR_ARGUMENT (rotor out of range).
 */
DW_API dw_status dw_sim_rotor_geometry(const dw_sim* sim, size_t rotor, double* radius_m,
                                       int* blades, double* chord_m, double hub_m[3],
                                       double* rpm, double* collective_deg);
/**
 * The number of moving dust clusters: those in DW_CLUSTER_BOUNDARY_LAYER or
 * DW_CLUSTER_AIRBORNE state (the ones whose mass dw_sim_ledger() calls mobilised).
 */
DW_API dw_status dw_sim_moving_cluster_count(const dw_sim* sim, size_t* count);
/**
 * As dw_sim_export_clusters(), but only the moving clusters (DW_CLUSTER_BOUNDARY_LAYER and
 * DW_CLUSTER_AIRBORNE), in slot order: the full export with the resting ones left out. Any
 * array may be NULL to skip it.
 * @param capacity  length of each array given; if smaller than dw_sim_moving_cluster_count(),
 *                  DW_ERR_ARGUMENT and nothing is written
 */
DW_API dw_status dw_sim_export_moving_clusters(const dw_sim* sim, size_t capacity, double* x,
                                               double* y, double* z, double* u, double* v,
                                               double* w, double* diameter, double* weight,
                                               int* state);
/**
 * The time the loads of dw_sim_rotor_loads() belong to, s: the start of the last internal
 * step, where the lifting line was solved. It is dw_sim_time() - dw_sim_internal_step()
 * unless dw_sim_set_rpm() changed the internal step since.
 * @return DW_OK; DW_ERR_NULL; DW_ERR_STATE before the first internal step (no loads yet).
 */
DW_API dw_status dw_sim_loads_time(const dw_sim* sim, double* t_s);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Flow */
/**@{*/

/**
 * The air velocity at n points at dw_sim_time(): the wind plus the velocity induced by every
 * rotor's blades and wake, their ground images included. Cost: O(n x wake segments).
 * @param n    points; 0 is allowed (then the arrays may be NULL)
 * @param xyz  3 n doubles, m (finite)
 * @param[out] uvw  3 n doubles, m/s; may not overlap xyz
 */
DW_API dw_status dw_sim_velocity(const dw_sim* sim, size_t n, const double* xyz, double* uvw);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Dust
 * A case without a [dust] table has no clusters: the counts, the ledger and the
 * concentrations are all zero.
 */
/**@{*/

/** The number of dust clusters in the domain now (resting ones included). */
DW_API dw_status dw_sim_cluster_count(const dw_sim* sim, size_t* count);
/**
 * Copies every cluster into the caller's arrays, in the library's slot order (which changes
 * as clusters leave). Any array may be NULL to skip it.
 * @param capacity  length of each array given; if smaller than dw_sim_cluster_count(),
 *                  DW_ERR_ARGUMENT and nothing is written
 * @param[out] x,y,z     position, m
 * @param[out] u,v,w     velocity, m/s
 * @param[out] diameter  grain diameter, m
 * @param[out] weight    real grains the cluster stands for (0 for a tracer)
 * @param[out] state     ::dw_cluster_state
 */
DW_API dw_status dw_sim_export_clusters(const dw_sim* sim, size_t capacity, double* x, double* y,
                                        double* z, double* u, double* v, double* w,
                                        double* diameter, double* weight, int* state);
/**
 * Where the dust mass is, kg: initially, resting (bed and deposited), mobilised (boundary
 * layer and airborne) and gone out of the domain. resting + mobilised + exited = initial up
 * to rounding.
 */
DW_API dw_status dw_sim_ledger(const dw_sim* sim, double* initial_kg, double* resting_kg,
                               double* mobilised_kg, double* exited_kg);
/**
 * How often one kind of event (a single ::dw_event_kind bit) happened since t = 0.
 * @return DW_ERR_ARGUMENT when `kind` is not one bit of DW_EVENT_ALL.
 */
DW_API dw_status dw_sim_event_count(const dw_sim* sim, int kind, int64_t* count);
/** Events since t = 0: lift-offs from rest, depositions, exits from the domain. */
DW_API dw_status dw_sim_event_counts(const dw_sim* sim, int64_t* entrainments,
                                     int64_t* depositions, int64_t* exits);
/**
 * Dust mass concentration at n points, kg/m^3: the mass of the mobilised clusters (boundary
 * layer and airborne; resting ones are ground, not air) whose centres lie within `radius_m`
 * of the point, divided by the volume of the part of that sphere above the ground (the whole
 * sphere 4/3 pi r^3 when z >= r). It is a box-filter estimate: noisy where few clusters fall
 * inside, smooth but blurred for a large radius. Cost: O(n x clusters).
 * @param radius_m  sampling radius, (0, 1e4] m
 * @param n         points; 0 is allowed
 * @param xyz       3 n doubles, m, each z >= 0
 * @param[out] concentration_kg_m3  n doubles
 */
DW_API dw_status dw_sim_dust_concentration(const dw_sim* sim, double radius_m, size_t n,
                                           const double* xyz, double* concentration_kg_m3);
/**
 * Line of sight through the dust (SPEC 6a): for n directions from the eye point, the optical
 * depth tau = integral of sigma ds and the transmittance T = exp(-tau) (Beer-Lambert), with
 * sigma = sum of w Q_ext pi d^2 / 4 per unit volume of the mobilised clusters binned on cubic
 * cells of edge visibility.cell_m (Q_ext = visibility.extinction_efficiency). A ray ends at
 * `range_m` or where it reaches the ground, whichever is first. Without dust tau = 0, T = 1.
 * @param eye_m       3 doubles, m, z >= 0
 * @param n           directions; 0 is allowed
 * @param directions  3 n doubles, each direction not zero (it need not be of unit length)
 * @param range_m     the longest ray, (0, 1e5] m
 * @param[out] optical_depth  n doubles (may be NULL)
 * @param[out] transmittance  n doubles (may be NULL)
 */
DW_API dw_status dw_sim_line_of_sight(const dw_sim* sim, const double* eye_m, size_t n,
                                      const double* directions, double range_m,
                                      double* optical_depth, double* transmittance);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Events */
/**@{*/

/**
 * Registers `fn` for the event kinds in `mask` (bits of ::dw_event_kind, DW_EVENT_ALL for
 * every kind), replacing any earlier callback; fn == NULL (or mask == 0) removes it. The
 * events are counted per internal step (see ::dw_event_fn), not one call per cluster; each
 * event's detail is in its record (Event records, below).
 * @return DW_ERR_ARGUMENT for bits outside DW_EVENT_ALL.
 */
DW_API dw_status dw_sim_set_event_callback(dw_sim* sim, unsigned mask, dw_event_fn fn,
                                           void* user_data);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name Event records
 * Each event of the dust, one record each, as `dustwake run` writes them to events.csv
 * (docs/outputs.md): what happened, to which cluster, when, where, at what speed, and with
 * bombardment the crater and the ejecta. They are made only for the kinds switched on with
 * dw_sim_set_event_records() (none by default, and then the engine makes none: a host that
 * does not use them pays nothing); making them changes nothing in the simulation (loads,
 * clusters, counts and states are bit for bit those of a handle without them).
 *
 * The records held are those of the *last internal step* of the last dw_sim_step() or
 * dw_sim_advance_to() call, in time order (then in the order they happened): none if that
 * call took no internal step (or failed, or was undone with DW_DISCARD); inside an event
 * callback, those of the step whose counts the callback is being given. So a host that wants
 * the records of every internal step (a 60 Hz frame takes 2 or 3) reads them from an event
 * callback: in the callback for kind K, the records of kind K are exactly that step's (see
 * ::dw_event_record for merge), and each record is seen once. Per internal step and kind
 * switched on, the number of records equals the count ::dw_event_fn is given (for merge: the
 * sum of their `other_id`). Memory: one step's events, no more (there is no other cap).
 * dw_sim_set_state(), dw_sim_set_event_records() and a discarded call empty them. Neither
 * they nor the switch are part of the state: dw_sim_set_state() keeps this handle's switch,
 * and a handle from dw_sim_create_from_checkpoint() starts with them off.
 */
/**@{*/

/**
 * One event (a row of events.csv). Fields that do not apply to a kind are 0 (ids: -1).
 */
typedef struct dw_event_record {
  /** One ::dw_event_kind bit. */
  int kind;
  /** The cluster it happened to (ejection: the new cluster of ejecta; entrainment, impact,
   *  rebound, deposition, exit: the cluster that lifted off, reached the ground, left it,
   *  came to rest, left the domain), as in events.csv; -1 for merge (no one cluster). */
  int64_t cluster_id;
  /** ejection: the impacting cluster's id; merge: the number of groups merged (the
   *  callback's count for merge is their sum); -1 for the other kinds (events.csv: 0). */
  int64_t other_id;
  /** When it happened, s: entrainment at the step's start, impact, rebound, ejection and
   *  deposition at the time the path reached the ground inside the step, exit and merge at
   *  the step's end. */
  double time_s;
  /** Where the cluster was then, m (exit: outside the domain, at the step's end; 0 for
   *  merge). */
  double position_m[3];
  /** The cluster's velocity then, m/s: impact: before it; rebound and ejection: leaving the
   *  ground; deposition: 0 (at rest); 0 for merge. */
  double velocity_mps[3];
  /** Real grains the cluster stands for (0 for a tracer); merge: the clusters removed. */
  double weight;
  /** weight x grain mass, kg (0 for merge). */
  double mass_kg;
  /** impact with [dust.bombardment]: N_B, the grains ejected per impacting grain (Eq. 19);
   *  with dust.bombardment.splash = "energy" the impact's mean ejecta count over its
   *  rebound's outcome; 0 otherwise. */
  double ejected_grains;
  /** impact with [dust.bombardment]: the crater volume per impacting grain (Eq. 18), m^3;
   *  0 with the energy splash and otherwise. */
  double crater_volume_m3;
} dw_event_record;

/**
 * Switches the records on for the kinds in `mask` (bits of ::dw_event_kind, DW_EVENT_ALL for
 * every kind; 0 switches them off, the default), from the next internal step on. The records
 * held now are emptied. A case without [dust] has none, whatever the mask.
 * @return DW_OK; DW_ERR_NULL; DW_ERR_ARGUMENT for bits outside DW_EVENT_ALL; DW_ERR_STATE from
 *         inside an event callback.
 */
DW_API dw_status dw_sim_set_event_records(dw_sim* sim, unsigned mask);
/**
 * The number of records held now (see above); 0 while they are off.
 * @return DW_OK; DW_ERR_NULL (sim or count NULL).
 */
DW_API dw_status dw_sim_event_record_count(const dw_sim* sim, size_t* count);
/**
 * Copies the records first, first + 1, ... (0-based, time order) into `out`, at most
 * `capacity` of them, and how many it copied into `*written`: min(capacity, count - first),
 * so a host may read them all at once or in pages. May be called from an event callback.
 * @param first     the first record to copy, <= dw_sim_event_record_count()
 * @param capacity  the length of `out`, in records; 0 is allowed (then `out` may be NULL)
 * @param[out] out      capacity records (owned by the caller)
 * @param[out] written  the number copied
 * @return DW_OK; DW_ERR_NULL (sim or written NULL, or out NULL with capacity > 0);
 *         DW_ERR_ARGUMENT when first > dw_sim_event_record_count() (nothing written).
 */
DW_API dw_status dw_sim_event_records(const dw_sim* sim, size_t first, size_t capacity,
                                      dw_event_record* out, size_t* written);
/**@}*/

/* ---------------------------------------------------------------------------------------- */
/** @name State: checkpoints and roll-back
 * The state is everything a step changes: the wake, the blade kinematics and controls set
 * through this API (the wind among them), trim and revolution averages, every dust cluster, the bed, the random
 * streams, the counters and the ledger, and both clocks. It does not include the event
 * callback (a restored handle has the callback of the handle it is restored into, or none).
 * Restoring a state and stepping on gives, bit for bit, what the saved handle gives after
 * the save. Saving (dw_sim_state_size(), dw_sim_get_state(), dw_sim_save_checkpoint())
 * changes nothing: a run that saves a state every frame is, frame by frame and bit for bit,
 * the run that never saves (the wake integrator's step control is part of the state). A
 * state, and a checkpoint file, carries a format version and a CRC-32C checksum of its
 * contents, so that damage is refused (any single flipped bit, and any burst of up to 32).
 * The bytes are those of this build (byte order, sizes, format version): they are for
 * a restart on the same machine and version, not an archive format.
 */
/**@{*/

/** The size of the state now, bytes (it grows and shrinks with the wake and the dust). */
DW_API dw_status dw_sim_state_size(const dw_sim* sim, size_t* size);
/**
 * Copies the state into `buffer` (owned by the caller, `capacity` bytes) and its size into
 * `*size`. If capacity < the size, nothing is copied, `*size` is the size needed, and
 * DW_ERR_ARGUMENT is returned.
 */
DW_API dw_status dw_sim_get_state(const dw_sim* sim, void* buffer, size_t capacity,
                                  size_t* size);
/**
 * Restores a state from dw_sim_get_state() of a handle created from the same case text (this
 * handle, to roll back, or another). The buffer is read, not kept.
 * @return DW_OK; DW_ERR_NULL (sim or buffer NULL); DW_ERR_STATE (from a callback);
 *         DW_ERR_ARGUMENT (and nothing changed, the handle usable as before) when the bytes
 *         are not such a state: damaged (the checksum does not match), truncated, of another
 *         format version, case or build; the message says which.
 */
DW_API dw_status dw_sim_set_state(dw_sim* sim, const void* buffer, size_t size);
/**
 * Writes a checkpoint file: the case text the handle was created from and its state. The
 * file is written to a temporary name and renamed, so an existing checkpoint is replaced
 * whole or not at all.
 * @return DW_OK; DW_ERR_NULL; DW_ERR_IO when the file cannot be written, among others when
 *         its directory does not exist (no directory is created; the message names it).
 */
DW_API dw_status dw_sim_save_checkpoint(const dw_sim* sim, const char* path);
/**
 * Creates a new handle from a checkpoint file (dw_sim_save_checkpoint()): the case is read
 * from the file (no trim is run: the collectives are the saved ones) and the state restored.
 * @return as dw_sim_create_from_string(); DW_ERR_IO when the file cannot be read, is damaged
 *         (its checksum does not match) or truncated, or is not a checkpoint of this build and
 *         format version; the message says which.
 */
DW_API dw_status dw_sim_create_from_checkpoint(const char* path, dw_sim** sim);
/**@}*/

#ifdef __cplusplus
}
#endif

#endif /* DUSTWAKE_H */
