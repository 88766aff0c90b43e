// The review section of a session page (private to rig/web): what a reviewer does with the fit
// the page shows. Its routes are review_actions.cpp's (add_review_routes, routes.h).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "page.h"
#include "rig/app/review/sessions.h"
#include "rig/db/store.h"

namespace rig::web {

// <section id="review">: the fit's standing; links that open its HTML report and its
// certificate and download each export format; a form for an export's options; and, on an
// editing server, the way to accept it (a confirmation page first). Nothing without a fit.
void review_section(app::Html& h, const Context& c, const app::SessionSummary& summary,
                    const std::vector<db::FitRecord>& fits, std::optional<int64_t> shown);

}  // namespace rig::web
