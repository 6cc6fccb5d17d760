// One step of the thesis' backstepping law and of the sampled LQR, built against the
// installed airsusp::control alone. Prints the two commands.

#include <cstdio>

#include "airsusp/control/backstepping.hpp"
#include "airsusp/control/lqr.hpp"

int main() {
  const airsusp::physics::ActivePlantParams plant;
  const airsusp::control::BacksteppingController law(plant, {});
  const double p0 = airsusp::physics::static_pressure_Pa(plant);
  const airsusp::physics::ActiveState x{0.01, 0.0, 0.0, 0.0, p0};
  const airsusp::control::BacksteppingOutput out = law.evaluate(x, 0.0, airsusp::control::ComfortBand{});
  std::printf("backstepping %.6g V\n", out.command_V);
  airsusp::control::DesignModel design;
  design.plant = plant;
  airsusp::control::LqrController lqr(design, {}, 5.0, 10.0);
  const airsusp::control::ControlDecision d = lqr.step({0.0, x}, 1e-3);
  std::printf("lqr %.6g V\n", d.command_V);
  return 0;
}
