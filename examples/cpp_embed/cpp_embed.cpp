// dustwake's C++ API in a few lines: load a case (by default the one built into the library,
// examples/bo105_hige.toml: the Bo105 hovering at z/R = 1), step it, and print the rotor's
// mean loads over each turn.
//
//   cpp_embed [CASE.toml [REVOLUTIONS]]      (REVOLUTIONS defaults to 3)
//
// A rotor with trim_thrust_N starts from the blade-element estimate of its collective and is
// trimmed toward that thrust once per turn (the C API trims first and then holds instead).
// Exits non-zero with the library's message when it throws (a bad case, a failed step). The
// C++ headers may change between minor versions; dustwake.h is the stable interface.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

#include <dustwake/case.hpp>
#include <dustwake/simulation.hpp>
#include <dustwake/version.hpp>

int main(int argc, char** argv) {
  try {
    const dustwake::Case c = argc > 1 ? dustwake::load_case_file(argv[1])
                                      : dustwake::parse_case(dustwake::default_case_text(), {}, "<default>");
    const int revolutions = argc > 2 ? std::atoi(argv[2]) : 3;
    if (c.rotors.empty()) throw std::runtime_error(c.source + " has no rotor");
    dustwake::Simulation sim(c);
    std::printf("dustwake %s: %s, %zu rotor(s), step %.5f s\n", DUSTWAKE_VERSION_STRING,
                c.source.c_str(), sim.rotor_count(), sim.dt());
    std::printf("%4s %7s %10s %9s %10s %9s %8s\n", "turn", "t_s", "thrust_N", "CT", "power_W",
                "coll_deg", "markers");
    for (int turn = 1; turn <= revolutions; ++turn) {
      while (sim.time() < turn * sim.revolution_period() - 1e-9) sim.step();
      const dustwake::RotorResult mean = sim.revolution_mean().front();  // rotor 0, last turn
      std::printf("%4d %7.4f %10.1f %9.6f %10.0f %9.4f %8zu\n", turn, sim.time(), mean.thrust_N,
                  mean.CT, mean.power_W, mean.collective_deg, sim.markers());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cpp_embed: %s\n", e.what());
    return 1;
  }
}
