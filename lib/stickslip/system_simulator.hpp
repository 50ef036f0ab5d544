// The event-driven, exact simulator of a LinearSystem (n DOFs, several contacts). Each segment is
// a joint domain followed by its closed-form flow (linear_flow.hpp); its end is the first time any
// slipping contact's relative velocity reaches 0 or any stuck contact's needed force reaches ±s,
// bracketed on the closed form in steps and located by Boost's toms748 (never by ODE
// integration). At a switching point the next joint domain follows the one-mass rules contact by
// contact (lib/simulator.cpp): a slipping contact reaching w = 0 sticks unless the force needed
// to hold it lies beyond the static limit on the other side, where it crosses; a stick ends
// towards the side whose limit its force reaches. With one contact this is the one-mass
// simulator's sequence of maps (0 stick, 1 w > 0, 2 w < 0).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "stickslip/linear_system.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip {

struct SystemState {
  Eigen::VectorXd x, v;  // displacements and velocities of the n DOFs
  double phase = 0.0;    // Ω t
};

// The start of a segment in joint domain `domain`.
struct SystemSwitchingPoint {
  JointDomain domain;
  int contact = -1;       // the contact whose switch started it (0-based; -1: the run's start)
  Eigen::VectorXd x, v;
  double phase = 0.0;     // not reduced
  double duration = 0.0;  // of the segment, as a phase length (0 until it ends)
};

struct SystemSample {
  double t = 0.0;
  Eigen::VectorXd x, v;
  JointDomain domain;
};

struct SystemSteadyState {
  SteadyKind kind = SteadyKind::unsettled;
  std::vector<JointDomain> maps{};               // one period's joint domains, in application order
  int periods = 0;                               // N
  std::vector<SystemSwitchingPoint> points{};
  double closure = 0.0;
  std::string reason{};
};

struct SystemSimulation {
  std::vector<SystemSwitchingPoint> points{};
  std::vector<SystemSample> samples{};
  SystemSteadyState steady{};
  SystemState final_state{};
  JointDomain final_domain{};
  SimulationStop stop = SimulationStop::end_of_time;
  std::string message{};
  double simulated_periods = 0.0;
};

// The run period in time: 2π/Ω when forced; unforced, the slowest free oscillation's 2π/√λ_min(K_1, M).
double run_period(const LinearSystem& s);

// Throws InputError on an invalid system, options or initial state. The options' progress
// observer and min_quiet_periods apply as for one mass; max_switches bounds the segments.
SystemSimulation simulate(const LinearSystem& s, const SystemState& initial, const SimulateOptions& options = {});

// The steady state of a sequence of switching points: the last repeats of n segments close in
// their joint domains, every x and v (relative to 1 + |value|) and phase (by whole periods N).
SystemSteadyState detect_steady_state(const std::vector<SystemSwitchingPoint>& points, const SimulateOptions& options,
                                      bool autonomous = false);

}  // namespace stickslip
