// Consumer of the installed dustwake package: parses the embedded default case and reports
// the library version and the number of rotors. Exits 0 when the default case has one rotor.
#include <cstdio>
#include <exception>

#include <dustwake/case.hpp>
#include <dustwake/version.hpp>

int main() {
  try {
    const dustwake::Case c =
        dustwake::parse_case(dustwake::default_case_text(), {}, "<default>");
    std::printf("dustwake %s: default case has %zu rotor(s)\n", DUSTWAKE_VERSION_STRING,
                c.rotors.size());
    return c.rotors.size() == 1 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dustwake consumer: %s\n", e.what());
    return 1;
  }
}
