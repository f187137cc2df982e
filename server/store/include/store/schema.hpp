#pragma once
// The numbered schema migrations of the sweep database. Migration k (1-based) is applied once,
// in its own BEGIN IMMEDIATE transaction, and recorded in schema_migrations. Never edit a
// released migration: add the next one.

#include <string_view>
#include <vector>

#include "store/sqlite.hpp"

namespace sphbim::store {

const std::vector<std::string_view>& schema_migrations();

/// Applies the missing migrations; returns the schema version. Throws if the file was written
/// by a newer schema than this build knows.
int migrate(Connection& db);

}  // namespace sphbim::store
