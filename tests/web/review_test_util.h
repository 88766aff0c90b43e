// What the review actions' tests share (review_actions_test, review_browser_test): the paper's
// session imported and fitted (fit 1, a candidate), a fit of it the gates reject, and the real
// `rig` on the same database, to compare the pages' answers with the commands'.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rig/app/fit/fits.h"
#include "web_test_util.h"

namespace rig::web::testing {

class ReviewedSession : public ServedDatabase {
 protected:
  void import_session() {
    db::Store s = store();
    id_ = import_and_fit(s, "MAG-0001");
    path_ = "/sessions/" + std::to_string(id_);
  }
  // A fit of the session that its quality gates reject.
  int64_t rejected_fit() {
    db::Store s = store();
    app::FitRequest request = app::fit_request({}, s.session(id_));
    request.acceptance.max_after_rms_nT = 10.0;  // the paper's fit has 155.9 nT: REJECTED
    return app::fit_and_store(s, id_, request).fit.id;
  }
  void accept_first_fit() {
    db::Store s = store(app::StoreAccess::kWrite);
    app::accept_fit(s, id_, 1, "ana", false);
  }
  std::optional<int64_t> accepted() const {
    const auto fit = store(app::StoreAccess::kRead).accepted_fit(id_, db::FitReadings::kWithout);
    return fit ? std::optional(fit->id) : std::nullopt;
  }
  // `rig --db THIS ARGS...`: what the command prints and its status.
  rig::testing::ProcessResult rig(std::vector<std::string> args) const {
    args.insert(args.begin(), {RIG_BINARY, "--db", db_path().string()});
    return rig::testing::run_process(args);
  }

  int64_t id_ = 0;
  std::string path_;
};

}  // namespace rig::web::testing
