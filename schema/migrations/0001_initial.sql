-- 0001_initial: the screening server's first schema.
--
-- Conventions (see docs/store.md):
--   * times are INTEGER milliseconds since the Unix epoch, UTC (columns *_at);
--   * STRICT tables, so a value of the wrong type is refused instead of coerced;
--   * optional values are NULL, never '' or 0;
--   * the C++ store validates nothing the schema can check itself: these CHECKs
--     are the single source of truth, and they hold for any client of the file
--     (an operator's sqlite3 shell included).
-- This file runs inside one transaction with foreign_keys=ON; it must not
-- contain BEGIN/COMMIT. Released migrations are never edited: add 0002_*.sql.

-- Which migrations built this file, when, and the SHA-256 of each one's SQL
-- (PRAGMA user_version is the authoritative version; this is the audit trail).
CREATE TABLE schema_migrations (
  version    INTEGER PRIMARY KEY CHECK (version >= 1),
  name       TEXT    NOT NULL,
  sql_sha256 TEXT    NOT NULL CHECK (length(sql_sha256) = 64),
  applied_at INTEGER NOT NULL
) STRICT;

-- Bearer tokens. Only the SHA-256 of the plaintext is kept: a copy of the file
-- does not let anyone authenticate. Rows are never deleted (revoked instead),
-- and AUTOINCREMENT guarantees an id is never reused, because sessions and the
-- audit log refer to tokens by id.
CREATE TABLE tokens (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  token_sha256 TEXT    NOT NULL UNIQUE CHECK (length(token_sha256) = 64),
  role         TEXT    NOT NULL CHECK (role IN ('clinician', 'admin')),
  label        TEXT    NOT NULL CHECK (length(label) <= 200),
  created_at   INTEGER NOT NULL,
  revoked_at   INTEGER CHECK (revoked_at IS NULL OR revoked_at >= created_at)
) STRICT;

-- One screening conversation. `id` is chosen by the server (an unguessable
-- identifier); `participant_ref` is a pseudonymous reference, never a name.
-- A live session has no simulator; a simulated one names it.
CREATE TABLE sessions (
  id              TEXT    PRIMARY KEY CHECK (length(id) BETWEEN 1 AND 128),
  token_id        INTEGER NOT NULL REFERENCES tokens (id),
  participant_ref TEXT    NOT NULL CHECK (length(participant_ref) <= 200),
  mode            TEXT    NOT NULL CHECK (mode IN ('live', 'simulated')),
  simulator       TEXT,
  max_turns       INTEGER NOT NULL CHECK (max_turns >= 1),
  bundle_id       TEXT    NOT NULL CHECK (length(bundle_id) > 0),
  status          TEXT    NOT NULL CHECK (status IN ('open', 'ended')),
  created_at      INTEGER NOT NULL,
  updated_at      INTEGER NOT NULL CHECK (updated_at >= created_at),
  ended_at        INTEGER,
  end_reason      TEXT,
  -- NULL makes a CHECK pass, hence the explicit IS [NOT] NULL tests.
  CONSTRAINT sessions_simulator_matches_mode
  CHECK ((mode = 'live' AND simulator IS NULL) OR
         (mode = 'simulated' AND simulator IS NOT NULL AND length(simulator) > 0)),
  CONSTRAINT sessions_end_matches_status
  CHECK ((status = 'open' AND ended_at IS NULL AND end_reason IS NULL) OR
         (status = 'ended' AND ended_at IS NOT NULL AND ended_at >= created_at AND
          end_reason IS NOT NULL AND length(end_reason) > 0))
) STRICT, WITHOUT ROWID;

-- Listing pages walk (created_at, id); per-token listing adds token_id first.
CREATE INDEX sessions_by_created ON sessions (created_at, id);
CREATE INDEX sessions_by_token_created ON sessions (token_id, created_at, id);
-- Start-up resume reads the open sessions only.
CREATE INDEX sessions_open ON sessions (created_at, id) WHERE status = 'open';

-- The turns of a session, numbered 1, 2, ... without gaps (the store appends
-- turn n+1 only). response_vector is the encoder's output as float32
-- little-endian. Turns are immutable once written.
CREATE TABLE turns (
  session_id      TEXT    NOT NULL REFERENCES sessions (id),
  turn            INTEGER NOT NULL CHECK (turn >= 1),
  question_id     TEXT    NOT NULL CHECK (length(question_id) > 0),
  response_text   TEXT    NOT NULL,
  response_vector BLOB    NOT NULL CHECK (length(response_vector) % 4 = 0),
  p_mci           REAL    NOT NULL CHECK (p_mci BETWEEN 0.0 AND 1.0),
  p_nl            REAL    NOT NULL CHECK (p_nl BETWEEN 0.0 AND 1.0),
  tau             INTEGER NOT NULL,
  bundle_id       TEXT    NOT NULL CHECK (length(bundle_id) > 0),
  created_at      INTEGER NOT NULL,
  PRIMARY KEY (session_id, turn)
) STRICT, WITHOUT ROWID;

CREATE TRIGGER turns_immutable BEFORE UPDATE ON turns
BEGIN
  SELECT RAISE(ABORT, 'turns are immutable');
END;

-- The end-of-session record (the episode the agent produced), written in the
-- same transaction that ends the session.
CREATE TABLE episodes (
  session_id   TEXT    PRIMARY KEY REFERENCES sessions (id),
  bundle_id    TEXT    NOT NULL CHECK (length(bundle_id) > 0),
  episode_json TEXT    NOT NULL CHECK (json_valid(episode_json)),
  created_at   INTEGER NOT NULL
) STRICT, WITHOUT ROWID;

-- Who did what, append-only. session_id has no foreign key on purpose: an
-- attempt on a session that does not exist is worth recording too.
CREATE TABLE audit_log (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  at         INTEGER NOT NULL,
  token_id   INTEGER REFERENCES tokens (id),
  action     TEXT    NOT NULL CHECK (length(action) BETWEEN 1 AND 100),
  session_id TEXT,
  detail     TEXT    NOT NULL
) STRICT;

CREATE INDEX audit_log_by_session ON audit_log (session_id) WHERE session_id IS NOT NULL;

CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only');
END;

CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only');
END;

-- One row, rewritten by ProbeWritable(): a real, committed write, so a
-- readiness probe notices a read-only or full disk, not only a held lock.
CREATE TABLE write_probe (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  at INTEGER NOT NULL
) STRICT;
