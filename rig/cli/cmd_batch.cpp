// rig batch ID: a batch run's sensors, one row each (issue 29); and rig accept --batch ID.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "batch_commands.h"
#include "command.h"
#include "output.h"
#include "rig/app/common/store_access.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/review/batch.h"
#include "table.h"

namespace rig::cli {

namespace {

std::string optional_nT(const std::optional<double>& v) { return v ? fixed(*v, 1) : "-"; }

int run_batch_view(const GlobalOptions& global, int64_t batch_id) {
  const db::Store store = open_store(global, app::StoreAccess::kRead);
  const app::BatchView view = app::batch_view(store, batch_id);
  if (global.json) {
    print_json(app::batch_json(view));
    return 0;
  }
  std::cout << "batch " << view.batch.id << ", " << view.batch.created
            << (view.batch.host ? " on " + app::terminal_text(*view.batch.host) : "") << ": "
            << app::counted(static_cast<long long>(view.rows.size()), "sensor") << '\n';
  Table table({"slot", "serial", "session", "status", "fit", "verdict", "after RMS nT", "b_x nT",
               "b_y nT", "b_z nT", "outlier"});
  for (const auto& r : view.rows) {
    const auto b = [&](int k) {
      return r.offset_nT ? std::optional((*r.offset_nT)(k)) : std::nullopt;
    };
    std::string outliers;
    for (const auto& o : r.outliers) outliers += (outliers.empty() ? "" : "; ") + o;
    table.add({r.slot, r.serial.value_or("-"), std::to_string(r.session_id),
               std::string(db::to_string(r.status)), r.fit ? std::to_string(r.fit->id) : "-",
               r.verdict, optional_nT(r.after_rms_nT), optional_nT(b(0)), optional_nT(b(1)),
               optional_nT(b(2)), outliers.empty() ? "-" : outliers});
  }
  table.print(std::cout);
  return 0;
}

}  // namespace

int run_accept_batch(const GlobalOptions& global, int64_t batch_id, const std::string& by) {
  db::Store store = open_store(global, app::StoreAccess::kWrite);
  const app::BatchAcceptance done = app::accept_batch(store, batch_id, by);
  if (global.json) {
    nlohmann::json accepted = nlohmann::json::array();
    for (const auto& f : done.accepted)
      accepted.push_back({{"session", f.session_id}, {"fit", f.id}});
    print_json({{"batch", batch_id}, {"accepted", accepted}, {"left", done.left}});
    return 0;
  }
  for (const auto& f : done.accepted)
    std::cerr << "session " << f.session_id << ": fit " << f.id << " accepted by "
              << app::terminal_text(f.accepted_by.value_or("")) << '\n';
  for (const auto& line : done.left)
    std::cerr << "not accepted: " << app::terminal_text(line) << '\n';
  std::cerr << "batch " << batch_id << ": "
            << app::counted(static_cast<long long>(done.accepted.size()), "fit") << " accepted, "
            << done.left.size() << " left\n";
  return 0;
}

void register_batch(Commands& commands) {
  auto id = std::make_shared<int64_t>(0);
  CLI::App* cmd =
      add_command(commands, "batch", "A batch run's sensors: verdict, after RMS, outliers");
  cmd->add_option("id", *id, "Batch id (rig run --sensors shows it)")->required();
  cmd->callback([&commands, id] {
    commands.selected = [&commands, id] { return run_batch_view(commands.global, *id); };
  });
}

}  // namespace rig::cli
