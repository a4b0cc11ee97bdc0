// validate(): every rule a scenario must meet (docs/MODEL.md, docs/FILES.md), checked on the struct so
// that files, the generator and code-built scenarios all pass the same gate. Problems name the
// field as the file spells it and state values in the file's units (Mbit, dBm).
#include <algorithm>
#include <cmath>
#include <map>

#include "model/json_io.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

namespace {

using json_io::number_text;

// Relative slack on the reachability test, so that an end point placed exactly at the reach
// (e.g. computed in floating point) is not rejected for rounding.
constexpr double kReachRelativeSlack = 1e-9;

class Checker {
 public:
  std::vector<InputProblem> problems;

  void add(const std::string& path, const std::string& message) { problems.push_back({path, message}); }

  // Finite and > 0. `shown` is the value in the file's unit, `unit` its suffix in messages.
  bool positive(const std::string& path, double value, double shown, const std::string& unit = "") {
    if (!finite(path, value, shown, unit)) return false;
    if (value > 0) return true;
    add(path, "must be > 0, got " + number_text(shown) + unit);
    return false;
  }
  bool positive(const std::string& path, double value) { return positive(path, value, value); }

  bool non_negative(const std::string& path, double value, double shown, const std::string& unit = "") {
    if (!finite(path, value, shown, unit)) return false;
    if (value >= 0) return true;
    add(path, "must be >= 0, got " + number_text(shown) + unit);
    return false;
  }

  bool finite(const std::string& path, double value, double shown, const std::string& unit = "") {
    if (std::isfinite(value) && std::isfinite(shown)) return true;
    add(path, "must be a finite number, got " + number_text(shown) + unit);
    return false;
  }

  bool finite_position(const std::string& path, Vec2 p) {
    if (std::isfinite(p.x) && std::isfinite(p.y)) return true;
    add(path, "must be a finite position, got [" + number_text(p.x) + ", " + number_text(p.y) + "]");
    return false;
  }
};

// Powers live in W inside and in dBm in files: a non-positive power has no dBm, so the
// message states the watts.
bool check_power(Checker& check, const std::string& path, double watt) {
  if (!check.finite(path, watt, watt, " W")) return false;
  if (watt > 0) return true;
  check.add(path, "must be > 0 W (a finite dBm value), got " + number_text(watt) + " W");
  return false;
}

// The ranges of docs/FILES.md ("Ranges"): wide enough for any physical scenario, narrow enough
// that every SNR, rate and bit count the model computes is a finite, normal double (the
// extremes combined give SNRs between 1e-215 and 1e120). Beyond them the arithmetic ends in
// inf or NaN and the solvers, the bound and the evaluator would have nothing sound to say.
constexpr double kMaxCoordinateM = 1e15;
constexpr double kMinAltitudeM = 1e-3, kMaxAltitudeM = 1e8;
constexpr double kMaxSpeedMps = 1e9, kMaxSlotS = 1e6;
constexpr double kMaxBandwidthHz = 1e15;
constexpr double kMaxPathlossExponent = 10;
constexpr double kMaxAbsDb = 300;  // powers (dBm), noise (dBm), omega_0, rho_RSI, Rician K (dB)
constexpr double kMaxDataMbit = 1e15, kMaxCacheMbit = 1e18;

// Reports `shown` outside [low, high]; values that already failed (non-finite, wrong sign) are
// reported once, by their own check.
void check_range(Checker& check, const std::string& path, double shown, double low, double high,
                 const std::string& unit) {
  if (!std::isfinite(shown) || (shown >= low && shown <= high)) return;
  check.add(path, "must be between " + number_text(low) + unit + " and " + number_text(high) + unit + ", got " +
                      number_text(shown) + unit + " (the range of docs/FILES.md)");
}

// The upper end only, for a value whose lower end (> 0 or >= 0) is a rule of its own.
void check_at_most(Checker& check, const std::string& path, double shown, double high, const std::string& unit) {
  if (!std::isfinite(shown) || shown <= high) return;
  check.add(path, "must be at most " + number_text(high) + unit + ", got " + number_text(shown) + unit +
                      " (the range of docs/FILES.md)");
}

void check_position_range(Checker& check, const std::string& path, Vec2 p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
  if (std::fabs(p.x) <= kMaxCoordinateM && std::fabs(p.y) <= kMaxCoordinateM) return;
  check.add(path, "each coordinate must be within +-" + number_text(kMaxCoordinateM) + " m, got [" + number_text(p.x) +
                      ", " + number_text(p.y) + "] (the range of docs/FILES.md)");
}

// A power or gain in dB(m): only when it is a finite positive linear value (else its own check
// has reported it).
void check_db_range(Checker& check, const std::string& path, double linear, bool dbm) {
  if (!(linear > 0) || !std::isfinite(linear)) return;
  check_range(check, path, dbm ? watt_to_dbm(linear) : linear_to_db(linear), -kMaxAbsDb, kMaxAbsDb, dbm ? " dBm" : " dB");
}

void check_ranges(Checker& check, const Scenario& s) {
  check_at_most(check, "slot_s", s.slot_s, kMaxSlotS, " s");
  check_position_range(check, "gateway_m", s.gateway_m);
  if (s.altitude_m > 0) check_range(check, "uav.altitude_m", s.altitude_m, kMinAltitudeM, kMaxAltitudeM, " m");
  check_at_most(check, "uav.max_speed_mps", s.max_speed_mps, kMaxSpeedMps, " m/s");
  check_position_range(check, "uav.start_m", s.start_m);
  check_position_range(check, "uav.end_m", s.end_m);
  check_db_range(check, "uav.power_dbm", s.uav_power_w, true);
  check_at_most(check, "uav.cache_mbit", s.cache_bits / 1e6, kMaxCacheMbit, " Mbit");
  check_at_most(check, "channel.bandwidth_hz", s.bandwidth_hz, kMaxBandwidthHz, " Hz");
  check_db_range(check, "channel.noise_dbm", s.noise_w, true);
  check_db_range(check, "channel.ref_gain_db", s.ref_gain, false);
  check_at_most(check, "channel.pathloss_exponent", s.pathloss_exponent, kMaxPathlossExponent, "");
  check_db_range(check, "channel.rsi_db", s.rsi, false);  // 0 (null) is allowed and has no dB
  check_db_range(check, "channel.rician_k_db", s.rician_k, false);
  for (std::size_t k = 0; k < s.devices.size() && k < static_cast<std::size_t>(kMaxDevices); ++k) {
    const Device& d = s.devices[k];
    const std::string path = "devices[" + std::to_string(k) + "]";
    check_position_range(check, path + ".position_m", d.position_m);
    check_at_most(check, path + ".data_mbit", d.data_bits / 1e6, kMaxDataMbit, " Mbit");
    check_db_range(check, path + ".power_dbm", d.power_w, true);
  }
}

}  // namespace

std::vector<InputProblem> validate(const Scenario& s) {
  Checker check;

  if (const std::string bad = json_io::control_character_problem(s.name); !bad.empty()) check.add("name", bad);
  const bool slots_ok = s.slots >= 2 && s.slots <= kMaxSlots;
  if (s.slots < 2) check.add("slots", "must be >= 2, got " + std::to_string(s.slots));
  if (s.slots > kMaxSlots)
    check.add("slots", "must be <= " + std::to_string(kMaxSlots) + " (the most uavrelay plans for), got " +
                           std::to_string(s.slots));
  const bool slot_s_ok = check.positive("slot_s", s.slot_s);
  check.finite_position("gateway_m", s.gateway_m);

  check.positive("uav.altitude_m", s.altitude_m);
  const bool speed_ok = check.positive("uav.max_speed_mps", s.max_speed_mps);
  const bool start_ok = check.finite_position("uav.start_m", s.start_m);
  const bool end_ok = check.finite_position("uav.end_m", s.end_m);
  check_power(check, "uav.power_dbm", s.uav_power_w);
  check.non_negative("uav.cache_mbit", s.cache_bits, s.cache_bits / 1e6);

  check.positive("channel.bandwidth_hz", s.bandwidth_hz);
  check_power(check, "channel.noise_dbm", s.noise_w);
  if (check.finite("channel.ref_gain_db", s.ref_gain, s.ref_gain) && !(s.ref_gain > 0))
    check.add("channel.ref_gain_db", "must be > 0 as a linear gain (a finite dB value), got " + number_text(s.ref_gain));
  check.positive("channel.pathloss_exponent", s.pathloss_exponent);
  // 0 is allowed for both (perfect cancellation, Rayleigh fading): files write it as null.
  check.non_negative("channel.rsi_db", s.rsi, s.rsi, " (linear)");
  check.non_negative("channel.rician_k_db", s.rician_k, s.rician_k, " (linear)");
  check.non_negative("channel.rate_threshold_mbps", s.rate_threshold_bps, s.rate_threshold_bps / 1e6);

  // The UAV must be able to fly from q_I to q_F in N - 1 slots at speed V.
  if (slots_ok && slot_s_ok && speed_ok && start_ok && end_ok) {
    const double distance = std::hypot(s.end_m.x - s.start_m.x, s.end_m.y - s.start_m.y);
    const double reach = s.max_speed_mps * s.slot_s * (s.slots - 1);
    if (distance > reach * (1 + kReachRelativeSlack))
      check.add("uav.end_m", "unreachable: it is " + number_text(distance) + " m from uav.start_m, but the UAV flies at most " +
                                 number_text(reach) + " m (max_speed_mps " + number_text(s.max_speed_mps) + " * slot_s " +
                                 number_text(s.slot_s) + " * (slots - 1) " + std::to_string(s.slots - 1) + ")");
  }

  if (s.devices.empty()) check.add("devices", "must list at least 1 device, got none");
  if (s.num_devices() > kMaxDevices)
    check.add("devices", "must list at most " + std::to_string(kMaxDevices) + " devices, got " +
                             std::to_string(s.num_devices()));
  else if (slots_ok && static_cast<double>(s.num_devices()) * s.slots > kMaxDeviceSlots)
    check.add("devices", "devices * slots must be <= " + number_text(kMaxDeviceSlots) + " (a plan holds 4 numbers per device and slot), got " +
                             std::to_string(s.num_devices()) + " * " + std::to_string(s.slots));
  std::map<std::string, std::size_t> first_index_of_id;
  for (std::size_t k = 0; k < s.devices.size(); ++k) {
    const Device& d = s.devices[k];
    const std::string path = "devices[" + std::to_string(k) + "]";
    if (d.id.empty()) {
      check.add(path + ".id", "must be a non-empty string");
    } else if (const std::string bad = json_io::control_character_problem(d.id); !bad.empty()) {
      check.add(path + ".id", bad);
    } else {
      const auto [it, inserted] = first_index_of_id.emplace(d.id, k);
      if (!inserted)
        check.add(path + ".id", "duplicate id " + json_io::Json(d.id).dump() + " (already used by devices[" +
                                    std::to_string(it->second) + "])");
    }
    check.finite_position(path + ".position_m", d.position_m);
    if (check.positive(path + ".data_mbit", d.data_bits, d.data_bits / 1e6) && d.data_bits < kMinDataBits)
      check.add(path + ".data_mbit", "must be >= " + number_text(kMinDataBits / 1e6) + " (1 bit), got " +
                                         number_text(d.data_bits / 1e6));
    check_power(check, path + ".power_dbm", d.power_w);

    // Window 1 <= s_k <= e_k <= N; each bound is reported once, against what it violates.
    const bool start_ok_k = d.start_slot >= 1;
    if (!start_ok_k) check.add(path + ".start_slot", "must be >= 1, got " + std::to_string(d.start_slot));
    if (s.slots >= 1 && d.end_slot > s.slots)
      check.add(path + ".end_slot", "must be <= slots (" + std::to_string(s.slots) + "), got " + std::to_string(d.end_slot));
    else if (start_ok_k && d.end_slot < d.start_slot)
      check.add(path + ".end_slot", "must be >= start_slot (" + std::to_string(d.start_slot) + "), got " +
                                        std::to_string(d.end_slot));
  }
  if (s.hd_last_uplink_slot != 0) {
    int last_end = 0;
    for (const Device& d : s.devices) last_end = std::max(last_end, d.end_slot);
    if (s.hd_last_uplink_slot < last_end || s.hd_last_uplink_slot > s.slots)
      check.add("hd_last_uplink_slot", "must be 0 or in [" + std::to_string(last_end) + ", " +
                                           std::to_string(s.slots) + "] (last end_slot, slots), got " +
                                           std::to_string(s.hd_last_uplink_slot));
  }
  check_ranges(check, s);
  return check.problems;
}

void require_valid(const Scenario& scenario) {
  auto problems = validate(scenario);
  if (!problems.empty()) throw InputError(std::move(problems));
}

}  // namespace uavrelay
