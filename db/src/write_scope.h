// A write that is atomic on its own or nests inside a caller's transaction (private to db/).
#pragma once

#include <string>

#include "rig/db/database.h"

namespace rig::db {

// Outside a transaction it is a Transaction (BEGIN IMMEDIATE, so that a writer waits for the
// lock up front instead of failing to upgrade a read lock with SQLITE_BUSY); inside one it is
// a SAVEPOINT, so that e.g. Store::add_step is all-or-nothing within the importer's
// transaction too. Rolls back in the destructor unless commit() was called; never throws there.
class WriteScope {
 public:
  explicit WriteScope(Database& db);
  ~WriteScope();
  WriteScope(const WriteScope&) = delete;
  WriteScope& operator=(const WriteScope&) = delete;
  void commit();

 private:
  Database& db_;
  bool savepoint_ = false;
  bool done_ = false;
};

}  // namespace rig::db
