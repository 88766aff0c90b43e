#include "exit_codes.h"

#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/db/csv_import.h"
#include "rig/db/database.h"
#include "rig/db/store.h"
#include "rig/drivers/errors.h"
#include "rig/procedures/procedure.h"
#include "rig/procedures/run_engine.h"
#include "rig/solver/fit.h"

namespace rig::cli {

namespace {
bool g_json_errors = false;

// A new user's first `rig probe` finds no rig: say where to point it.
std::string connection_hint(const std::string& endpoint) {
  if (!endpoint.empty() && endpoint.front() == '/')
    return " (is the serial line plugged in and readable? --rig PROFILE names another)";
  return " (is `rig sim` running? pass --endpoint HOST:PORT, or --rig PROFILE, for another rig)";
}
}  // namespace

void set_json_errors(bool json) noexcept { g_json_errors = json; }

int fail(int status, const std::string& message) noexcept {
  try {
    if (g_json_errors) {
      std::cout << nlohmann::json{{"error", message}, {"exit", status}}.dump(2) << std::endl;
    } else {
      std::cerr << "rig: " << message << std::endl;
    }
  } catch (const std::exception&) {
    // Nothing left to tell the user with; the status still says it failed.
  }
  return status;
}

int report_current_exception() noexcept {
  try {
    throw;
  } catch (const db::InputError& e) {  // already "file:line:column: what"
    return fail(kExitBadInput, e.what());
  } catch (const db::NotFound& e) {
    return fail(kExitBadInput, e.what());
  } catch (const solver::DataError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::invalid_argument& e) {
    return fail(kExitBadInput, e.what());
  } catch (const db::DatabaseRefused& e) {  // the user named a file rig will not use
    return fail(kExitBadInput, e.what());
  } catch (const db::LeaseHeld& e) {  // another process drives the session
    return fail(kExitBadInput, e.what());
  } catch (const db::Error& e) {  // SQLite's reason; the statement is for a debugger, not here
    return fail(kExitFailure, "database error: " + e.reason());
  } catch (const procedures::DeviceStop& e) {  // a device stopped a run
    return fail(kExitDeviceFault, e.what());
  } catch (const drivers::ProfileError& e) {  // "file:line: what"
    return fail(kExitBadInput, e.what());
  } catch (const drivers::LimitError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const drivers::DeviceFault& e) {
    return fail(kExitDeviceFault, e.what());
  } catch (const drivers::ConnectionError& e) {  // nothing answered where the profile points
    return fail(kExitFailure, e.what() + connection_hint(e.endpoint()));
  } catch (const drivers::DeviceError& e) {
    return fail(kExitFailure, e.what());
  } catch (const procedures::ProcedureError& e) {  // "file:line: what", one line each
    return fail(kExitBadInput, e.what());
  } catch (const std::exception& e) {
    return fail(kExitFailure, e.what());
  } catch (...) {
    return fail(kExitFailure, "unknown error");
  }
}

}  // namespace rig::cli
