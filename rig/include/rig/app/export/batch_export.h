// `rig export --batch ID --format F -o DIR/` (issue 29): one file per sensor of a batch, each
// the export its session alone would give, named by export_file_name() (the serial first,
// escaped for a file name).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "rig/app/export/export_request.h"

namespace rig::app {

// Every member's file, or none: a member whose fit cannot go out (no fit, none accepted for a
// firmware format) is refused with std::invalid_argument naming each such sensor and why, so
// that a batch is never exported in part by accident.
std::vector<ExportFile> make_batch_export(const db::Store& store, int64_t batch_id,
                                          const ExportRequest& request, const ExportPlan& plan);

// Writes `files` into `dir` (made when missing), each atomically; returns the paths written.
// `keep_out`: files that must not be overwritten (the database's).
std::vector<std::filesystem::path> write_batch_export(
    const std::filesystem::path& dir, const std::vector<ExportFile>& files,
    const std::vector<std::filesystem::path>& keep_out);

}  // namespace rig::app
