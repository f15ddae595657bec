// rdsl runtime: what a generated program provides to its `main` (src/main.cpp).
#pragma once

#include "rdsl_runtime/runtime.hpp"

namespace rdsl_generated {

/// The robot the program was generated for (joints, limits, states, controllers).
rdsl_rt::RobotDescription robot_description();

/// Run the program's top-level statements on `rt` (its motions go to rt's executor).
void run_program(rdsl_rt::Runtime& rt);

}  // namespace rdsl_generated
