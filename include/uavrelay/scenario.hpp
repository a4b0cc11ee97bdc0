// A scenario: the plain data of one mission (docs/MODEL.md), SI units inside.
// One way in: read_scenario / scenario_from_json, generate_scenario and test fixtures all
// produce this struct, and validate() checks it once.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace uavrelay {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

struct Device {
  std::string id;
  Vec2 position_m;        // w_k, ground position (m)
  double data_bits = 0;   // S_k (bits)
  int start_slot = 1;     // s_k, first slot it may send (1-based, as in the paper)
  int end_slot = 1;       // e_k, last slot it may send (1-based)
  double power_w = 0.01;  // P_k (W)
};

struct Scenario {
  std::string name;
  int slots = 0;           // N
  double slot_s = 0;       // delta (s)
  Vec2 gateway_m;          // w_0
  double altitude_m = 0;   // H
  double max_speed_mps = 0;// V
  Vec2 start_m;            // q_I
  Vec2 end_m;              // q_F
  double uav_power_w = 0;  // P_U (W)
  double cache_bits = 0;   // C (bits)
  double bandwidth_hz = 0; // B
  double noise_w = 0;      // sigma^2 over all of B (W)
  double ref_gain = 0;     // omega_0, channel gain at 1 m (linear)
  double pathloss_exponent = 0;  // alpha
  double rsi = 0;          // phi = rho_RSI * |g_U|^2 (linear)
  double rician_k = 0;     // G, Rician factor (linear); used by simulation only
  // Minimum per-slot uplink rate of a served device (bit/s), Figure 4's r_thresh: a served
  // device gets at least this planning rate in every slot of its uplink window (the UAV must
  // decode it throughout). 0 = no threshold. File: channel.rate_threshold_mbps (optional).
  double rate_threshold_bps = 0;
  // HD only: the last uplink slot e_max after which the UAV relays, when it is not the last
  // end_slot of `devices`; 0 = that last end_slot (always so in files). A fleet's UAV relays
  // only after e_max over every device of the fleet (docs/MODEL.md "Fleets"), so the
  // single-UAV scenario of one UAV's share of the devices carries the fleet's e_max here.
  // Must be 0 or in [last end_slot, slots]. Not written to files.
  int hd_last_uplink_slot = 0;
  std::vector<Device> devices;
  // Fields a file may carry that are not part of the model (e.g. "generator" provenance);
  // kept verbatim (as JSON text) so that a scenario written back loses nothing.
  std::map<std::string, std::string> extra_json;

  int num_devices() const { return static_cast<int>(devices.size()); }
};

// One problem found in an input file or struct: `path` names the field as in the file,
// e.g. "devices[3].data_mbit"; `message` says what is wrong and what was found.
struct InputProblem {
  std::string path;
  std::string message;
  std::string to_string() const { return path.empty() ? message : path + ": " + message; }
};

// Thrown by the readers (and by require_valid) with every problem found.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<InputProblem> problems);
  const std::vector<InputProblem>& problems() const { return problems_; }

 private:
  std::vector<InputProblem> problems_;
};

// Thrown when an output cannot be written (disk full, no permission, a missing folder): not
// bad input, and not worth a permanent failure record (a sweep redoes the run next time).
// `path()` is the file.
class IoError : public std::runtime_error {
 public:
  IoError(std::string path, const std::string& message)
      : std::runtime_error(path + ": " + message), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Size limits of a scenario (docs/FILES.md), checked before anything is allocated per slot:
// a typo (slots 2e9) gets a clear error instead of an out-of-memory crash. A plan holds
// 4 K N numbers, so K N <= 2e7 keeps it below 640 MB.
constexpr int kMaxSlots = 1000000;           // N
constexpr int kMaxDevices = 100000;          // K
constexpr double kMaxDeviceSlots = 2e7;      // K * N
// The smallest data size S_k: 1 bit. The evaluator's served rule has a relative tolerance of
// 1e-6 on max(S_k, 1 bit); above 1 bit a device that received nothing is never served.
constexpr double kMinDataBits = 1.0;

// Checks every rule of docs/MODEL.md and docs/FILES.md on a scenario and returns every problem found
// (empty = valid): finite numbers, slots >= 2, positive sizes, windows inside 1..N,
// unique ids, reachable end point |q_F - q_I| <= V * slot_s * (N - 1), ...
std::vector<InputProblem> validate(const Scenario& scenario);
// validate() and throw InputError if anything is wrong.
void require_valid(const Scenario& scenario);

// JSON (docs/FILES.md "uavrelay-scenario/1"). The readers validate and throw InputError.
Scenario scenario_from_json_text(const std::string& text);
Scenario read_scenario(const std::string& path);
// Deterministic text: the same scenario always gives the same bytes.
std::string scenario_to_json_text(const Scenario& scenario);
void write_scenario(const Scenario& scenario, const std::string& path);

// Unit conversions used by the file formats.
double dbm_to_watt(double dbm);
double watt_to_dbm(double watt);
double db_to_linear(double db);
double linear_to_db(double linear);
// Noise over the band when the file gives none: -174 dBm/Hz + 10 log10(B).
double default_noise_w(double bandwidth_hz);

// ---- Generator (docs/MODEL.md defaults, docs/PAPER.md presets) ----
// Presets: paper-default, fig3, fig6, fig7, fig8, fig10, fig11 (and fig4, fig5, fig9).
// `overrides` are key=value settings (see generator_keys()); `seed` drives a fixed engine
// (mt19937_64 with our own mapping to ranges), so the same inputs give the same scenario on
// any machine.
struct GeneratorRequest {
  std::string preset = "paper-default";
  std::uint64_t seed = 1;
  std::vector<std::pair<std::string, std::string>> overrides;
};
// Throws InputError naming the request's field: "preset", or "set.<key>" for an override.
Scenario generate_scenario(const GeneratorRequest& request);
std::vector<std::string> generator_presets();
// Every key --set accepts, with a one-line meaning each.
std::vector<std::pair<std::string, std::string>> generator_keys();

}  // namespace uavrelay
