#include "rig/app/export/batch_export.h"

#include <set>
#include <stdexcept>

#include "rig/app/common/files.h"

namespace rig::app {

std::vector<ExportFile> make_batch_export(const db::Store& store, int64_t batch_id,
                                          const ExportRequest& request, const ExportPlan& plan) {
  const db::BatchRecord batch = store.batch(batch_id);
  std::vector<ExportFile> files;
  std::string refused;
  for (const auto& m : batch.members) {
    try {
      files.push_back(make_export(store, m.session_id, request, plan));
    } catch (const std::invalid_argument& e) {
      refused += "\n  " + m.slot + " session " + std::to_string(m.session_id) + ": " + e.what();
    }
  }
  if (!refused.empty())
    throw std::invalid_argument("batch " + std::to_string(batch_id) +
                                ": nothing written, these sensors' fits cannot go out:" + refused);
  // export_file_name has the session id in it: two sensors never share a name.
  std::set<std::string> names;
  for (const auto& f : files) {
    if (!names.insert(f.file_name).second)
      throw std::logic_error("two exports of batch " + std::to_string(batch_id) + " named " +
                             f.file_name);
  }
  return files;
}

std::vector<std::filesystem::path> write_batch_export(
    const std::filesystem::path& dir, const std::vector<ExportFile>& files,
    const std::vector<std::filesystem::path>& keep_out) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  for (const auto& f : files) {
    const auto path = dir / f.file_name;
    write_file_atomically(path, f.text, keep_out);
    written.push_back(path);
  }
  return written;
}

}  // namespace rig::app
