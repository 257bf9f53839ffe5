// The screening server's durable state, in one SQLite database file: access
// tokens, sessions, their turns, the episode recorded when a session ends, and
// an append-only audit log. The schema, migrations policy, durability and
// error mapping are described in docs/store.md; the schema itself is
// schema/migrations/NNNN_*.sql, compiled into this library.
//
// Store is an interface so that the server's tests can substitute a fake or
// wrap the real store in one that fails on command; Store::Open returns the
// SQLite implementation.
//
// Errors (every method; specific cases are listed per method):
//   kUnavailable   transient, retry later (503): disk full, read-only file or
//                  file system, I/O error, the file locked by another process
//                  for longer than busy_timeout_ms, out of memory. The store
//                  stays usable: the failed transaction is rolled back, and
//                  the next write reopens the connection (files SQLite opened
//                  read-only stay so for a connection's life), so the store
//                  recovers by itself once the cause is removed.
//   kCorruption    the file is damaged or is not a database.
//   kInvalidArgument  the input breaks a schema constraint (bad role or mode,
//                  empty bundle id, p outside [0, 1], invalid episode JSON...);
//                  the message names the constraint.
//   kInternal      a bug (misuse of SQLite, an invariant that did not hold).
//
// Durability: when a write method returns OK (AppendTurn: kInserted) the data
// is committed; with StoreOptions::synchronous_full (the default) it is also
// fsync'ed and survives a power cut.
//
// Thread-safety: all methods may be called concurrently. The implementation
// holds one SQLite connection guarded by a mutex, so calls are serialised
// (each is one short transaction). Several processes may open the same file
// (WAL mode: readers never block the writer); writers wait up to
// busy_timeout_ms for each other. Do not carry a Store across fork(): open a
// new one in the child.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

struct StoreOptions {
  // How long (ms) a write waits for another connection to release the
  // database lock before failing with kUnavailable. Default 5000: rides out an
  // operator's short transaction; longer holds request threads longer.
  int busy_timeout_ms = 5000;
  // true (default): PRAGMA synchronous=FULL, every commit is fsync'ed, so an
  // acknowledged write survives a power cut (about one fsync per write).
  // false: synchronous=NORMAL, an acknowledged write survives a process crash,
  // and the file is never corrupted, but the last commits before a power cut
  // can be lost. Only for tests and throw-away simulations.
  bool synchronous_full = true;
  // Current time in milliseconds since the Unix epoch (UTC), used for every
  // *_ms field the store sets. Empty (default): the system clock. Tests inject
  // a fake. Stored times never go backwards within a row (updated/ended/revoked
  // times are at least the creation time) even if this clock does.
  std::function<std::int64_t()> clock_ms;
  // WAL checkpoints (docs/store.md, "Checkpoints"): a commit that leaves at
  // least `checkpoint_pages` pages in the WAL asks a background thread for a
  // checkpoint; one that leaves `checkpoint_force_pages` runs it itself.
  int checkpoint_pages = 1000;
  int checkpoint_force_pages = 2000;
};

// Prefix of every plaintext token, so a leaked token is recognisable (secret
// scanners, logs): "scr_" followed by 43 base64url characters (32 random bytes).
inline constexpr std::string_view kTokenPrefix = "scr_";

// Largest `limit` accepted by ListSessions and AuditLog.
inline constexpr int kStoreMaxPageSize = 1000;

struct TokenRecord {
  std::int64_t id = 0;
  std::string role;  // "clinician" | "admin"
  std::string label;
  std::int64_t created_ms = 0;
  bool revoked = false;
  std::int64_t revoked_ms = 0;  // 0 when not revoked
  std::int64_t expires_ms = 0;  // 0: never expires; else it stops authenticating at this time
};

struct SessionRecord {
  std::string id;  // chosen by the caller: 1..128 bytes, unguessable
  std::int64_t token_id = 0;
  std::string participant_ref;  // pseudonymous reference, <= 200 characters, may be empty
  std::string mode;             // "live" | "simulated"
  std::string simulator;        // empty for live sessions; required for simulated ones
  int max_turns = 0;            // >= 1: agent questions after the greeting (turn 1)
  std::string bundle_id;        // the model bundle serving the session, non-empty
  // Set by the store (ignored by CreateSession):
  std::string status;  // "open" | "ended"
  std::int64_t created_ms = 0;
  std::int64_t updated_ms = 0;  // last turn appended, or end
  std::int64_t ended_ms = 0;    // 0 while open
  std::string end_reason;       // empty while open
};

struct TurnRecord {
  std::string session_id;
  int turn = 0;  // 1, 2, ... without gaps
  std::string question_id;
  std::string response_text;
  std::vector<float> response_vector;  // stored bit-exact (float32 little-endian)
  double p_mci = 0;                    // in [0, 1]
  double p_nl = 0;                     // in [0, 1]
  int tau = 0;
  std::string chosen_by = "agent";  // "agent" | "clinician" (who chose the question)
  std::string question_text;        // the text asked when reworded; "" (NULL) = the catalogue's
  std::string bundle_id;            // the bundle that scored this turn, non-empty
  std::int64_t created_ms = 0;      // set by the store (ignored by AppendTurn)
};

struct EpisodeRecord {
  std::string session_id;
  std::string bundle_id;
  std::string episode_json;
  std::int64_t created_ms = 0;
};

struct AuditRecord {
  std::int64_t id = 0;  // increasing in insertion order
  std::int64_t at_ms = 0;
  std::optional<std::int64_t> token_id;  // nullopt: no authenticated token
  std::string action;                    // 1..100 bytes, e.g. "session.create"
  std::string session_id;                // empty: none
  std::string detail;
};

// An audit entry written in the same transaction as the change it records
// (CreateSession, EndSession), so neither is ever stored without the other.
// The session is the one being changed.
struct SessionAudit {
  std::optional<std::int64_t> token_id;  // the caller; nullopt: none
  std::string action;                    // 1..100 bytes, e.g. "session.create"
  std::string detail;
};

// What DeleteParticipant removed.
struct ParticipantDeletion {
  std::vector<std::string> session_ids;  // by (created_ms, id)
  std::int64_t turns = 0;
  std::int64_t episodes = 0;
};

// One page of ListSessions.
struct SessionPage {
  std::vector<SessionRecord> items;
  // Pass as `after_id` for the next page; empty when this is the last page.
  std::string next_cursor;
};

// What AppendTurn did.
struct AppendOutcome {
  enum Kind {
    kInserted,    // the turn was written (and is durable)
    kDuplicate,   // the same turn (question_id and response_text) was already stored: a retry
    kConflict,    // a different turn with this number is stored
    kOutOfOrder,  // turn != number of stored turns + 1
  };
  Kind kind = kInserted;
  // kInserted: the record as written (created_ms set); kDuplicate, kConflict:
  // the record already stored; kOutOfOrder: empty.
  TurnRecord stored;
  // The turn number the store will accept next (stored turns + 1, after this call).
  int next_turn = 1;
};

// The numbering rule of AppendTurn, stated once: how `turn` relates to a
// session holding `stored_turns` turns, where `stored` is the stored turn
// numbered turn.turn (required when 1 <= turn.turn <= stored_turns, else
// ignored). kInserted means "the next turn": it may be written. The store
// applies it inside its transaction; the screening service applies it to its
// in-memory copy first, so a retry or a conflict is answered without scoring.
// Precondition: turn.turn >= 1.
AppendOutcome::Kind ClassifyAppend(int stored_turns, const TurnRecord* stored,
                                   const TurnRecord& turn);

// One schema migration compiled into the library from
// schema/migrations/NNNN_name.sql.
struct Migration {
  int version;            // NNNN: 1, 2, ... without gaps
  std::string_view name;  // file name, e.g. "0001_initial.sql"
  std::string_view sql;
};

// The migrations compiled into this build, in version order. Their count is
// the schema version this build writes.
std::span<const Migration> CompiledMigrations();

class Store {
 public:
  // Opens (creating if missing) the database at `path`, sets WAL mode,
  // foreign keys, busy timeout and synchronous level, and applies the
  // compiled migrations newer than its PRAGMA user_version, each in its own
  // transaction (a failed migration leaves the previous version intact).
  // Errors: kFailedPrecondition when the file's schema is newer than this
  // build (both versions in the message): an older server must not write to
  // it; kCorruption when the file is not a SQLite database; kUnavailable when
  // it cannot be opened or migrated now (missing directory, permissions,
  // locked, disk full). A file that is up to date but read-only opens: reads
  // work and writes fail with kUnavailable until it becomes writable.
  static Result<std::unique_ptr<Store>> Open(const std::string& path,
                                             const StoreOptions& options = {});

  virtual ~Store() = default;
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // PRAGMA user_version of the open database (== CompiledMigrations().size()).
  virtual Result<int> SchemaVersion() = 0;

  // --- Tokens -----------------------------------------------------------------

  // Creates a token with `role` ("clinician" | "admin") and a free-text
  // `label` (<= 200 bytes) and returns its plaintext, which is not stored (only
  // its SHA-256 is): the caller shows it once. `expires_ms`: 0 for a token
  // that never expires, else the time (ms since the epoch) from which it no
  // longer authenticates. kInvalidArgument: bad role or label, or
  // `expires_ms` not after now. The caller records the creation in the audit
  // log.
  virtual Result<std::string> CreateToken(std::string_view role, std::string_view label,
                                          std::int64_t expires_ms) = 0;
  Result<std::string> CreateToken(std::string_view role, std::string_view label) {
    return CreateToken(role, label, 0);
  }
  // The live token whose plaintext is `plaintext`; nullopt when there is none,
  // it is revoked or expired (by the store's clock), or `plaintext` is
  // malformed.
  virtual Result<std::optional<TokenRecord>> FindToken(std::string_view plaintext) = 0;
  // Revokes token `id`; revoking a revoked token is OK and keeps the first
  // revocation time. kNotFound: no such token.
  virtual Status RevokeToken(std::int64_t id) = 0;
  // All tokens, revoked ones included, by id.
  virtual Result<std::vector<TokenRecord>> ListTokens() = 0;

  // --- Sessions ---------------------------------------------------------------

  // Stores a new open session from the caller's fields of `session` (status
  // and times are set by the store). kAlreadyExists: the id is taken;
  // kInvalidArgument: a field breaks the schema (bad mode, simulator not
  // matching mode, max_turns < 1, unknown token...).
  // With `audit`, its entry is written in the same transaction (a refused
  // entry refuses the session too).
  virtual Status CreateSession(const SessionRecord& session,
                               const std::optional<SessionAudit>& audit) = 0;
  Status CreateSession(const SessionRecord& session) { return CreateSession(session, {}); }
  // The session `id`, or nullopt.
  virtual Result<std::optional<SessionRecord>> GetSession(std::string_view id) = 0;
  // Up to `limit` (1..kStoreMaxPageSize) sessions ordered by (created_ms, id),
  // starting after the session `after_id` ("" = from the start), of token
  // `token_id` only or of all tokens (nullopt). kInvalidArgument: bad limit, or
  // `after_id` is not a session in the listing.
  virtual Result<SessionPage> ListSessions(std::optional<std::int64_t> token_id, int limit,
                                           std::string_view after_id) = 0;
  // All open sessions, by (created_ms, id): what to resume at start-up.
  virtual Result<std::vector<SessionRecord>> OpenSessions() = 0;

  // Ends session `id`: status "ended", ended_ms, `reason` (non-empty), and
  // stores the episode (`episode_json` must be valid JSON; `bundle_id` is the
  // bundle that produced it), all in one transaction. kNotFound: no such
  // session; kFailedPrecondition: already ended; kInvalidArgument: empty
  // reason or bundle id, invalid JSON (nothing is changed).
  // With `audit`, its entry is written in the same transaction.
  virtual Status EndSession(std::string_view id, std::string_view reason,
                            std::string_view episode_json, std::string_view bundle_id,
                            const std::optional<SessionAudit>& audit) = 0;
  Status EndSession(std::string_view id, std::string_view reason, std::string_view episode_json,
                    std::string_view bundle_id) {
    return EndSession(id, reason, episode_json, bundle_id, {});
  }
  // The episode of ended session `session_id`, or nullopt.
  virtual Result<std::optional<EpisodeRecord>> GetEpisode(std::string_view session_id) = 0;

  // Deletes every session whose participant_ref is `participant_ref`
  // (non-empty), with their turns and episodes, in one transaction that
  // also appends an audit entry of `audit`'s token and action whose detail
  // the store writes (what was deleted: {"sessions": [ids], "turns": n,
  // "episodes": n}; neither the reference nor any content; `audit.detail` is
  // ignored). Audit entries already naming those sessions stay
  // (the log is append-only; it holds no answers). Deleting a reference with
  // no sessions deletes nothing and still records the audit entry.
  // kInvalidArgument: empty reference or a bad audit entry.
  virtual Result<ParticipantDeletion> DeleteParticipant(std::string_view participant_ref,
                                                        const SessionAudit& audit) = 0;

  // CreateSession and EndSession without waiting for the commit, as
  // AppendTurnAsync below: `done` gets what the synchronous call would have
  // returned, from the commit thread (the defaults, for test doubles: the
  // synchronous call, then `done` on the caller's thread).
  using WriteDone = std::function<void(Status)>;
  // By value: an implementation that queues the write keeps its arguments.
  // NOLINTBEGIN(performance-unnecessary-value-param)
  virtual void CreateSessionAsync(SessionRecord session, std::optional<SessionAudit> audit,
                                  WriteDone done) {
    done(CreateSession(session, audit));
  }
  virtual void EndSessionAsync(std::string id, std::string reason, std::string episode_json,
                               std::string bundle_id, std::optional<SessionAudit> audit,
                               WriteDone done) {
    done(EndSession(id, reason, episode_json, bundle_id, audit));
  }
  // NOLINTEND(performance-unnecessary-value-param)

  // --- Turns ------------------------------------------------------------------

  // Appends `turn` to its session in one transaction, idempotently:
  //   - turn.turn is stored with the same question_id and response_text:
  //     kDuplicate (a client retry; nothing written; answered the same way
  //     after the session ended);
  //   - it is stored with different content: kConflict;
  //   - turn.turn != stored turns + 1: kOutOfOrder;
  //   - otherwise the turn is written, the session's updated_ms bumped, and
  //     the result is kInserted once the commit is durable.
  // Error statuses: kNotFound: no such session; kFailedPrecondition: the
  // session has ended, or turn.turn > its max_turns + 1 (the greeting is turn 1); kInvalidArgument:
  // turn < 1, p_mci/p_nl not in [0, 1] (NaN included), empty question or bundle id.
  virtual Result<AppendOutcome> AppendTurn(const TurnRecord& turn) = 0;
  // AppendTurn without waiting for the commit: `done` is called exactly once
  // with what AppendTurn would have returned, after the group commit holding
  // the turn is durable (or has failed). The SQLite store queues the turn
  // and returns at once; its commit thread (started by the first
  // asynchronous call, joined when the store is destroyed, after writing
  // what is queued) writes the batches and calls every asynchronous `done`
  // there, also for a turn that a synchronous caller's batch wrote. So
  // `done` should be short (it delays the next batch), may call the store
  // and may take locks, but nothing may wait for a `done` while holding a
  // lock that it takes. This default, for test doubles, calls AppendTurn and
  // then `done` on the caller's thread.
  using AppendDone = std::function<void(Result<AppendOutcome>)>;
  // By value: an implementation that queues the turn keeps both.
  // NOLINTBEGIN(performance-unnecessary-value-param)
  virtual void AppendTurnAsync(TurnRecord turn, AppendDone done) { done(AppendTurn(turn)); }
  // NOLINTEND(performance-unnecessary-value-param)
  // The turns of `session_id` in turn order (empty for an unknown session).
  virtual Result<std::vector<TurnRecord>> GetTurns(std::string_view session_id) = 0;

  // --- Audit log --------------------------------------------------------------

  // Appends an entry. `token_id`: the authenticated caller (nullopt: none);
  // `action`: 1..100 bytes, e.g. "session.create"; `session_id`: "" for none
  // (need not exist); `detail`: free text or JSON. Entries cannot be changed
  // or deleted afterwards (the schema refuses it).
  virtual Status Audit(std::optional<std::int64_t> token_id, std::string_view action,
                       std::string_view session_id, std::string_view detail) = 0;
  // The newest `limit` (1..kStoreMaxPageSize) entries, newest first.
  virtual Result<std::vector<AuditRecord>> AuditLog(int limit) = 0;

  // --- Health -----------------------------------------------------------------

  // PRAGMA integrity_check and foreign_key_check: OK, or kCorruption with
  // their report. Reads the whole file: for start-up and operators, not for
  // every probe.
  virtual Status IntegrityCheck() = 0;
  // Commits one tiny write (a one-row table), so a readiness probe learns
  // whether writes work now: kUnavailable when the file or file system is
  // read-only or the database is locked, and when the disk is full if the
  // write needs the WAL to grow (a full disk can go unnoticed until then).
  // Costs one fsync; call it at most about once a second.
  virtual Status ProbeWritable() = 0;

 protected:
  Store() = default;
};

}  // namespace screener
