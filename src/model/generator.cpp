// Random scenarios for the paper's experiments: docs/MODEL.md defaults, docs/PAPER.md presets, and
// key=value overrides for the sweeps. The draws use std::mt19937_64 (its output sequence is
// fixed by the C++ standard) with our own mapping to ranges, because the standard
// distributions differ between library implementations; the same request therefore gives the
// same scenario, byte for byte, on any machine. See docs/FILES.md for every value.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <optional>
#include <random>

#include "model/json_io.hpp"
#include "model/text_number.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

namespace {

using json_io::Json;
using json_io::number_text;

// Upper bounds that keep a typo (K=2000000) from allocating for minutes: the scenario's
// own limits (scenario.hpp).

// Everything a preset fixes and a --set may change. Units as in the keys (dBm, dB, Mbit).
struct GeneratorParams {
  int devices = 20;  // K
  int slots = 70;    // N
  double area_m = 500;
  double data_min_mbit = 10, data_max_mbit = 70;
  int start_min = 2, start_max = 15;
  int end_min = 25, end_max = 50;
  double cache_mbit = 1000;
  double uav_power_dbm = 18;
  double device_power_dbm = 10;
  double bandwidth_hz = 20e6;
  std::optional<double> noise_dbm;  // unset: -174 + 10 log10(B)
  double slot_s = 0.5;
  double max_speed_mps = 50;
  double altitude_m = 100;
  double pathloss_exponent = 2.4;
  double ref_gain_db = -30;
  double rsi_db = -80;
  double rician_k_db = 10;
  double rate_threshold_mbps = 0;  // Figure 4's r_thresh (0 = none)
  // Unset: from the area rule GW (0, x), q_I (x, x - 300), q_F (300, 0).
  std::optional<double> gateway_x, gateway_y, start_x, start_y, end_x, end_y;
  std::optional<std::string> name;  // unset: "<preset>-seed<S>"
};

struct Preset {
  const char* name;
  void (*apply)(GeneratorParams&);  // changes from the docs/MODEL.md defaults
};

// docs/PAPER.md rows; a figure with several curves carries its first (or only named) curve.
const std::vector<Preset>& presets() {
  static const std::vector<Preset> table = {
      {"paper-default", [](GeneratorParams&) {}},
      {"fig3",
       [](GeneratorParams& p) {
         p.area_m = 700;
         p.data_min_mbit = 10, p.data_max_mbit = 55;
         p.uav_power_dbm = 19;
       }},
      // Fig. 4 sweeps C and a rate threshold that is not a scenario parameter: defaults.
      // Fig. 4: curves r_thresh 0.5 and 1.2 (Mbit/s per uplink slot, docs/ALGORITHM.md).
      {"fig4", [](GeneratorParams& p) { p.rate_threshold_mbps = 0.5; }},
      // Fig. 5 sweeps C with curves per P_U; 20 dBm is the curve the paper names; r_thresh 0.5.
      {"fig5", [](GeneratorParams& p) { p.uav_power_dbm = 20; p.rate_threshold_mbps = 0.5; }},
      {"fig6",
       [](GeneratorParams& p) {
         p.slots = 80;
         p.device_power_dbm = 15;
         p.start_min = 2, p.start_max = 20;
         p.data_min_mbit = 10, p.data_max_mbit = 55;
         p.end_min = 40, p.end_max = 45;  // first curve; the others go up to [65, 70]
       }},
      {"fig7",
       [](GeneratorParams& p) {
         p.bandwidth_hz = 5e6;
         p.start_min = 2, p.start_max = 20;
         p.end_min = 30, p.end_max = 55;
         p.data_min_mbit = 10, p.data_max_mbit = 30;  // the curve the paper quotes numbers for
       }},
      {"fig8",
       [](GeneratorParams& p) {
         p.bandwidth_hz = 10e6;
         p.device_power_dbm = 15;
         p.end_min = 25, p.end_max = 55;
         // S_k curves are not listed in the paper: the default [10, 70] Mbit.
       }},
      // Fig. 9 sweeps P_U with curves per e_k; [40, 50] is the curve the paper names.
      {"fig9", [](GeneratorParams& p) { p.end_min = 40, p.end_max = 50; }},
      {"fig10",
       [](GeneratorParams& p) {
         p.data_min_mbit = 20, p.data_max_mbit = 70;
         p.bandwidth_hz = 10e6;
         p.start_min = 2, p.start_max = 20;
         p.end_min = 30, p.end_max = 45;
         // area is the x-axis (500..900): the default 500 here, --set area=... for a sweep.
       }},
      {"fig11",
       [](GeneratorParams& p) {
         p.area_m = 700;
         p.start_min = 2, p.start_max = 20;
         p.end_min = 45, p.end_max = 55;
         // B is the x-axis: the default 20 MHz here.
       }},
      // Fleets (docs/MODEL.md "Fleets"): an area one UAV cannot cover in time. The UAVs
      // themselves (M, spread, band shares) are added by generate_fleet_scenario.
      {"fleet",
       [](GeneratorParams& p) {
         p.area_m = 1000;
         p.devices = 60;
         p.slots = 120;
         p.start_min = 2, p.start_max = 25;
         p.end_min = 45, p.end_max = 85;
       }},
  };
  return table;
}

// ---- --set keys ----

enum class ValueKind { DeviceCount, SlotCount, SlotIndex, Positive, NonNegative, Finite, Text };

struct KeySpec {
  const char* key;
  const char* meaning;
  ValueKind kind;
  std::function<void(GeneratorParams&, double)> set_number;  // for numeric kinds
};

const std::vector<KeySpec>& key_specs() {
  using P = GeneratorParams;
  static const std::vector<KeySpec> table = {
      {"K", "number of devices", ValueKind::DeviceCount, [](P& p, double v) { p.devices = static_cast<int>(v); }},
      {"N", "number of slots", ValueKind::SlotCount, [](P& p, double v) { p.slots = static_cast<int>(v); }},
      {"area", "side x of the square area (m); re-applies the area rule to GW, start and end unless set",
       ValueKind::Positive, [](P& p, double v) { p.area_m = v; }},
      {"data_min_mbit", "smallest S_k drawn (Mbit)", ValueKind::Positive, [](P& p, double v) { p.data_min_mbit = v; }},
      {"data_max_mbit", "largest S_k drawn (Mbit)", ValueKind::Positive, [](P& p, double v) { p.data_max_mbit = v; }},
      {"start_min", "smallest s_k drawn (slot)", ValueKind::SlotIndex, [](P& p, double v) { p.start_min = static_cast<int>(v); }},
      {"start_max", "largest s_k drawn (slot)", ValueKind::SlotIndex, [](P& p, double v) { p.start_max = static_cast<int>(v); }},
      {"end_min", "smallest e_k drawn (slot)", ValueKind::SlotIndex, [](P& p, double v) { p.end_min = static_cast<int>(v); }},
      {"end_max", "largest e_k drawn (slot)", ValueKind::SlotIndex, [](P& p, double v) { p.end_max = static_cast<int>(v); }},
      {"cache_mbit", "UAV cache C (Mbit)", ValueKind::NonNegative, [](P& p, double v) { p.cache_mbit = v; }},
      {"uav_power_dbm", "UAV power cap P_U (dBm)", ValueKind::Finite, [](P& p, double v) { p.uav_power_dbm = v; }},
      {"device_power_dbm", "device power cap P_k, all devices (dBm)", ValueKind::Finite,
       [](P& p, double v) { p.device_power_dbm = v; }},
      {"bandwidth_hz", "bandwidth B (Hz); the noise follows it unless noise_dbm is set", ValueKind::Positive,
       [](P& p, double v) { p.bandwidth_hz = v; }},
      {"noise_dbm", "noise power over B (dBm), instead of -174 + 10 log10(B)", ValueKind::Finite,
       [](P& p, double v) { p.noise_dbm = v; }},
      {"slot_s", "slot length delta (s)", ValueKind::Positive, [](P& p, double v) { p.slot_s = v; }},
      {"max_speed_mps", "UAV maximum speed V (m/s)", ValueKind::Positive, [](P& p, double v) { p.max_speed_mps = v; }},
      {"altitude_m", "UAV altitude H (m)", ValueKind::Positive, [](P& p, double v) { p.altitude_m = v; }},
      {"pathloss_exponent", "path-loss exponent alpha", ValueKind::Positive,
       [](P& p, double v) { p.pathloss_exponent = v; }},
      {"ref_gain_db", "channel gain at 1 m omega_0 (dB)", ValueKind::Finite, [](P& p, double v) { p.ref_gain_db = v; }},
      {"rsi_db", "residual self-interference rho_RSI (dB)", ValueKind::Finite, [](P& p, double v) { p.rsi_db = v; }},
      {"rician_k_db", "Rician factor G for simulation (dB)", ValueKind::Finite, [](P& p, double v) { p.rician_k_db = v; }},
      {"rate_threshold_mbps", "minimum uplink rate of a served device in every slot of its window (Mbit/s)",
       ValueKind::NonNegative, [](P& p, double v) { p.rate_threshold_mbps = v; }},
      {"gateway_x", "gateway x (m), instead of the area rule's 0", ValueKind::Finite, [](P& p, double v) { p.gateway_x = v; }},
      {"gateway_y", "gateway y (m), instead of the area rule's x", ValueKind::Finite, [](P& p, double v) { p.gateway_y = v; }},
      {"start_x", "UAV start x (m), instead of the area rule's x", ValueKind::Finite, [](P& p, double v) { p.start_x = v; }},
      {"start_y", "UAV start y (m), instead of the area rule's x - 300", ValueKind::Finite,
       [](P& p, double v) { p.start_y = v; }},
      {"end_x", "UAV end x (m), instead of the area rule's 300", ValueKind::Finite, [](P& p, double v) { p.end_x = v; }},
      {"end_y", "UAV end y (m), instead of the area rule's 0", ValueKind::Finite, [](P& p, double v) { p.end_y = v; }},
      {"name", "scenario name, instead of <preset>-seed<S>", ValueKind::Text, nullptr},
  };
  return table;
}

using detail::parse_real;
using detail::parse_whole;

// Applies one override; returns an error message, or "" when it was applied.
std::string apply_override(GeneratorParams& params, const KeySpec& spec, const std::string& value) {
  const std::string got = ", got " + Json(value).dump();
  switch (spec.kind) {
    case ValueKind::Text:
      if (value.empty()) return "must not be empty";
      params.name = value;
      return "";
    case ValueKind::DeviceCount:
    case ValueKind::SlotCount:
    case ValueKind::SlotIndex: {
      const long long low = spec.kind == ValueKind::SlotCount ? 2 : 1;
      const long long high = spec.kind == ValueKind::DeviceCount ? kMaxDevices : kMaxSlots;  // int -> long long
      const auto whole = parse_whole(value);
      if (!whole || *whole < low || *whole > high)
        return "expected a whole number in [" + std::to_string(low) + ", " + std::to_string(high) + "]" + got;
      spec.set_number(params, static_cast<double>(*whole));
      return "";
    }
    case ValueKind::Positive:
    case ValueKind::NonNegative:
    case ValueKind::Finite: {
      const auto real = parse_real(value);
      if (!real) return "expected a finite number" + got;
      if (spec.kind == ValueKind::Positive && !(*real > 0)) return "must be > 0" + got;
      if (spec.kind == ValueKind::NonNegative && !(*real >= 0)) return "must be >= 0" + got;
      spec.set_number(params, *real);
      return "";
    }
  }
  return "unhandled kind";
}

// Ranges that cannot all be drawn from, named by the key to change.
void check_ranges(const GeneratorParams& p, std::vector<InputProblem>& problems) {
  auto require = [&problems](bool ok, const std::string& key, const std::string& message) {
    if (!ok) problems.push_back({"set." + key, message});
  };
  require(p.data_min_mbit <= p.data_max_mbit, "data_max_mbit",
          "must be >= data_min_mbit (" + number_text(p.data_min_mbit) + "), got " + number_text(p.data_max_mbit));
  require(p.start_min <= p.start_max, "start_max",
          "must be >= start_min (" + std::to_string(p.start_min) + "), got " + std::to_string(p.start_max));
  require(p.end_min <= p.end_max, "end_max",
          "must be >= end_min (" + std::to_string(p.end_min) + "), got " + std::to_string(p.end_max));
  require(p.start_max <= p.end_max, "start_max",
          "must be <= end_max (" + std::to_string(p.end_max) + ") so that every start has an end, got " +
              std::to_string(p.start_max));
  require(p.end_max <= p.slots, "end_max",
          "must be <= N (" + std::to_string(p.slots) + "), got " + std::to_string(p.end_max));
  require(static_cast<double>(p.devices) * p.slots <= kMaxDeviceSlots, "K",
          "K * N must be <= " + number_text(kMaxDeviceSlots) + ", got " + std::to_string(p.devices) + " * " +
              std::to_string(p.slots));
}

// The fixed mapping from engine output to ranges (see the file comment).
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : engine_(seed) {}
  // u in [0, 1) with 53 random bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double low, double high) { return low + unit() * (high - low); }
  // Uniform whole number in [low, high], both included.
  int whole(int low, int high) {
    const double span = static_cast<double>(high) - low + 1;
    const long long value = low + static_cast<long long>(std::floor(unit() * span));
    return static_cast<int>(std::min<long long>(value, high));
  }

 private:
  std::mt19937_64 engine_;
};

// Rounds to 1/scale (e.g. scale 1000: millimetres). Dividing the rounded integer gives the
// double nearest to the short decimal, the same value a reader of the file gets.
double round_to(double value, double scale, double low, double high) {
  return std::clamp(std::round(value * scale) / scale, low, high);
}

}  // namespace

std::vector<std::string> generator_presets() {
  std::vector<std::string> names;
  for (const Preset& preset : presets()) names.push_back(preset.name);
  return names;
}

std::vector<std::pair<std::string, std::string>> generator_keys() {
  std::vector<std::pair<std::string, std::string>> keys;
  for (const KeySpec& spec : key_specs()) keys.emplace_back(spec.key, spec.meaning);
  return keys;
}

Scenario generate_scenario(const GeneratorRequest& request) {
  const Preset* preset = nullptr;
  for (const Preset& candidate : presets())
    if (request.preset == candidate.name) preset = &candidate;
  if (!preset) {
    std::string known;
    for (const auto& name : generator_presets()) known += (known.empty() ? "" : ", ") + name;
    throw InputError({{"preset", "unknown preset " + Json(request.preset).dump() + "; known: " + known}});
  }

  GeneratorParams p;
  preset->apply(p);
  std::vector<InputProblem> problems;
  Json overrides = Json::object();
  for (const auto& [key, value] : request.overrides) {
    const KeySpec* spec = nullptr;
    for (const KeySpec& candidate : key_specs())
      if (key == candidate.key) spec = &candidate;
    if (!spec) {
      std::string known;
      for (const KeySpec& candidate : key_specs()) known += (known.empty() ? "" : ", ") + std::string(candidate.key);
      problems.push_back({"set." + key, "unknown key; known: " + known});
      continue;
    }
    const std::string error = apply_override(p, *spec, value);
    if (!error.empty()) problems.push_back({"set." + key, error});
    overrides[key] = value;  // as given: the provenance reproduces the request
  }
  if (problems.empty()) check_ranges(p, problems);
  if (!problems.empty()) throw InputError(std::move(problems));

  Scenario s;
  s.name = p.name ? *p.name : request.preset + "-seed" + std::to_string(request.seed);
  s.slots = p.slots;
  s.slot_s = p.slot_s;
  const double x = p.area_m;
  s.gateway_m = {p.gateway_x.value_or(0.0), p.gateway_y.value_or(x)};
  s.start_m = {p.start_x.value_or(x), p.start_y.value_or(x - 300.0)};
  s.end_m = {p.end_x.value_or(300.0), p.end_y.value_or(0.0)};
  s.altitude_m = p.altitude_m;
  s.max_speed_mps = p.max_speed_mps;
  s.uav_power_w = dbm_to_watt(p.uav_power_dbm);
  s.cache_bits = p.cache_mbit * 1e6;
  s.bandwidth_hz = p.bandwidth_hz;
  s.noise_w = p.noise_dbm ? dbm_to_watt(*p.noise_dbm) : default_noise_w(p.bandwidth_hz);
  s.ref_gain = db_to_linear(p.ref_gain_db);
  s.pathloss_exponent = p.pathloss_exponent;
  s.rsi = db_to_linear(p.rsi_db);
  s.rician_k = db_to_linear(p.rician_k_db);
  s.rate_threshold_bps = p.rate_threshold_mbps * 1e6;

  // Draw order, fixed: per device x, y, data, start, end (and a second end only if the
  // first fell before the start).
  Draws draws(request.seed);
  s.devices.reserve(static_cast<std::size_t>(p.devices));
  for (int k = 1; k <= p.devices; ++k) {
    Device d;
    d.id = "d" + std::to_string(k);
    const double px = draws.uniform(0.0, x);
    const double py = draws.uniform(0.0, x);
    d.position_m = {round_to(px, 1e3, 0.0, x), round_to(py, 1e3, 0.0, x)};
    const double data_mbit = draws.uniform(p.data_min_mbit, p.data_max_mbit);
    d.data_bits = round_to(data_mbit, 1e4, p.data_min_mbit, p.data_max_mbit) * 1e6;
    d.start_slot = draws.whole(p.start_min, p.start_max);
    d.end_slot = draws.whole(p.end_min, p.end_max);
    if (d.start_slot > d.end_slot) d.end_slot = draws.whole(std::max(d.start_slot, p.end_min), p.end_max);
    d.power_w = dbm_to_watt(p.device_power_dbm);
    s.devices.push_back(std::move(d));
  }

  Json provenance = Json::object();
  provenance["preset"] = request.preset;
  provenance["seed"] = request.seed;
  provenance["overrides"] = std::move(overrides);
  s.extra_json["generator"] = provenance.dump();

  require_valid(s);
  return s;
}

}  // namespace uavrelay
