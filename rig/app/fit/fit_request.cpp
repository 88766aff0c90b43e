#include "rig/app/fit/fit_request.h"

#include <sstream>
#include <stdexcept>

#include "fit/drift_record.h"
#include "review/report_summary.h"
#include "rig/app/fit/fit_verdict.h"
#include "rig/app/fit/orthogonality_file.h"
#include "rig/procedures/procedure.h"

namespace rig::app {

namespace {

template <typename T>
T named(const std::optional<T>& value, const char* option, const std::string& text) {
  if (!value) throw std::invalid_argument(std::string(option) + ": unknown value '" + text + "'");
  return *value;
}

FitRequest procedure_defaults(const db::SessionRecord& session) {
  if (!session.procedure) return {};
  const std::string source = "session " + std::to_string(session.id) + " procedure";
  return procedure_request(procedures::parse_procedure(*session.procedure, source));
}

solver::Vec3 parse_lab_field(const std::string& text) {
  solver::Vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !in.eof() ||
      !v.allFinite())
    throw std::invalid_argument("--lab-field: expected X,Y,Z in nT (table frame), not '" + text +
                                "'");
  return v;
}

FitRequest request_from(const FitChoices& args, const db::SessionRecord& session) {
  FitRequest request = procedure_defaults(session);
  solver::FitOptions& options = request.options;
  if (args.model)
    options.model = named(solver::model_from_string(*args.model), "--model", *args.model);
  if (args.loss) options.loss = named(solver::loss_from_string(*args.loss), "--loss", *args.loss);
  if (args.loss_scale_nT) options.loss_scale_nT = *args.loss_scale_nT;
  if (args.outlier_threshold) options.outlier_threshold = *args.outlier_threshold;
  if (args.no_cross_validation) options.cross_validate = false;
  if (!args.orthogonality_file.empty()) {
    options.orthogonality = read_orthogonality_file(args.orthogonality_file);
    options.orthogonality_source = args.orthogonality_file;
  }
  if (args.orthogonality_from) {
    request.orthogonality_from = args.orthogonality_from;
    options.orthogonality.reset();
  }
  if (!args.orthogonality_file.empty()) request.orthogonality_from.reset();
  if (!args.lab_field.empty()) {
    request.lab_field = {parse_lab_field(args.lab_field), std::nullopt};
  } else if (args.lab_field_from) {
    request.lab_field = {std::nullopt, args.lab_field_from};
  }
  request.phase = args.phase;
  request.include_unstable = args.include_unstable;
  if (args.drift)
    request.drift = *args.drift == "none"       ? DriftChoice::kNone
                    : *args.drift == "revisits" ? DriftChoice::kRevisits
                                                : DriftChoice::kReference;
  if (args.thermal)
    options.thermal =
        named(solver::thermal_order_from_string(*args.thermal), "--thermal", *args.thermal);
  request.test_session = args.test_session;
  if (!args.chain.empty()) {
    request.chain = parse_chain(args.chain);
    if (!request.chain)
      throw std::invalid_argument(
          "--chain: expected three links outer,middle,inner such as "
          "+z,+x,+y, not '" +
          args.chain + "'");
  }
  if (args.compose) {
    request.compose = named(solver::model_from_string(*args.compose), "--compose", *args.compose);
    if (*request.compose != solver::Model::kAttitude && *request.compose != solver::Model::kScalar)
      throw std::invalid_argument("--compose: expected attitude or scalar, not '" + *args.compose +
                                  "'");
  }
  // The procedure's compose belongs to its paired fit; another model asked for here drops it.
  else if (args.model && options.model != solver::Model::kAffine)
    request.compose.reset();
  return request;
}

// An option the chosen model would ignore is a mistake worth saying, not a silent no-op.
void refuse_unused_options(const FitChoices& args, const FitRequest& request) {
  const solver::Model model = request.options.model;
  const bool attitude = model == solver::Model::kAttitude;
  const bool uses_field = reads_lab_field(request.options) || request.compose;
  auto refuse = [](const std::string& option, const std::string& when) {
    throw std::invalid_argument(option + " is used only " + when);
  };
  if ((!args.lab_field.empty() || args.lab_field_from) && !uses_field)
    refuse(args.lab_field.empty() ? "--lab-field-from" : "--lab-field",
           "by --model attitude, --model scalar --thermal and --compose");
  if (!args.chain.empty() && !uses_field)
    refuse("--chain", "by --model attitude, --model scalar --thermal and --compose");
  if (args.phase && !reads_lab_field(request.options) && model != solver::Model::kOrthogonality)
    refuse("--phase", "by --model attitude, --model scalar --thermal and --model orthogonality");
  if ((args.orthogonality_from || !args.orthogonality_file.empty()) &&
      model != solver::Model::kAffine && !attitude)
    refuse(args.orthogonality_from ? "--orthogonality-from" : "--orthogonality",
           "by --model affine and --model attitude (the decomposition K = A C^-1)");
  if (request.options.thermal && model == solver::Model::kOrthogonality)
    refuse("--thermal", "by --model affine, attitude and scalar");
  if (request.options.thermal && request.compose)
    refuse("--thermal", "without --compose (the composed correction has no thermal form)");
  if (args.test_session && model == solver::Model::kOrthogonality)
    refuse("--test-session", "by --model affine, attitude and scalar");
}

}  // namespace

FitRequest fit_request(const FitChoices& choices, const db::SessionRecord& session) {
  const FitRequest request = request_from(choices, session);
  refuse_unused_options(choices, request);
  return request;
}

Report fit_and_store(db::Store& store, int64_t session_id, const FitRequest& request) {
  SessionFit made = fit_session(store, session_id, request);
  add_uncorrected_comparison(store, session_id, request, made.result);
  // The fit and its summary (what the session page and the HTML report draw from its readings,
  // issue 25) in one transaction: a fit is never stored without the summary of this build.
  db::Transaction transaction(store.database());
  const int64_t fit_id = store.add_fit(session_id, made.options, made.result,
                                       judge_fit(made.result, request.acceptance), made.pairs);
  internal::store_fit_summary(store, session_id, fit_id, made.result.readings,
                              made.pairs ? &made.fitted : nullptr);
  transaction.commit();
  // The report is of the fit as stored, read back (what a later `rig report` shows), but for
  // the per-reading results of a fit stored without them: those are the ones just made, which
  // reading them back would evaluate again to the same bits (tests/db/store_scale_test.cpp) at
  // the cost of reading every pair again.
  Report report{store.session(session_id),
                store.fit(session_id, fit_id, db::FitReadings::kWithout)};
  if (report.fit.result.readings.empty())
    report.fit.result.readings = std::move(made.result.readings);
  report.uncertainty = check_uncertainty(store, report.session, report.fit);
  return report;
}

Report fit_preview(const db::Store& store, int64_t session_id, const FitRequest& request) {
  SessionFit made = fit_session(store, session_id, request);
  add_uncorrected_comparison(store, session_id, request, made.result);
  const db::FitVerdict verdict = judge_fit(made.result, request.acceptance);
  db::FitRecord fit;
  fit.session_id = session_id;
  fit.created = db::utc_now_iso8601();
  fit.options = std::move(made.options);
  fit.result = std::move(made.result);
  fit.status = verdict.status;
  fit.reasons = verdict.reasons;
  Report report{store.session(session_id), std::move(fit)};
  report.uncertainty = check_uncertainty(store, report.session, report.fit);
  return report;
}

}  // namespace rig::app
