// The embedded default case text (generated from examples/bo105_hige.toml by CMake).
#pragma once
#include "dustwake/case.hpp"
