// The screening service: screener-server's core, apart from HTTP and JSON.
//
// It holds one in-memory ScreeningSession per open session (resumed from the
// store at start-up); an ended session leaves memory and is read from the
// store (record, transcript, the episode's last prediction) when asked for,
// so memory does not grow with the sessions served; authenticates bearer tokens (with a short
// cache), applies per-token rate limits, and answers typed calls with the v1 wire structs of
// common/api/v1.h. The HTTP edge (server/api.h) parses requests into those structs, calls this, and
// maps the results and Status errors to responses; nothing here knows of HTTP.
//
// Errors are Status values; the edge maps their codes to HTTP statuses:
//   kInvalidArgument 400, kUnauthenticated 401, kPermissionDenied 403,
//   kNotFound 404 (also for a
//   session of another caller: sessions are invisible across tokens, admins
//   see all), kFailedPrecondition / kAlreadyExists 409, kUnavailable /
//   kIOError 503 (the store; retry), anything else 500.
// Where one code covers several cases that a client must tell apart, the
// Status carries a reason() from `reason::` below (the edge turns it into
// the problem `type`).
//
// A turn is one decision (PostTurn): ClassifyAppend (the store's numbering
// rule) on the in-memory turns answers retries and conflicts; the runtime
// previews the state after the answer; the turn is written to the store; only
// once that write is durable does the in-memory session commit the preview.
// A failed write leaves the session exactly as it was, so a retry can succeed.
// PostTurnAsync does the same without waiting for the write: the HTTP edge
// uses it so that no request thread sleeps on an fsync.
//
// Ownership: the bundle, catalogue and store are borrowed and must outlive
// the service.
// Thread-safety: every method may be called concurrently; calls on one
// session are serialised by that session's mutex, and a turn or end waits
// while another write of the same session is in flight (reads do not: they
// see the session as it was before that write).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/api/v1.h"
#include "common/catalogue.h"
#include "common/status.h"
#include "models/runtime/bundle.h"
#include "server/store/store.h"

namespace screener::service {

struct ServiceOptions {
  // Token bucket per token: `rate_burst` requests at once, refilled at
  // `rate_per_second`. Over it, Admit() refuses with a retry time.
  double rate_per_second = 200.0;
  double rate_burst = 400.0;
  int page_default = 20;  // ListSessions without a limit
  int page_max = 100;     // largest ListSessions limit
  // How long a valid token is trusted without asking the store (a revocation
  // takes effect within this time). 0: ask the store every time.
  int token_cache_ms = 5000;
  // Failed authentications (an unknown or revoked token) per remote address:
  // a bucket of `failed_auth_burst` failures, refilled at
  // `failed_auth_per_second`. Once it is empty, AdmitAuthentication refuses
  // that address (any token, valid or not) until it refills: guessing tokens
  // costs time. Default: 20 at once, then one every 5 s.
  double failed_auth_burst = 20.0;
  double failed_auth_per_second = 0.2;
  // For how long after a store write failed (kUnavailable / kIOError: disk
  // full, read-only, I/O error) Ready() reports not ready, unless a write
  // succeeds meanwhile. Its own probe is one tiny row, which may fit where a
  // turn does not. 0: only the probe counts.
  int write_failure_ready_ms = 10000;
};

// Status::reason() values of the service's errors.
namespace reason {
inline constexpr char kTokenMissing[] = "token-missing";  // kUnauthenticated: no bearer token
inline constexpr char kTokenInvalid[] = "token-invalid";  // kUnauthenticated: unknown or revoked
// kFailedPrecondition (409) on a turn or an end:
inline constexpr char kTurnConflict[] = "turn-conflict";  // this turn number holds other content
inline constexpr char kTurnOutOfOrder[] = "turn-out-of-order";         // not stored turns + 1
inline constexpr char kTurnAlreadyStored[] = "turn-already-stored";    // the store had it already
inline constexpr char kNotPendingQuestion[] = "not-pending-question";  // agent turn, other question
// A clinician's question the session cannot ask now (already asked, its
// category masked, goodbye, or before the greeting).
inline constexpr char kQuestionNotAskable[] = "question-not-askable";
inline constexpr char kSessionEnded[] = "session-ended";
inline constexpr char kScreeningFinished[] = "screening-finished";  // done; end the session
inline constexpr char kSessionStale[] = "session-stale";            // stored turns do not replay
}  // namespace reason

// Who is calling (from Authenticate).
struct Caller {
  std::int64_t token_id = 0;
  bool admin = false;  // admins see every session
};

// Admit(): whether a request may go ahead.
struct Admission {
  bool admitted = true;
  int retry_after_s = 0;  // when refused: whole seconds until a request is allowed
};

// PostTurn's answer. `replay`: the turn was already recorded with the same
// content (an idempotent retry) and nothing was written.
struct TurnResult {
  api::TurnResultBody body;
  bool replay = false;
};

class ScreeningService {
 public:
  // Loads every open session of the store and replays its turns through the
  // bundle. Sessions whose stored turns do not replay (another bundle's
  // choices) are kept, readable, but refuse new turns (reason kSessionStale).
  // Errors: the store's (reading the open sessions and their turns).
  static Result<std::unique_ptr<ScreeningService>> Create(const Bundle* bundle,
                                                          const QuestionCatalogue* catalogue,
                                                          Store* store,
                                                          const ServiceOptions& options);
  ~ScreeningService();
  ScreeningService(const ScreeningService&) = delete;
  ScreeningService& operator=(const ScreeningService&) = delete;

  // The caller of an Authorization header value: "Bearer <token>", the
  // scheme in any case, then one or more spaces or tabs (RFC 7235).
  // kUnauthenticated (reason kTokenMissing or kTokenInvalid: the latter
  // counts against `remote`, the peer's address, in AdmitAuthentication);
  // the store's errors (kUnavailable).
  Result<Caller> Authenticate(std::string_view authorization, std::string_view remote = "");
  // Whether `remote` may try to authenticate now (see
  // ServiceOptions::failed_auth_burst); takes nothing.
  Admission AdmitAuthentication(std::string_view remote);
  // Takes one request from the caller's token bucket.
  Admission Admit(const Caller& caller);
  // OK when the store accepts writes now: no write of a turn, session or end
  // has failed within ServiceOptions::write_failure_ready_ms without one
  // succeeding since, and one tiny probe write succeeds. kUnavailable
  // otherwise, with a message that names no file (readiness probes need no
  // token).
  Status Ready();

  const Bundle& bundle() const;
  api::QuestionListBody Questions() const;

  // A new open session. kInvalidArgument: participant_ref empty, over 200
  // characters (code points) or not UTF-8; bad mode; simulator missing, unknown or given for a
  // live session; max_turns outside 1..the bundle's. The store's errors.
  Result<api::SessionCreatedBody> CreateSession(const Caller& caller,
                                                const api::CreateSessionRequest& request);
  // CreateSession without waiting for the commit, as PostTurnAsync.
  using CreatedDone = std::function<void(Result<api::SessionCreatedBody>)>;
  void CreateSessionAsync(const Caller& caller, const api::CreateSessionRequest& request,
                          CreatedDone done);
  // Records one answer (see the header comment). The question is the pending
  // one (chosen_by "agent", the default) or any question the session may ask
  // now (chosen_by "clinician"); question_text, when given, is the text that
  // was asked (stored with the turn). Errors: kNotFound; kInvalidArgument:
  // turn < 1, response_text over 16,384 characters (code points), not
  // UTF-8, or empty in a live session; chosen_by not "agent"/"clinician";
  // question_text over 1,000 characters or not UTF-8; an unknown
  // question_id from a clinician; kFailedPrecondition with reason
  // kTurnConflict, kTurnOutOfOrder, kTurnAlreadyStored, kNotPendingQuestion,
  // kQuestionNotAskable, kSessionEnded, kScreeningFinished or kSessionStale;
  // the store's (kUnavailable: nothing changed, retry).
  Result<TurnResult> PostTurn(const Caller& caller, std::string_view session_id,
                              const api::TurnRequest& request);
  // PostTurn without holding the calling thread while the turn's commit
  // waits on the disk: `done` is called exactly once with what PostTurn
  // would return, before this returns when no write is needed (a replay, a
  // refusal, the store's synchronous default), otherwise on the store's
  // commit thread once the write is durable or has failed
  // (Store::AppendTurnAsync), so `done` should be short. The turns and the
  // end of one session still happen one at a time: a call on a session whose
  // previous turn is being written waits for that write first. The service
  // must outlive the calls in flight (its destructor waits for them).
  using TurnDone = std::function<void(Result<TurnResult>)>;
  void PostTurnAsync(const Caller& caller, std::string_view session_id,
                     const api::TurnRequest& request, TurnDone done);
  // Ends the session and stores its episode. kNotFound; kInvalidArgument:
  // reason empty, over 200 characters or not UTF-8; kFailedPrecondition (kSessionEnded);
  // the store's.
  Result<api::SessionEndedBody> EndSession(const Caller& caller, std::string_view session_id,
                                           const api::EndSessionRequest& request);
  // EndSession without waiting for the commit, as PostTurnAsync (the
  // session takes no turn while its end is written).
  using EndedDone = std::function<void(Result<api::SessionEndedBody>)>;
  void EndSessionAsync(const Caller& caller, std::string_view session_id,
                       const api::EndSessionRequest& request, EndedDone done);
  // The session with its transcript. kNotFound.
  Result<api::SessionDetailBody> GetSession(const Caller& caller, std::string_view session_id);
  // The pending question ({done} once ended). kNotFound; kFailedPrecondition
  // (kSessionStale).
  Result<api::NextQuestionBody> NextQuestion(const Caller& caller, std::string_view session_id);
  // The current prediction. kNotFound; kFailedPrecondition (kSessionStale).
  Result<api::PredictionBody> Prediction(const Caller& caller, std::string_view session_id);
  // One page of the caller's sessions (every session for admins), `limit`
  // (default page_default) after the cursor `after` ("" = from the start).
  // kInvalidArgument: limit outside 1..page_max, unknown cursor.
  Result<api::SessionListBody> ListSessions(const Caller& caller, std::optional<int> limit,
                                            std::string_view after);

  // Deletes every session of request.participant_ref (admins only), with
  // its turns and episode, from the store and from memory, and audits it
  // ("participant.delete": session ids and counts, never the reference).
  // Creating and finding sessions waits while it runs; a request already
  // working on one of those sessions then finds it gone (kNotFound from the
  // store, or kFailedPrecondition kSessionStale). kPermissionDenied: not an
  // admin; kInvalidArgument: reference empty, over 200 characters or not
  // UTF-8; the store's (nothing deleted).
  Result<api::ParticipantDeletedBody> DeleteParticipant(
      const Caller& caller, const api::ParticipantDeletionRequest& request);

  int resumed_sessions() const;  // sessions loaded by Create
  int open_sessions() const;     // sessions not yet ended

 private:
  struct Impl;
  explicit ScreeningService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace screener::service
