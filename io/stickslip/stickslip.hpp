// The umbrella header: the whole library. Finer headers per layer live beside it.
#pragma once

#include "stickslip/error.hpp"
#include "stickslip/flight_map.hpp"
#include "stickslip/flow.hpp"
#include "stickslip/force_criteria.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/stick_map.hpp"

#include "stickslip/admissibility.hpp"
#include "stickslip/equation_system.hpp"
#include "stickslip/grammar.hpp"
#include "stickslip/rewrite.hpp"
#include "stickslip/shooting.hpp"
#include "stickslip/structure.hpp"

#include "stickslip/arclength.hpp"
#include "stickslip/atlas.hpp"
#include "stickslip/ceres_solver.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/event_curve.hpp"
#include "stickslip/events.hpp"
#include "stickslip/newton.hpp"
#include "stickslip/regions.hpp"
#include "stickslip/seeding.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/stability.hpp"
#include "stickslip/sweep.hpp"

#include "stickslip/branch_io.hpp"
#include "stickslip/provenance.hpp"
#include "stickslip/scene.hpp"
