// Using the uavrelay library: read a scenario and a plan, evaluate the plan against docs/MODEL.md,
// print whether it is valid and which devices it serves.
//   example_evaluate SCENARIO.json PLAN.json
// Built by examples/CMakeLists.txt with: target_link_libraries(example PRIVATE uavrelay::uavrelay)
#include <iostream>

#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: " << argv[0] << " SCENARIO.json PLAN.json\n";
    return 2;
  }
  try {
    const uavrelay::Scenario scenario = uavrelay::read_scenario(argv[1]);
    const uavrelay::Plan plan = uavrelay::read_plan(argv[2]);
    const uavrelay::Evaluation evaluation = uavrelay::evaluate(scenario, plan);  // checks the shape too

    std::cout << "valid: " << (evaluation.valid ? "yes" : "no") << "\n"
              << "served: " << evaluation.served << " of " << scenario.num_devices() << "\n"
              << "total throughput: " << evaluation.total_throughput_bits / 1e6 << " Mbit\n";
    for (const auto& device : evaluation.devices)
      if (device.served) std::cout << "  served " << device.id << "\n";
    for (const auto& violation : evaluation.violations) std::cout << "  " << violation.constraint << ": " << violation.message << "\n";
    return evaluation.valid ? 0 : 1;
  } catch (const uavrelay::InputError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 2;
  }
}
