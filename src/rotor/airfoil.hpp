// Section aerodynamics: the 2-D lift and drag polar of one blade section (SPEC 1).
#pragma once

#include "dustwake/case.hpp"

namespace dustwake::rotor {

struct SectionCoefficients {
  double cl;  ///< lift coefficient
  double cd;  ///< drag coefficient
};

/// Lift from the linear polar cl = a (alpha - alpha_0), held at cl_max / cl_min past stall;
/// drag from the hover polar cd = cd0 + cd1 alpha + cd2 alpha^2 (Leishman, Principles of
/// Helicopter Aerodynamics, sec. 7.7). alpha_rad: angle of attack, rad.
SectionCoefficients section_coefficients(const AirfoilPolar& polar, double alpha_rad);

}  // namespace dustwake::rotor
