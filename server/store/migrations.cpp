// The schema migrations compiled into the library. The array's entries come
// from schema/migrations/NNNN_*.sql: server/CMakeLists.txt generates
// store_migrations.inc from them at configure time (re-running when a file is
// added or changed), so the server never needs the source tree at run time.
#include <array>

#include "server/store/store.h"

namespace screener {
namespace {

constexpr Migration kMigrations[] = {
#include "store_migrations.inc"
};

}  // namespace

std::span<const Migration> CompiledMigrations() { return kMigrations; }

}  // namespace screener
