// Text output of the command-line program (see report.hpp).
#include "cli/report.hpp"

#include <cstdarg>
#include <cstdio>
#include <sstream>

namespace dustwake::cli {
namespace {

// printf-style formatting into a std::string: the tables need fixed column widths.
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
std::string fmt(const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(n > 0 ? std::size_t(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

std::string describe_rotor(const RotorSpec& r) {
  std::string s = fmt("%s: %d blades, R %.3g m, %.4g rpm, hub z/R %.3g, ", r.name.c_str(),
                      r.blades, r.radius_m, r.rpm, r.hub_m[2] / r.radius_m);
  if (r.collective_deg) s += fmt("collective %.3g deg", *r.collective_deg);
  if (r.trim_thrust_N) s += fmt("trimmed OGE to %.6g N", *r.trim_thrust_N);
  return s;
}

}  // namespace

std::string describe_case(const Case& c) {
  std::ostringstream os;
  os << c.rotors.size() << (c.rotors.size() == 1 ? " rotor" : " rotors");
  for (std::size_t i = 0; i < c.rotors.size(); ++i)
    os << (i == 0 ? " (" : "; ") << describe_rotor(c.rotors[i])
       << (i + 1 == c.rotors.size() ? ")" : "");
  os << fmt(", %.4g s", c.run.duration_s);
  if (!c.rotors.empty()) os << fmt(" (%.3g turns)", c.run.duration_s * c.rotors.front().rpm / 60.0);
  os << fmt(", wake %.3g turns at %.3g deg (%s)", c.wake.turns, c.wake.azimuth_step_deg,
            c.wake.trailed == TrailedModel::tip_root ? "tip_root" : "full_sheet");
  os << (c.ground.images ? ", ground images on" : ", no ground");
  if (c.ground_effect) {
    os << ", ground-effect sweep at z/R";
    for (std::size_t i = 0; i < c.ground_effect->z_over_R.size(); ++i)
      os << (i == 0 ? " " : ", ") << fmt("%g", c.ground_effect->z_over_R[i]);
  }
  return os.str();
}

void print_run_report(std::ostream& os, const Case& c, const RunResult& r,
                      const std::string& out_dir) {
  if (r.interrupted) os << "interrupted: results below cover what finished\n";
  if (!r.rotors.empty()) {
    os << fmt("%-16s %12s %10s %11s %15s %7s\n", "rotor", "thrust N", "CT", "power kW",
              "collective deg", "kappa");
    for (std::size_t i = 0; i < r.rotors.size() && i < c.rotors.size(); ++i) {
      const RotorResult& q = r.rotors[i];
      os << fmt("%-16.16s %12.1f %10.6f %11.2f %15.3f %7.3f\n", c.rotors[i].name.c_str(),
                q.thrust_N, q.CT, q.power_W / 1e3, q.collective_deg, q.induced_power_factor);
    }
    const GroundwashResult& g = r.groundwash;
    os << fmt("groundwash at z = %.3g m: max mean speed %.2f m/s at r/R = %.2f, under the hub "
              "%.2f m/s (%.2g turns averaged)\n",
              g.bl_thickness_m, g.max_mean_speed_mps, g.r_of_max_over_R, g.under_hub_max_mps,
              g.averaged_turns);
  }
  if (r.ground_effect) {
    const GroundEffectResult& ge = *r.ground_effect;
    os << fmt("ground effect, T/T_OGE (T_OGE = %.1f N, P_OGE induced = %.2f kW):\n",
              ge.oge_thrust_N, ge.oge_induced_power_W / 1e3);
    os << fmt("  %6s %12s %8s %17s %18s %9s\n", "z/R", "const power", "+- se",
              "const collective", "Cheeseman-Bennett", "diff %");
    bool unconverged = false;
    for (const GroundEffectPoint& p : ge.points) {
      unconverged = unconverged || !p.power_trim_converged;
      os << fmt("  %6.3g %11.4f%c %8.4f %17.4f %18.4f %9.2f\n", p.z_over_R,
                p.thrust_ratio_constant_power, p.power_trim_converged ? ' ' : '*',
                p.thrust_ratio_constant_power_standard_error,
                p.thrust_ratio_constant_collective, p.cheeseman_bennett,
                100.0 * p.relative_difference_constant_power);
    }
    if (unconverged)
      os << "  * P_OGE more than 20 % from the constant-collective power: T_cp extrapolated\n";
  }
  os << fmt("outputs in %s (%ld steps, %.3g s simulated, wall time %.1f s)\n", out_dir.c_str(),
            r.steps, r.sim_time_s, r.wall_time_s);
}

}  // namespace dustwake::cli
