// A fault-injecting SQLite VFS for the tests (docs/reliability.md, "Fault
// injection"): registered as the process's default VFS, it passes every call
// to the real one and counts each write, sync and truncate as an I/O point;
// from point `fail_from` on (0: never) each fails with an I/O error, a full
// disk or a short write (half the bytes reach the file), until the test sets
// `fail_from` back to 0. Opens are counted apart (`opens`, `fail_opens_from`),
// and fail with SQLITE_CANTOPEN (SQLITE_FULL for a full disk).
//
// Thread-safety: the counters are atomics; `fault` is set while no I/O runs.
// Header-only, one copy per test executable.
#pragma once

#include <sqlite3.h>

#include <atomic>
#include <string>

namespace screener::testing::fault_vfs {

enum class Fault { kIoError, kDiskFull, kShortWrite };

// A fault's name, for the sweeps' parameterized test names.
inline std::string FaultName(Fault f) {
  switch (f) {
    case Fault::kIoError:
      return "EIO";
    case Fault::kDiskFull:
      return "ENOSPC";
    case Fault::kShortWrite:
      return "ShortWrite";
  }
  return "unknown";
}

struct FaultState {
  std::atomic<long> points{0};           // write, sync and truncate calls so far
  std::atomic<long> fail_from{0};        // 0: no fault; else fail every point >= this
  std::atomic<long> opens{0};            // file opens so far (counted apart)
  std::atomic<long> fail_opens_from{0};  // 0: none; else every open >= this fails
  Fault fault = Fault::kIoError;
};
inline FaultState g_faults;
inline sqlite3_vfs* g_real = nullptr;

struct ShimFile {
  sqlite3_file base;
  sqlite3_file* real;  // allocated right after this struct
};

inline sqlite3_file* Real(sqlite3_file* f) { return reinterpret_cast<ShimFile*>(f)->real; }

// Counts one I/O point; the error to return for it, or SQLITE_OK.
inline int Point(int io_error) {
  const long n = ++g_faults.points;
  const long from = g_faults.fail_from.load();
  if (from == 0 || n < from) return SQLITE_OK;
  return g_faults.fault == Fault::kDiskFull ? SQLITE_FULL : io_error;
}

inline int ShimWrite(sqlite3_file* f, const void* data, int n, sqlite3_int64 offset) {
  const int rc = Point(SQLITE_IOERR_WRITE);
  if (rc == SQLITE_OK) return Real(f)->pMethods->xWrite(Real(f), data, n, offset);
  if (g_faults.fault == Fault::kShortWrite && n > 1)  // half of it reaches the file
    (void)Real(f)->pMethods->xWrite(Real(f), data, n / 2, offset);
  return rc;
}
inline int ShimSync(sqlite3_file* f, int flags) {
  const int rc = Point(SQLITE_IOERR_FSYNC);
  return rc != SQLITE_OK ? rc : Real(f)->pMethods->xSync(Real(f), flags);
}
inline int ShimTruncate(sqlite3_file* f, sqlite3_int64 size) {
  const int rc = Point(SQLITE_IOERR_TRUNCATE);
  return rc != SQLITE_OK ? rc : Real(f)->pMethods->xTruncate(Real(f), size);
}
inline int ShimClose(sqlite3_file* f) { return Real(f)->pMethods->xClose(Real(f)); }
inline int ShimRead(sqlite3_file* f, void* out, int n, sqlite3_int64 offset) {
  return Real(f)->pMethods->xRead(Real(f), out, n, offset);
}
inline int ShimFileSize(sqlite3_file* f, sqlite3_int64* size) {
  return Real(f)->pMethods->xFileSize(Real(f), size);
}
inline int ShimLock(sqlite3_file* f, int level) { return Real(f)->pMethods->xLock(Real(f), level); }
inline int ShimUnlock(sqlite3_file* f, int level) {
  return Real(f)->pMethods->xUnlock(Real(f), level);
}
inline int ShimCheckReservedLock(sqlite3_file* f, int* out) {
  return Real(f)->pMethods->xCheckReservedLock(Real(f), out);
}
inline int ShimFileControl(sqlite3_file* f, int op, void* arg) {
  return Real(f)->pMethods->xFileControl(Real(f), op, arg);
}
inline int ShimSectorSize(sqlite3_file* f) { return Real(f)->pMethods->xSectorSize(Real(f)); }
inline int ShimDeviceCharacteristics(sqlite3_file* f) {
  return Real(f)->pMethods->xDeviceCharacteristics(Real(f));
}
inline int ShimShmMap(sqlite3_file* f, int page, int size, int extend, void volatile** out) {
  return Real(f)->pMethods->xShmMap(Real(f), page, size, extend, out);
}
inline int ShimShmLock(sqlite3_file* f, int offset, int n, int flags) {
  return Real(f)->pMethods->xShmLock(Real(f), offset, n, flags);
}
inline void ShimShmBarrier(sqlite3_file* f) { Real(f)->pMethods->xShmBarrier(Real(f)); }
inline int ShimShmUnmap(sqlite3_file* f, int del) {
  return Real(f)->pMethods->xShmUnmap(Real(f), del);
}

inline const sqlite3_io_methods kShimMethods = {
    2,  // no xFetch / xUnfetch: the store does not use memory-mapped I/O
    ShimClose,
    ShimRead,
    ShimWrite,
    ShimTruncate,
    ShimSync,
    ShimFileSize,
    ShimLock,
    ShimUnlock,
    ShimCheckReservedLock,
    ShimFileControl,
    ShimSectorSize,
    ShimDeviceCharacteristics,
    ShimShmMap,
    ShimShmLock,
    ShimShmBarrier,
    ShimShmUnmap,
    nullptr,
    nullptr};

inline int ShimOpen(sqlite3_vfs* vfs, const char* name, sqlite3_file* f, int flags,
                    int* out_flags) {
  auto* shim = reinterpret_cast<ShimFile*>(f);
  shim->real = reinterpret_cast<sqlite3_file*>(shim + 1);
  const long n = ++g_faults.opens;
  const long from = g_faults.fail_opens_from.load();
  if (from != 0 && n >= from) {
    shim->base.pMethods = nullptr;
    return g_faults.fault == Fault::kDiskFull ? SQLITE_FULL : SQLITE_CANTOPEN;
  }
  const int rc = g_real->xOpen(g_real, name, shim->real, flags, out_flags);
  shim->base.pMethods =
      rc == SQLITE_OK && shim->real->pMethods != nullptr ? &kShimMethods : nullptr;
  (void)vfs;
  return rc;
}

// Registers the shim as the default VFS (once per process); false when
// SQLite refused it.
inline bool InstallShim() {
  static sqlite3_vfs shim;
  if (g_real != nullptr) return true;
  g_real = sqlite3_vfs_find(nullptr);
  shim = *g_real;
  shim.zName = "screener-faults";
  shim.szOsFile = static_cast<int>(sizeof(ShimFile)) + g_real->szOsFile;
  shim.xOpen = ShimOpen;
  return sqlite3_vfs_register(&shim, /*makeDflt=*/1) == SQLITE_OK;
}

}  // namespace screener::testing::fault_vfs
