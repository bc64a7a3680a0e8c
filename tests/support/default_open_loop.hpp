#pragma once
// The default problem's open loop (60 m/s, 2000 m, lambda = rho = 0), evaluated once and shared
// by the analysis tests.
#include "morphfq/analysis/open_loop.hpp"

namespace morphfq::test {

/// The default problem's aircraft trimmed, linearised and assessed at its flight condition.
const OpenLoopResult& default_open_loop();

}  // namespace morphfq::test
