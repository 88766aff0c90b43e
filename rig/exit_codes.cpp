#include "exit_codes.h"

#include <CLI/CLI.hpp>
#include <iostream>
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
int fail(int code, const char* what) {
  std::cerr << "rig: " << what << '\n';
  return code;
}
}  // namespace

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
  } catch (const db::Error& e) {
    return fail(kExitFailure, e.what());
  } catch (const procedures::DeviceStop& e) {  // a device stopped a run
    return fail(kExitDeviceFault, e.what());
  } catch (const drivers::ProfileError& e) {  // "file:line: what"
    return fail(kExitBadInput, e.what());
  } catch (const drivers::LimitError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const drivers::DeviceFault& e) {
    return fail(kExitDeviceFault, e.what());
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
