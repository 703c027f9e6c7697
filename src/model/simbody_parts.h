// The Simbody objects a SimbodyModel is made of, for a caller that steps the very same system itself
// (the benchmark's bare Simbody loop, tests/bench/overhead_bench.cc, the floor a flight's cost is
// measured against). Unlike model/simbody_model.h this header includes Simbody's.
#pragma once

#include <Simbody.h>

#include "model/simbody_model.h"

namespace hummingbird {

struct SimbodyParts {
  const SimTK::MultibodySystem& system;
  const SimTK::MobilizedBody& body;  // The vehicle, on its Free mobilizer.
  SimTK::Integrator& integrator;     // The run's own (initialize() set its accuracy and limits).
  // The held spin rates the rotor forces read (the command, with motor lag).
  const SimTK::Measure_<SimTK::Vec4>::Variable& sigma;
};
SimbodyParts simbody_parts(SimbodyModel& model);

}  // namespace hummingbird
