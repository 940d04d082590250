/* A flight simulator's 60 Hz frame loop over dustwake's C API: the Bo105 hovers at hub height
 * 3R (R = 4.912 m) for 1 s, then flies straight down to 0.5R in 10 s (1.23 m/s) at constant
 * collective, over a bed of 100 um dust.
 *
 *   c_coupling [CASE.toml [SECONDS [BUDGET_MS [WIND_MPS]]]]
 *
 * CASE.toml defaults to the installed examples/landing_approach.toml; SECONDS (default 11, the
 * whole flight) stops the same flight early, for a quick check. Each frame it sets the hub's
 * position and velocity, steps 1/60 s and reads the thrust; every 30 frames (0.5 s) it prints
 * one row. With BUDGET_MS a frame steps as a simulator with a hard frame budget would
 * (dw_sim_step_budget(): internal steps only while the frame's wall time is below BUDGET_MS,
 * at least one; the simulation may then fall behind the frame clock and catch up later, so
 * the rows depend on the machine); without it, dw_sim_step(). WIND_MPS (default 0) is a wind
 * along +x that the weather sets at the start of the descent (dw_sim_set_wind()). The row:
 *   t_s         the caller's clock at the end of the row's frames
 *   z_over_R    the hub height over R, averaged over the row's frames
 *   thrust_N    the thrust averaged over the row's frames (a 4-bladed rotor's instantaneous
 *               thrust ripples with the emission step; half a second is 3.5 rotor turns)
 *   gain        thrust_N / T_OGE, once T_OGE is known (t = 2.5 s). T_OGE is the mean
 *               thrust over t = 1.5 to 2.5 s, the descent's second half second to its
 *               second and a half (z from 2.94R to 2.69R, where Cheeseman-Bennett's ground
 *               effect is under 0.9%; the first half second lets the wake take up the
 *               descent): out of ground effect at the same descent rate. The descent itself
 *               raises the thrust at constant collective, the air coming up through the
 *               disk (about 10% over the hover at 1.23 m/s), which a hover reference would
 *               count as ground effect.
 *   CB_eq1      Cheeseman-Bennett's T_IGE/T_OGE = 1/(1 - (R/4z)^2) at the row's height (at
 *               constant power; at constant collective the gain is smaller, see
 *               tests/test_capi_landing.cpp)
 *   T_ahead     transmittance through the dust from the pilot's eye (1.0 m forward of and
 *               1.0 m below the hub) straight ahead, over 100 m
 *   T_30down    the same 30 deg below the horizon (the ray ends on the ground)
 *   lifted      lift-offs of dust clusters so far (counted by an event callback; a cluster
 *               that came down again can lift off again)
 *   behind_s    how far the simulation is behind the frame clock at the row's end (under one
 *               internal step, 5.9 ms, without BUDGET_MS; dw_sim_behind())
 *   pitch_Nm    the hub's pitch moment over the last rotor turn (dw_sim_rotor_hub_loads(), hub
 *               frame): what a flight model adds to the airframe's moments. The pilot's cyclic
 *               (dw_sim_set_cyclic()) is held at zero here, so it stays near zero.
 * Exits non-zero, with the library's message, as soon as a call fails, or if the callback
 * missed an event. Plain C99 that includes only dustwake.h. */
#include <stdio.h>
#include <stdlib.h>

#include "dustwake.h"

#ifndef DEFAULT_CASE
#define DEFAULT_CASE "landing_approach.toml"
#endif

static const double frame_s = 1.0 / 60.0;
static const double radius_m = 4.912; /* the case's rotor radius */
static const double hover_s = 1.0, descent_s = 10.0;
static const double z_start_over_R = 3.0, z_end_over_R = 0.5;
/* T_OGE: the mean thrust from reference_start_s to reference_end_s after the descent starts. */
static const double reference_start_s = 0.5, reference_end_s = 1.5;

/* The hub height the flight plan puts at time t, m: hover, then a constant descent rate. */
static double planned_height(double t) {
  const double top = z_start_over_R * radius_m, bottom = z_end_over_R * radius_m;
  if (t <= hover_s) return top;
  if (t >= hover_s + descent_s) return bottom;
  return top + (bottom - top) * (t - hover_s) / descent_s;
}

/* Cheeseman & Bennett's ratio of thrust in to out of ground effect at constant power. */
static double cheeseman_bennett(double z_over_R) {
  const double a = 1.0 / (4.0 * z_over_R);
  return 1.0 / (1.0 - a * a);
}

/* Reports a failed call with the handle's message; returns 0 then, 1 on success. */
static int check(dw_status status, const dw_sim* sim, const char* what) {
  if (status == DW_OK) return 1;
  fprintf(stderr, "c_coupling: %s: %s (%s)\n", what, dw_last_error(sim),
          dw_status_string(status));
  return 0;
}

/* dw_event_fn: adds the count of lifted clusters to the int64_t that user_data points to. */
static int count_lift_offs(int kind, int64_t count, double time_s, void* user_data) {
  (void)kind; /* registered for DW_EVENT_ENTRAINMENT only */
  (void)time_s;
  *(int64_t*)user_data += count;
  return 0; /* go on */
}

int main(int argc, char** argv) {
  const char* case_path = argc > 1 ? argv[1] : DEFAULT_CASE;
  const double seconds = argc > 2 ? atof(argv[2]) : hover_s + descent_s;
  const double budget_s = argc > 3 ? atof(argv[3]) * 1e-3 : -1.0; /* < 0: no budget */
  const double wind_mps = argc > 4 ? atof(argv[4]) : 0.0;
  /* Straight ahead (+x) and 30 deg down: (cos 30, 0, -sin 30). */
  const double directions[6] = {1.0, 0.0, 0.0, 0.8660254037844386, 0.0, -0.5};
  const long frames = (long)(seconds / frame_s + 0.5), row_frames = 30;
  long frame, in_row = 0;
  double t_oge = 0.0, sum_thrust = 0.0, sum_z = 0.0, sum_reference = 0.0, collective = 0.0;
  long reference_frames = 0;
  int64_t lifted = 0, lifted_counted = 0;
  dw_sim* sim = NULL;

  if (argc > 5 || !(seconds > 0.0) || (argc > 3 && !(budget_s >= 0.0))) {
    fprintf(stderr, "usage: c_coupling [CASE.toml [SECONDS > 0 [BUDGET_MS >= 0 [WIND_MPS]]]]\n");
    return 2;
  }
  if (dw_version_number() != DW_VERSION_NUMBER) {
    fprintf(stderr, "c_coupling: header %s but library %s\n", DW_VERSION_STRING,
            dw_version_string());
    return 1;
  }
  if (!check(dw_sim_create_from_file(case_path, &sim), NULL, "create")) return 1;
  if (!check(dw_sim_set_event_callback(sim, DW_EVENT_ENTRAINMENT, count_lift_offs, &lifted),
             sim, "set_event_callback") ||
      !check(dw_sim_collective(sim, 0, &collective), sim, "collective"))
    goto fail;
  printf("dustwake %s: %s, collective held at %.3f deg\n", dw_version_string(), case_path,
         collective);
  printf("%6s %8s %9s %7s %7s %8s %8s %7s %8s %8s\n", "t_s", "z_over_R", "thrust_N", "gain",
         "CB_eq1", "T_ahead", "T_30down", "lifted", "behind_s", "pitch_Nm");

  for (frame = 0; frame < frames; ++frame) {
    const double t0 = frame * frame_s, t1 = t0 + frame_s;
    /* The aircraft's state at the start of the frame, its velocity held over the frame: the
     * position the plan gives at t0 and the velocity that reaches the plan's point at t1. */
    const double hub[3] = {0.0, 0.0, planned_height(t0)};
    const double hub_velocity[3] = {0.0, 0.0, (planned_height(t1) - planned_height(t0)) / frame_s};
    double thrust = 0.0, torque = 0.0, power = 0.0, ct = 0.0;
    if (frame == (long)(hover_s / frame_s + 0.5)) { /* the descent starts: the weather's wind */
      const double wind[3] = {wind_mps, 0.0, 0.0};
      if (!check(dw_sim_set_wind(sim, wind), sim, "set_wind")) goto fail;
    }
    if (!check(dw_sim_set_hub_motion(sim, 0, hub, hub_velocity), sim, "set_hub_motion") ||
        !check(dw_sim_set_cyclic(sim, 0, 0.0, 0.0), sim, "set_cyclic") || /* the pilot's stick */
        !check(budget_s >= 0.0 ? dw_sim_step_budget(sim, frame_s, budget_s, NULL)
                               : dw_sim_step(sim, frame_s),
               sim, "step") ||
        !check(dw_sim_rotor_loads(sim, 0, &thrust, &torque, &power, &ct), sim, "rotor_loads"))
      goto fail;
    sum_thrust += thrust;
    sum_z += 0.5 * (hub[2] + planned_height(t1));
    if (t0 >= hover_s + reference_start_s - 1e-9 && t1 <= hover_s + reference_end_s + 1e-9) {
      sum_reference += thrust;
      if (++reference_frames == (long)((reference_end_s - reference_start_s) / frame_s + 0.5))
        t_oge = sum_reference / reference_frames;
    }
    if (++in_row < row_frames && frame + 1 < frames) continue;

    {
      const double mean_thrust = sum_thrust / in_row, z_over_R = sum_z / in_row / radius_m;
      double position[3], velocity[3], eye[3], transmittance[2], t = 0.0, behind = 0.0;
      double force[3], moment[3];
      if (!check(dw_sim_requested_time(sim, &t), sim, "requested_time") ||
          !check(dw_sim_rotor_hub_loads(sim, 0, DW_FRAME_HUB, DW_LOADS_REVOLUTION_MEAN, force,
                                        moment), sim, "rotor_hub_loads") ||
          !check(dw_sim_behind(sim, &behind), sim, "behind") ||
          !check(dw_sim_hub_motion(sim, 0, position, velocity), sim, "hub_motion"))
        goto fail;
      eye[0] = position[0] + 1.0; /* the pilot's eye: 1.0 m forward, 1.0 m below the hub */
      eye[1] = position[1];
      eye[2] = position[2] - 1.0;
      if (!check(dw_sim_line_of_sight(sim, eye, 2, directions, 100.0, NULL, transmittance), sim,
                 "line_of_sight"))
        goto fail;
      if (t_oge > 0.0)
        printf("%6.2f %8.3f %9.1f %7.4f %7.4f %8.4f %8.4f %7lld %8.4f %8.1f\n", t, z_over_R,
               mean_thrust, mean_thrust / t_oge, cheeseman_bennett(z_over_R), transmittance[0],
               transmittance[1], (long long)lifted, behind, moment[1]);
      else
        printf("%6.2f %8.3f %9.1f %7s %7.4f %8.4f %8.4f %7lld %8.4f %8.1f\n", t, z_over_R,
               mean_thrust, "-", cheeseman_bennett(z_over_R), transmittance[0],
               transmittance[1], (long long)lifted, behind, moment[1]);
    }
    in_row = 0;
    sum_thrust = sum_z = 0.0;
  }
  if (t_oge > 0.0)
    printf("T_OGE = %.1f N: the mean thrust from %.1f to %.1f s into the descent\n", t_oge,
           reference_start_s, reference_end_s);

  if (!check(dw_sim_event_count(sim, DW_EVENT_ENTRAINMENT, &lifted_counted), sim, "event_count"))
    goto fail;
  if (!check(dw_sim_destroy(sim), NULL, "destroy")) return 1;
  if (lifted != lifted_counted) {
    fprintf(stderr, "c_coupling: the callback saw %lld lift-offs, the counter has %lld\n",
            (long long)lifted, (long long)lifted_counted);
    return 1;
  }
  return 0;

fail:
  dw_sim_destroy(sim);
  return 1;
}
