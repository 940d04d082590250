/* A flight simulator's frame loop over dustwake's C API: step the rotor at 60 Hz and read, each
 * frame, the thrust, the air velocity under the hub and the number of dust clusters; an event
 * callback counts the dust events (lift-offs, depositions, exits).
 *
 *   c_frame_loop CASE.toml [SECONDS]      (SECONDS defaults to 0.5)
 *
 * Prints one table row per frame and exits non-zero (with the library's message) as soon as
 * any call fails, or if the callback did not see every event the counters hold. Plain C99 that includes only dustwake.h: it is built with -std=c99
 * -Wall -Wextra -pedantic -Werror to keep the header free of C++. */
#include <stdio.h>
#include <stdlib.h>

#include "dustwake.h"

/* Reports a failed call with the handle's message and leaves. */
static int check(dw_status status, const dw_sim* sim, const char* what) {
  if (status == DW_OK) return 1;
  fprintf(stderr, "c_frame_loop: %s: %s (%s)\n", what, dw_last_error(sim),
          dw_status_string(status));
  return 0;
}

/* Counts the events the library reports (user_data is the running total). */
static int on_event(int kind, int64_t count, double time_s, void* user_data) {
  (void)kind;
  (void)time_s;
  *(int64_t*)user_data += count;
  return 0; /* go on */
}

int main(int argc, char** argv) {
  const double frame_s = 1.0 / 60.0;
  double seconds = 0.5, hub[3], hub_velocity[3], internal_s = 0.0, collective = 0.0;
  int64_t events = 0, entrainments = 0, depositions = 0, exits = 0;
  long frame, frames;
  dw_sim* sim = NULL;

  if (argc < 2 || argc > 3) {
    fprintf(stderr, "usage: c_frame_loop CASE.toml [SECONDS]\n");
    return 2;
  }
  if (argc == 3) seconds = atof(argv[2]);
  if (dw_version_number() != DW_VERSION_NUMBER) {
    fprintf(stderr, "c_frame_loop: header %s but library %s\n", DW_VERSION_STRING,
            dw_version_string());
    return 1;
  }
  if (!check(dw_sim_create_from_file(argv[1], &sim), NULL, "create")) return 1;
  if (!check(dw_sim_set_event_callback(sim, DW_EVENT_ENTRAINMENT | DW_EVENT_DEPOSITION | DW_EVENT_EXIT,
                                       on_event, &events),
             sim, "set_event_callback") ||
      !check(dw_sim_internal_step(sim, &internal_s), sim, "internal_step") ||
      !check(dw_sim_collective(sim, 0, &collective), sim, "collective") ||
      !check(dw_sim_hub_motion(sim, 0, hub, hub_velocity), sim, "hub_motion")) {
    dw_sim_destroy(sim);
    return 1;
  }
  printf("dustwake %s, internal step %.5f s, frame %.5f s, collective %.3f deg\n",
         dw_version_string(), internal_s, frame_s, collective);
  printf("%6s %8s %8s %11s %9s %11s %9s %10s\n", "frame", "t_s", "sim_t_s", "thrust_N", "CT",
         "w_mid_mps", "clusters", "events");

  frames = (long)(seconds / frame_s + 0.5);
  for (frame = 1; frame <= frames; ++frame) {
    double t = 0.0, thrust = 0.0, torque = 0.0, power = 0.0, ct = 0.0, uvw[3];
    /* Half-way between the hub and the ground, under the blades at 3/4 of the radius 4.912 m:
     * the downwash (on the shaft axis itself the root vortex turns the flow upward). */
    const double below[3] = {hub[0] + 0.75 * 4.912, hub[1], 0.5 * hub[2]};
    size_t clusters = 0;
    if (!check(dw_sim_step(sim, frame_s), sim, "step") ||
        !check(dw_sim_requested_time(sim, &t), sim, "requested_time") ||
        !check(dw_sim_rotor_loads(sim, 0, &thrust, &torque, &power, &ct), sim, "rotor_loads") ||
        !check(dw_sim_velocity(sim, 1, below, uvw), sim, "velocity") ||
        !check(dw_sim_cluster_count(sim, &clusters), sim, "cluster_count")) {
      dw_sim_destroy(sim);
      return 1;
    }
    {
      double sim_t = 0.0;
      if (!check(dw_sim_time(sim, &sim_t), sim, "time")) {
        dw_sim_destroy(sim);
        return 1;
      }
      printf("%6ld %8.4f %8.4f %11.1f %9.6f %11.3f %9lu %10lld\n", frame, t, sim_t, thrust, ct,
             uvw[2], (unsigned long)clusters, (long long)events);
    }
  }
  if (!check(dw_sim_event_counts(sim, &entrainments, &depositions, &exits), sim, "event_counts")) {
    dw_sim_destroy(sim);
    return 1;
  }
  printf("events: %lld lift-offs, %lld depositions, %lld exits; the callback saw %lld\n",
         (long long)entrainments, (long long)depositions, (long long)exits, (long long)events);
  if (!check(dw_sim_destroy(sim), NULL, "destroy")) return 1;
  return events == entrainments + depositions + exits ? 0 : 1;
}
