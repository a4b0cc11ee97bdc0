// Result rows of a sweep: results.csv and runs/<id>/result.json, the atomic file writer, the
// scan of a sweep directory, and the merge of sweep directories (shards).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>
#include <tuple>

#include "model/csv_text.hpp"
#include "model/json_io.hpp"
#include "model/text_number.hpp"
#include "experiments/internals.hpp"
#include "uavrelay/experiment.hpp"

namespace uavrelay {

namespace fs = std::filesystem;

namespace {

using json_io::Json;

std::string number_field(double v) { return Json(v).dump(); }  // shortest round-trip text

// RFC 4180 records (quoted fields may hold commas, quotes and newlines).
std::vector<std::vector<std::string>> parse_csv(const std::string& text, const std::string& source) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false, field_started = false;
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"' && field.empty() && !field_started) {
      quoted = true;
      field_started = true;
    } else if (c == ',') {
      record.push_back(field);
      field.clear();
      field_started = false;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      record.push_back(field);
      field.clear();
      field_started = false;
      if (!(record.size() == 1 && record[0].empty())) records.push_back(record);
      record.clear();
      ++line;
    } else {
      field += c;
      field_started = true;
    }
  }
  if (quoted) throw InputError({{source, "CSV: a quoted field is not closed (line " + std::to_string(line) + ")"}});
  if (field_started || !record.empty()) {
    record.push_back(field);
    records.push_back(record);
  }
  return records;
}

long long parse_integer(const std::string& text, const std::string& what) {
  const auto v = detail::parse_whole(text);
  if (!v) throw InputError({{what, "expected an integer, got \"" + text + "\""}});
  return *v;
}

// number_field writes finite numbers only (JSON has no nan), so anything else is damage.
double parse_number(const std::string& text, const std::string& what) {
  const auto v = detail::parse_real(text);
  if (!v) throw InputError({{what, "expected a finite number, got \"" + text + "\""}});
  return *v;
}

bool parse_bool(const std::string& text, const std::string& what) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  throw InputError({{what, "expected true or false, got \"" + text + "\""}});
}

// Columns added after results were first committed: a table or result.json without them still
// reads (the value is then unset).
// The M column (fleet experiments only) comes right after K.
constexpr std::size_t kUavsColumn = 11;

bool is_optional_column(const std::string& column) {
  return column == "M" || column == "upper_bound" || column == "throughput_upper_bound_mbit" || column == "guaranteed" ||
         column == "expected_delivered_devices" || column == "expected_delivered_mbit";
}

// Field access by column name, as text (the columns of a single-UAV table).
std::vector<std::string> row_fields(const ResultRow& r) {
  auto opt_int = [](const std::optional<int>& v) { return v ? std::to_string(*v) : std::string(); };
  auto opt_num = [](const std::optional<double>& v) { return v ? number_field(*v) : std::string(); };
  return {r.figure,
          r.run_id,
          r.x_param,
          r.x,
          r.curve,
          r.label,
          r.method,
          r.duplex,
          r.objective,
          std::to_string(r.seed),
          std::to_string(r.devices),
          r.certified ? "true" : "false",
          opt_int(r.served),
          opt_num(r.served_percent()),
          opt_num(r.served_throughput_mbit),
          opt_num(r.total_throughput_mbit),
          std::to_string(r.min_served),
          opt_int(r.upper_bound),
          opt_num(r.throughput_upper_bound_mbit),
          opt_int(r.guaranteed),
          opt_num(r.expected_delivered_devices),
          opt_num(r.expected_delivered_mbit),
          r.status,
          std::to_string(r.sca_iterations),
          std::to_string(r.subproblem_iterations),
          number_field(r.solve_s),
          number_field(r.wall_s)};
}

// The fields of a row in the columns of result_columns(fleet).
std::vector<std::string> row_fields_in_columns(const ResultRow& r, bool fleet) {
  std::vector<std::string> fields = row_fields(r);
  if (fleet) fields.insert(fields.begin() + kUavsColumn, r.uavs ? std::to_string(*r.uavs) : std::string());
  return fields;
}

void set_field(ResultRow& r, const std::string& column, const std::string& v, const std::string& what) {
  if (column == "figure") r.figure = v;
  else if (column == "run_id") r.run_id = v;
  else if (column == "x_param") r.x_param = v;
  else if (column == "x") r.x = v;
  else if (column == "curve") r.curve = v;
  else if (column == "label") r.label = v;
  else if (column == "method") r.method = v;
  else if (column == "duplex") r.duplex = v;
  else if (column == "objective") r.objective = v;
  else if (column == "seed") r.seed = static_cast<std::uint64_t>(parse_integer(v, what));
  else if (column == "K") r.devices = static_cast<int>(parse_integer(v, what));
  else if (column == "M") r.uavs = v.empty() ? std::nullopt : std::optional<int>(static_cast<int>(parse_integer(v, what)));
  else if (column == "certified") r.certified = parse_bool(v, what);
  else if (column == "served") r.served = v.empty() ? std::nullopt : std::optional<int>(static_cast<int>(parse_integer(v, what)));
  else if (column == "served_throughput_mbit") r.served_throughput_mbit = v.empty() ? std::nullopt : std::optional<double>(parse_number(v, what));
  else if (column == "total_throughput_mbit") r.total_throughput_mbit = v.empty() ? std::nullopt : std::optional<double>(parse_number(v, what));
  else if (column == "min_served") r.min_served = static_cast<int>(parse_integer(v, what));
  else if (column == "upper_bound") r.upper_bound = v.empty() ? std::nullopt : std::optional<int>(static_cast<int>(parse_integer(v, what)));
  else if (column == "throughput_upper_bound_mbit")
    r.throughput_upper_bound_mbit = v.empty() ? std::nullopt : std::optional<double>(parse_number(v, what));
  else if (column == "guaranteed")
    r.guaranteed = v.empty() ? std::nullopt : std::optional<int>(static_cast<int>(parse_integer(v, what)));
  else if (column == "expected_delivered_devices")
    r.expected_delivered_devices = v.empty() ? std::nullopt : std::optional<double>(parse_number(v, what));
  else if (column == "expected_delivered_mbit")
    r.expected_delivered_mbit = v.empty() ? std::nullopt : std::optional<double>(parse_number(v, what));
  else if (column == "status") r.status = v;
  else if (column == "sca_iterations") r.sca_iterations = static_cast<int>(parse_integer(v, what));
  else if (column == "subproblem_iterations") r.subproblem_iterations = static_cast<int>(parse_integer(v, what));
  else if (column == "solve_s") r.solve_s = parse_number(v, what);
  else if (column == "wall_s") r.wall_s = parse_number(v, what);
  // served_percent is derived; other columns are ignored.
}

}  // namespace

std::optional<double> ResultRow::served_percent() const {
  if (!served || devices <= 0) return std::nullopt;
  return 100.0 * *served / devices;
}

bool ResultRow::is_failure() const {
  return status == "crashed" || status == "killed-timeout" || status == "error";
}

const std::vector<std::string>& result_columns(bool fleet) {
  static const std::vector<std::string> columns = {
      "figure", "run_id", "x_param", "x", "curve", "label", "method", "duplex", "objective", "seed", "K",
      "certified", "served", "served_percent", "served_throughput_mbit", "total_throughput_mbit", "min_served",
      "upper_bound", "throughput_upper_bound_mbit", "guaranteed", "expected_delivered_devices",
      "expected_delivered_mbit", "status", "sca_iterations", "subproblem_iterations", "solve_s", "wall_s"};
  static const std::vector<std::string> fleet_columns = [] {
    std::vector<std::string> with_m = columns;
    with_m.insert(with_m.begin() + kUavsColumn, "M");
    return with_m;
  }();
  return fleet ? fleet_columns : columns;
}

std::string results_csv_header(bool fleet) {
  std::string out;
  for (const auto& c : result_columns(fleet)) out += (out.empty() ? "" : ",") + c;
  return out;
}

std::string result_csv_line(const ResultRow& row, bool fleet) {
  std::string out;
  bool first = true;
  for (const auto& f : row_fields_in_columns(row, fleet)) {
    if (!first) out += ',';
    first = false;
    out += csv_quote(f);
  }
  return out;
}

std::string results_to_csv(const std::vector<ResultRow>& rows, bool fleet) {
  std::string out = results_csv_header(fleet) + "\n";
  for (const auto& r : rows) out += result_csv_line(r, fleet) + "\n";
  return out;
}

std::vector<ResultRow> results_from_csv(const std::string& text, const std::string& source) {
  const auto records = parse_csv(text, source);
  if (records.empty()) throw InputError({{source, "CSV: no header line"}});
  const auto& header = records.front();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) index[header[i]] = i;
  // Results written before the column was renamed (docs/results/*.csv) name it ipopt_iterations.
  if (!index.count("subproblem_iterations") && index.count("ipopt_iterations")) {
    index["subproblem_iterations"] = index["ipopt_iterations"];
    index.erase("ipopt_iterations");
  }
  std::vector<InputProblem> problems;
  for (const auto& c : result_columns(true))
    if (c != "served_percent" && !is_optional_column(c) && !index.count(c)) problems.push_back({source, "CSV: missing column \"" + c + "\""});
  if (!problems.empty()) throw InputError(problems);
  std::vector<ResultRow> rows;
  for (std::size_t line = 1; line < records.size(); ++line) {
    const auto& rec = records[line];
    if (rec.size() != header.size())
      throw InputError({{source, "CSV record " + std::to_string(line + 1) + ": " + std::to_string(rec.size()) +
                                     " fields, the header has " + std::to_string(header.size())}});
    ResultRow row;
    for (const auto& [name, i] : index)
      set_field(row, name, rec[i], source + " record " + std::to_string(line + 1) + " column " + name);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string result_to_json_text(const ResultRow& r) {
  Json j;
  // A fleet run's result.json has M; a single-UAV one is as it was before fleets.
  const bool fleet = r.uavs.has_value();
  const auto fields = row_fields_in_columns(r, fleet);
  const auto& columns = result_columns(fleet);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const std::string& c = columns[i];
    const std::string& v = fields[i];
    if (c == "seed" || c == "K" || c == "min_served" || c == "sca_iterations" || c == "subproblem_iterations" ||
        c == "solve_s" || c == "wall_s")
      j[c] = Json::parse(v);
    else if (c == "certified")
      j[c] = r.certified;
    else if (c == "served" || c == "served_percent" || c == "served_throughput_mbit" || c == "total_throughput_mbit" ||
             c == "M" || c == "upper_bound" || c == "throughput_upper_bound_mbit" || c == "guaranteed" ||
             c == "expected_delivered_devices" || c == "expected_delivered_mbit")
      j[c] = v.empty() ? Json(nullptr) : Json::parse(v);
    else
      j[c] = v;
  }
  j["message"] = r.message;
  return j.dump(1) + "\n";
}

ResultRow result_from_json_text(const std::string& text, const std::string& source) {
  const Json j = json_io::parse_json_text(text, source);
  if (!j.is_object()) throw InputError({{source, "a result must be a JSON object"}});
  ResultRow row;
  for (const auto& c : result_columns(true)) {
    if (c == "served_percent") continue;
    auto it = j.find(c);
    if (it == j.end() && c == "subproblem_iterations") it = j.find("ipopt_iterations");  // its old name
    if (it == j.end() && is_optional_column(c)) continue;  // results from before the bound columns
    if (it == j.end()) throw InputError({{source, c + ": missing (required field)"}});
    std::string v;
    if (it->is_string())
      v = it->get<std::string>();
    else if (it->is_null())
      v = "";
    else
      v = it->dump();
    set_field(row, c, v, source + ": " + c);
  }
  if (auto it = j.find("message"); it != j.end() && it->is_string()) row.message = it->get<std::string>();
  return row;
}

std::vector<ResultRow> scan_results(const std::string& dir, std::vector<std::string>* skipped) {
  std::vector<ResultRow> rows;
  const fs::path runs = fs::path(dir) / "runs";
  std::error_code ec;
  if (!fs::is_directory(runs, ec)) return rows;
  std::vector<fs::path> run_dirs;
  for (const auto& entry : fs::directory_iterator(runs, ec))
    if (entry.is_directory()) run_dirs.push_back(entry.path());
  std::sort(run_dirs.begin(), run_dirs.end());
  for (const auto& run_dir : run_dirs) {
    const fs::path file = run_dir / "result.json";
    if (!fs::exists(file, ec)) continue;
    try {
      ResultRow row = result_from_json_text(json_io::read_text_file(file.string()), file.string());
      if (row.run_id != run_dir.filename().string())
        throw InputError({{file.string(), "run_id \"" + row.run_id + "\" is not the directory's name"}});
      rows.push_back(std::move(row));
    } catch (const InputError& error) {
      if (skipped) skipped->push_back(error.what());
    }
  }
  return rows;
}

void sort_results(const Experiment& e, std::vector<ResultRow>& rows) {
  const std::size_t unknown = static_cast<std::size_t>(-1);
  auto position = [unknown](const std::vector<std::string>& list, const std::string& v) {
    const auto it = std::find(list.begin(), list.end(), v);
    return it == list.end() ? unknown : static_cast<std::size_t>(it - list.begin());
  };
  std::vector<std::string> curves, methods, duplexes;
  for (const auto& c : e.curves) curves.push_back(c.name);
  for (const std::string& m : e.method_names) methods.push_back(m);
  for (Duplex d : e.duplexes) duplexes.push_back(to_string(d));
  auto key = [&](const ResultRow& r) {
    const std::size_t xi = position(e.x_texts, r.x), ci = position(curves, r.curve),
                      mi = position(methods, r.method), di = position(duplexes, r.duplex);
    const bool known = xi != unknown && ci != unknown && mi != unknown && di != unknown &&
                       r.run_id == make_run_id(r.x, r.curve, e.method_names[mi], e.duplexes[di], r.seed);
    return known ? std::make_tuple(0, xi, ci, mi, di, r.seed, std::string())
                 : std::make_tuple(1, std::size_t{0}, std::size_t{0}, std::size_t{0}, std::size_t{0}, std::uint64_t{0}, r.run_id);
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const ResultRow& a, const ResultRow& b) { return key(a) < key(b); });
}

// ---- merge ----

namespace {

void link_or_copy_tree(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& entry : fs::directory_iterator(from)) {
    const fs::path target = to / entry.path().filename();
    if (entry.is_directory()) {
      link_or_copy_tree(entry.path(), target);
      continue;
    }
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) continue;  // a write cut off midway
    std::error_code ec;
    fs::remove(target, ec);
    fs::create_hard_link(entry.path(), target, ec);
    if (ec) fs::copy_file(entry.path(), target, fs::copy_options::overwrite_existing);
  }
}

}  // namespace

MergeSummary merge_sweeps(const MergeOptions& options, std::ostream& log) {
  if (options.inputs.empty()) throw InputError({{"inputs", std::string("give at least one sweep directory")}});
  if (options.output.empty()) throw InputError({{"output", std::string("give the output directory")}});
  std::error_code ec;
  // As sweep: a file given as the output folder is bad input (exit 2), not a filesystem error.
  if (fs::exists(options.output, ec) && !fs::is_directory(options.output, ec))
    throw InputError({{"output", options.output + " is a file, not a sweep folder"}});
  for (const auto& in : options.inputs) {
    if (!fs::is_directory(in, ec)) throw InputError({{in, "not a directory"}});
    if (fs::exists(options.output, ec) && fs::equivalent(in, options.output, ec))
      throw InputError({{"output", "the output directory must not be one of the inputs (" + in + ")"}});
  }
  // Every input must hold a sweep of the same experiment.
  std::optional<Experiment> experiment;
  std::string canonical, first_input;
  auto check_same = [&](const std::string& dir) {
    const std::string file = (fs::path(dir) / "experiment.json").string();
    if (!fs::exists(file, ec)) throw InputError({{dir, "no experiment.json: not a sweep directory"}});
    Experiment e = read_experiment(file);
    const std::string c = experiment_canonical_json(e);
    if (!experiment) {
      experiment = std::move(e);
      canonical = c;
      first_input = dir;
    } else if (c != canonical) {
      throw InputError({{dir, "holds a sweep of another experiment than " + first_input +
                                  " (their experiment.json differ in what decides the runs)"}});
    }
  };
  for (const auto& in : options.inputs) check_same(in);
  const bool output_has_sweep = fs::exists(fs::path(options.output) / "experiment.json", ec);
  if (output_has_sweep) check_same(options.output);

  fs::create_directories(fs::path(options.output) / "runs");
  std::vector<ResultRow> rows;
  std::set<std::string> ids;
  MergeSummary summary;
  auto take = [&](const std::string& dir, bool copy) {
    std::vector<std::string> skipped;
    const auto found = scan_results(dir, &skipped);
    for (const auto& s : skipped) log << "merge: skipped " << s << "\n";
    std::size_t taken = 0;
    for (const auto& row : found) {
      if (!ids.insert(row.run_id).second) {
        ++summary.duplicates;
        log << "merge: " << row.run_id << " is in more than one input; kept the first (" << dir << " ignored)\n";
        continue;
      }
      if (copy && options.copy_runs)
        link_or_copy_tree(fs::path(dir) / "runs" / row.run_id, fs::path(options.output) / "runs" / row.run_id);
      rows.push_back(row);
      ++taken;
    }
    log << "merge: " << dir << ": " << taken << " runs\n";
  };
  if (output_has_sweep) take(options.output, false);  // what an earlier merge put there stays
  for (const auto& in : options.inputs) take(in, true);

  write_experiment_record(*experiment, options.output);  // experiment.json and its scenario files' copies
  sort_results(*experiment, rows);
  write_file_atomic((fs::path(options.output) / "results.csv").string(), results_to_csv(rows, experiment->fleet));
  summary.rows = rows.size();
  const auto all = enumerate_runs(*experiment);
  summary.expected = all.size();
  for (const auto& run : all)
    if (!ids.count(run.id)) ++summary.missing;
  log << "merge: " << summary.rows << " runs in " << options.output << "/results.csv";
  if (summary.missing) log << "; " << summary.missing << " of the experiment's " << summary.expected << " runs are missing";
  log << "\n";
  return summary;
}

}  // namespace uavrelay
