// Arbitrary host bytes sent to the PATRIOT simulator must never crash it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/acquisition/polhemus_simulator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plantkit;
  PolhemusSimulatorOptions o;
  o.presses = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0.2)};
  PolhemusSimulator sim(o);
  double t = 0;
  for (size_t i = 0; i < size; i += 7) {
    sim.HandleInput(std::string(reinterpret_cast<const char*>(data + i),
                                std::min<size_t>(7, size - i)),
                    t);
    t += 0.05;
    sim.Tick(t);
  }
  return 0;
}
