// dustwake::Simulation: the rotors and their free-vortex wake in ground effect, stepped in time.
//
// One step t -> t + dt (dt = the wake's emission step, wake.azimuth_step_deg of rotation):
//  1. the lifting line of every blade is solved against the current wake (Newton's method
//     on the bound circulation, all rotors together), giving the loads;
//  2. every blade emits a row of wake markers carrying that circulation;
//  3. SUNDIALS ARKODE moves all free markers with the local velocity (wind + induced, the
//     ground by images) from t to t + dt;
//  4. markers older than wake.turns rotor turns are dropped (the prescribed far wake of
//     wake.far_wake_turns continues each filament beyond them).
// The dust steps with the wake in dustwake::Engine (engine.hpp), which calls step().
// A Simulation owns all of its state: separate simulations never touch each other. Not
// thread-safe for concurrent calls on one object; const queries may run concurrently.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/state.hpp"

namespace dustwake {

/// Instantaneous loads of one rotor at the last solved step.
struct RotorResult {
  double thrust_N = 0.0;          ///< along the shaft axis (+z for a level hub)
  double torque_Nm = 0.0;
  double power_W = 0.0;           ///< shaft power Omega Q
  double induced_power_W = 0.0;
  double profile_power_W = 0.0;
  double CT = 0.0;                ///< T / (rho pi R^2 (Omega R)^2)
  double CP = 0.0;
  double collective_deg = 0.0;    ///< theta_0 at rotor.collective_ref
  double induced_power_factor = 0.0;  ///< kappa = P_induced / (T v_h), v_h = sqrt(T/(2 rho A))
  /// The blades' aerodynamic force, N, and its moment about the hub, N m, in the case frame.
  Vec3Array force_N{}, moment_Nm{};
  /// The same in the hub frame (x, y in the disk plane, z the shaft axis): H and Y forces and
  /// the thrust; roll and pitch moments and the yaw moment -Q ("ccw") or +Q ("cw").
  Vec3Array hub_force_N{}, hub_moment_Nm{};
};

/// A wake filament as a polyline (for snapshots): points in m, per-segment values.
struct FilamentSnapshot {
  std::vector<std::array<double, 3>> points;
  std::vector<double> gamma;        ///< circulation along the polyline, m^2/s
  std::vector<double> core_radius;  ///< m
  int rotor = 0;
};

/// See Simulation::save_state().
enum class StateSave { exact, undisturbed };

/// Which quantity a rotor's collective is trimmed to, once per rotor revolution.
enum class TrimTarget { none, thrust, induced_power };

class Simulation {
 public:
  /// Builds the simulation at t = 0, its wake as wake.start says: Landgrebe's prescribed hover
  /// wake (the default) or none (impulsive start). Each rotor's collective
  /// is rotor.collective_deg, or for a rotor with trim_thrust_N the blade-element estimate
  /// with that thrust as the trim target (use trim_and_hold() in engine.hpp to trim first
  /// and hold). Throws CaseError if the case cannot be simulated.
  explicit Simulation(const Case& c);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void step();                       ///< advances by dt()
  double time() const;               ///< s
  double dt() const;                 ///< s
  long steps() const;
  double revolution_period() const;  ///< s, of rotor 0 (or dt when there is no rotor)
  /// The start of the last step, s: the time rotor_results() were solved at (0 before the
  /// first step; it stays put when set_rpm() changes dt()).
  double loads_time() const;

  std::vector<RotorResult> rotor_results() const;
  std::size_t rotor_count() const;
  void set_collective_deg(std::size_t rotor, double collective_deg);
  double collective_deg(std::size_t rotor) const;  ///< theta_0 used by the next step, deg
  /// Sets `rotor`'s cyclic pitch theta_1c, theta_1s (deg) from the next step on
  /// (rotor::PitchControls: theta = theta_0 + theta_1c cos psi + theta_1s sin psi).
  void set_cyclic_deg(std::size_t rotor, double cyclic_1c_deg, double cyclic_1s_deg);
  std::array<double, 2> cyclic_deg(std::size_t rotor) const;  ///< theta_1c, theta_1s, deg

  /// Flies `rotor`'s hub: from now on it passes through `position_m` at time `at_time_s` and
  /// moves with the constant `velocity_mps` (the blades, their loads and the wake they emit
  /// follow). at_time_s may differ from time() (a caller's clock that runs ahead of the
  /// stepped time by part of a step); the hub is where this straight line puts it at each
  /// step. The caller checks that the hub stays above the ground (z > 0) with images on.
  void set_hub_motion(std::size_t rotor, double at_time_s, const Vec3Array& position_m,
                      const Vec3Array& velocity_mps);
  Vec3Array hub_position(std::size_t rotor, double time_s) const;  ///< m, at time_s
  Vec3Array hub_velocity(std::size_t rotor) const;                 ///< m/s
  /// Tilts and turns `rotor`'s hub: at `at_time_s` its attitude is `roll_pitch_yaw_deg` and
  /// from then on it turns at the constant `angular_velocity_rad_s` (case frame). The angles
  /// (case frame x forward, y left, z up) make the hub frame R = Rz(yaw) Ry(-pitch) Rx(roll):
  /// pitch > 0 is nose up and tilts the shaft aft, axis (-sin pitch, 0, cos pitch); roll > 0
  /// is right side down, axis (0, -sin roll, cos roll); yaw turns the frame counterclockwise
  /// seen from above. The blades turn in the hub plane about the shaft axis, their sections
  /// see the frame's motion, and the wake is shed from where they are.
  void set_hub_attitude(std::size_t rotor, double at_time_s, const Vec3Array& roll_pitch_yaw_deg,
                        const Vec3Array& angular_velocity_rad_s);
  /// `rotor`'s attitude at time_s as roll, pitch, yaw, deg (pitch in [-90, 90], the others in
  /// (-180, 180]), and its angular velocity, rad/s.
  Vec3Array hub_attitude_deg(std::size_t rotor, double time_s) const;
  Vec3Array hub_angular_velocity(std::size_t rotor) const;
  /// Unit shaft axis of `rotor` at time_s (the sense of its thrust), case frame.
  Vec3Array shaft_axis(std::size_t rotor, double time_s) const;
  /// Sets `rotor`'s speed (> 0) from time() on; the blade azimuth stays continuous. dt()
  /// becomes wake.azimuth_step_deg at the fastest rotor's new speed, and the revolution mean
  /// (and any trim) starts a new revolution.
  void set_rpm(std::size_t rotor, double rpm);
  double rpm(std::size_t rotor) const;
  /// Trims `rotor`'s collective toward `value` (N for thrust, W for induced power), updated
  /// once per revolution from the revolution's mean. TrimTarget::none holds the collective.
  void set_trim_target(std::size_t rotor, TrimTarget target, double value);
  /// True when the last full revolution's mean was within `tolerance` (relative) of target.
  bool trim_converged(std::size_t rotor, double tolerance) const;
  /// Mean loads over the last completed revolution of rotor 0.
  std::vector<RotorResult> revolution_mean() const;

  /// Sets the uniform wind, m/s, from the next step on: it carries the free markers and the
  /// far wake, the blade sections see it, and velocity() (so the dust) adds it. Part of the
  /// state (save_state()). The caller checks the range (air.wind_mps: each |.| <= 100).
  void set_wind(const Vec3Array& wind_mps);
  Vec3Array wind() const;  ///< m/s: air.wind_mps until set_wind()

  /// Air velocity (wind + induced by all wakes and blades, images included), m/s, at the n
  /// points (3 n doubles each, x0 y0 z0 x1 ...).
  void velocity(const double* points, std::size_t n, double* velocity) const;

  /// The whole dynamic state (dustwake/state.hpp): what a Simulation built from the same case
  /// needs to step on exactly as this one would, the wake integrator's step control included
  /// (marker_integrator.hpp). Saving changes nothing: a Simulation that saves steps on bit for
  /// bit as one that does not, and so does a copy loaded from the state. `how` is kept for
  /// source compatibility; both values give the same bytes.
  std::string save_state(StateSave how = StateSave::exact) const;
  /// Restores a state from save_state() of a Simulation of the same case. Throws StateError
  /// (and changes nothing) for bytes that are not one.
  void load_state(const std::string& bytes);

  std::size_t markers() const;       ///< free wake markers now
  long rhs_evaluations() const;      ///< ARKODE right-hand-side calls so far
  std::vector<FilamentSnapshot> wake_snapshot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Trims every rotor that has trim_thrust_N out of ground effect (images off) with the case's
/// wake: a per-revolution controller through the wake's start-up (its first 2 wake.turns
/// revolutions, never judged), then the collectives held, 3 revolutions to settle and the
/// mean thrust of the next 12 giving each rotor a Newton step, repeated until every such mean
/// is within 3% of its target (10% for the last hold there is room for), in at most
/// `max_revolutions` turns after the start-up (each hold takes 15, so at least 15). Returns
/// the collective of every rotor, deg (rotors with collective_deg keep theirs); its thrust is
/// the target within the 12-revolution mean's scatter (docs/validation.md, "Trim out of
/// ground effect"). Throws CaseError if a trim does not converge. `should_stop`, polled
/// every revolution, ends the trim early with the collectives so far.
std::vector<double> trim_collectives_out_of_ground_effect(
    const Case& c, double max_revolutions = 45.0,
    const std::function<bool()>& should_stop = {});

}  // namespace dustwake
