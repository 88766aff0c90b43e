#include "rig/app/run/batch_run.h"

#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/process.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/modbus_devices.h"
#include "rig/solver/data_error.h"

namespace rig::app {

std::string serial_problem(const std::string& serial) {
  if (serial.empty() || serial.size() > 64) return "must be 1 to 64 characters";
  for (const char c : serial) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return "must not hold control characters";
    if (c == ',' || c == '=') return "must not hold ',' or '='";
  }
  if (serial.front() == ' ' || serial.back() == ' ') return "must not begin or end with a space";
  return {};
}

namespace {

// One "slot=SERIAL"; `where` names it in messages ("--sensors entry 2", "batch.txt:3").
SensorAssignment parse_assignment(const std::string& entry, const drivers::RigProfile& profile,
                                  const std::string& where) {
  const auto eq = entry.find('=');
  if (eq == std::string::npos)
    throw std::invalid_argument(where + ": '" + entry + "' is not SLOT=SERIAL");
  SensorAssignment a{entry.substr(0, eq), entry.substr(eq + 1)};
  if (!drivers::find_slot(profile, a.slot)) {
    std::string slots;
    for (const auto& m : profile.magnetometers) slots += (slots.empty() ? "" : ", ") + m.name;
    throw std::invalid_argument(where + ": the rig profile has no magnetometer '" + a.slot +
                                "' (it has " + slots + ")");
  }
  if (const std::string problem = serial_problem(a.serial); !problem.empty())
    throw std::invalid_argument(where + ": serial '" + a.serial + "' " + problem);
  return a;
}

void check_once(const std::vector<SensorAssignment>& list, const std::string& where) {
  std::set<std::string> slots, serials;
  for (const auto& a : list) {
    if (!slots.insert(a.slot).second)
      throw std::invalid_argument(where + ": slot '" + a.slot + "' is given twice");
    if (!serials.insert(a.serial).second)
      throw std::invalid_argument(where + ": serial '" + a.serial + "' is given twice");
  }
  if (list.empty()) throw std::invalid_argument(where + ": no sensor given");
}

}  // namespace

std::vector<SensorAssignment> parse_sensors(const std::string& text,
                                            const drivers::RigProfile& profile,
                                            const std::string& source) {
  std::vector<SensorAssignment> out;
  std::istringstream in(text);
  std::string entry;
  for (int n = 1; std::getline(in, entry, ','); ++n)
    out.push_back(parse_assignment(entry, profile, source + " entry " + std::to_string(n)));
  check_once(out, source);
  return out;
}

std::vector<SensorAssignment> load_sensors_file(const std::filesystem::path& path,
                                                const drivers::RigProfile& profile) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot open the sensors file");
  std::vector<SensorAssignment> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r' || line.back() == '\t'))
      line.pop_back();
    const auto start = line.find_first_not_of(" \t");
    if (start == std::string::npos) continue;
    out.push_back(
        parse_assignment(line.substr(start), profile, path.string() + ":" + std::to_string(n)));
  }
  check_once(out, path.string());
  return out;
}

BatchSessions create_batch_sessions(db::Store& store, const RunPlan& run, const SessionInfo& info,
                                    const std::vector<SensorAssignment>& sensors) {
  BatchSessions out;
  db::Transaction transaction(store.database());
  for (const auto& sensor : sensors) {
    SessionInfo own = info;
    own.sensor = sensor.serial;
    out.members.push_back({sensor.slot, create_run_session(store, run, own)});
  }
  out.batch_id = store.create_batch(out.members, host_name());
  for (const auto& m : out.members)
    store.add_event(m.session_id, "batch",
                    "batch " + std::to_string(out.batch_id) + ", slot " + m.slot);
  transaction.commit();
  return out;
}

BatchRunResult execute_batch_run(db::Store& store, int64_t batch_id, const RunPlan& run,
                                 const RunSettings& settings, procedures::Operator& op,
                                 const procedures::StopRequest& stop, RunObserver& observer) {
  const db::BatchRecord batch = store.batch(batch_id);
  std::vector<std::size_t> slots;
  procedures::BatchSensors sensors;
  for (const auto& m : batch.members) {
    const auto slot = drivers::find_slot(run.profile, m.slot);
    if (!slot)
      throw std::invalid_argument("batch " + std::to_string(batch_id) + ": the rig profile has " +
                                  "no magnetometer '" + m.slot + "' any more");
    slots.push_back(*slot);
    sensors.push_back(
        {m.slot, store.session(m.session_id).sensor.value_or(""), m.session_id, std::nullopt});
  }
  drivers::MagnetometerBus bus(run.profile, slots);
  BatchRunResult result;
  result.batch_id = batch_id;
  result.outcome = drive_run(store, batch.members.front().session_id, run, settings, op, stop,
                             observer, BatchDevices{sensors, bus});
  for (const auto& sensor : sensors) {
    const db::SessionRecord session = store.session(sensor.session_id);
    BatchSensorResult r{sensor.slot,    sensor.serial,         sensor.session_id,
                        session.status, session.status_reason, std::nullopt};
    // One sensor's readings that cannot be fitted (too few stable steps) leave the others'
    // fits to be made; its own is said, and can be made later with rig fit.
    const auto not_fitted = [&](const std::exception& e) {
      r.reason = std::string("not fitted: ") + e.what();
      observer.note("session " + std::to_string(sensor.session_id) + " (" + sensor.slot +
                    "): " + *r.reason);
    };
    try {
      if (session.status == db::SessionStatus::kCompleted)
        r.report = fit_after_run(store, sensor.session_id, run, observer);
    } catch (const solver::DataError& e) {
      not_fitted(e);
    } catch (const std::invalid_argument& e) {
      not_fitted(e);
    }
    result.sensors.push_back(std::move(r));
  }
  return result;
}

}  // namespace rig::app
