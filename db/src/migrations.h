// Schema migrations (private to db/): PRAGMA user_version is the number of migrations applied.
#pragma once

#include "rig/db/database.h"

namespace rig::db {

// The schema version this build writes and reads.
int current_schema_version();

// Throws DatabaseRefused unless the file is empty or rig's: a negative or newer user_version,
// tables without a rig schema version (another program's database), or a version without
// rig's tables. Reads only.
void refuse_foreign_schema(const Database& db);

// Brings the database forward to current_schema_version(), one transaction per migration.
// Throws Error for a database newer than this build, and for a read-only open of an older one
// (which cannot be migrated; the message says to open it read-write once).
void migrate(Database& db, Database::Mode mode);

// The central store (central_schema.cpp): its version (0 before rig made its tables), and its
// migration to current_schema_version(), or DatabaseRefused / SchemaNeedsMigration as above.
int central_schema_version(const Database& db);
void migrate_central(Database& db, Database::Mode mode);

}  // namespace rig::db
