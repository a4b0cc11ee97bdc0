// One device's bits as running sums, slot by slot ("Bits and cache", docs/MODEL.md):
// rawU_k[n] and rawD_k[n] add up the bits each slot earns, U_k[n] = min(S_k, rawU_k[n]) is what
// the UAV has collected and D_k[n] = min(U_k[N], rawD_k[n]) what it has delivered (bits beyond
// S_k, or delivered beyond what was collected, count for nothing); the UAV holds
// U_k[n] - D_k[n-1] in slot n. The evaluator, the fading simulation and the mission view step
// these same sums in the same order, so that their numbers agree to the last bit. How the held
// bits are then summed over devices stays with each of them (the evaluator sums per slot, the
// simulation per increment, the view per device), since changing that order would change the
// rounding.
#pragma once

#include <algorithm>

namespace uavrelay::device_bits {

// rawU_k and U_k: add(bits earned in slot n) returns U_k[n].
class CollectedBits {
 public:
  explicit CollectedBits(double data_bits) : data_bits_(data_bits) {}
  double add(double slot_bits) {
    raw_ += slot_bits;
    return collected();
  }
  double raw() const { return raw_; }                              // rawU_k[n], not capped
  double collected() const { return std::min(data_bits_, raw_); }  // U_k[n]

 private:
  double data_bits_;  // S_k
  double raw_ = 0;
};

// rawD_k and D_k, once U_k[N] is known: delivered() before add() is D_k[n-1] (D_k[0] = 0),
// add(bits earned in slot n) returns D_k[n].
class DeliveredBits {
 public:
  explicit DeliveredBits(double collected_bits) : collected_bits_(collected_bits) {}
  double add(double slot_bits) {
    raw_ += slot_bits;
    return delivered();
  }
  double raw() const { return raw_; }                                   // rawD_k[n], not capped
  double delivered() const { return std::min(collected_bits_, raw_); }  // D_k[n]

 private:
  double collected_bits_;  // U_k[N]
  double raw_ = 0;
};

}  // namespace uavrelay::device_bits
