#include "server/service/screening_service.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <iterator>
#include <memory>
#include <optional>
#include <random>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common/corpus.h"
#include "common/hash.h"
#include "common/mutex.h"
#include "common/utf8.h"
#include "models/runtime/screening.h"

namespace screener::service {
namespace {

// Text limits in code points (schema/openapi.yaml's maxLength counts
// characters). Each is also a byte cap of 4 bytes a code point, the most
// UTF-8 takes, checked first: it bounds the work and never refuses a text
// within the limit.
constexpr std::size_t kMaxResponseChars = 16384;
constexpr std::size_t kMaxReasonChars = 200;
constexpr std::size_t kMaxParticipantRefChars = 200;
constexpr std::size_t kMaxQuestionTextChars = 1000;
constexpr std::size_t kMaxCachedTokens = 10000;
// Addresses tracked by the failed-authentication limit; over it, those
// whose bucket is full again are forgotten (and all, if none is).
constexpr std::size_t kMaxTrackedAddresses = 10000;

// OK when `s` is UTF-8 of 1 (0 when `may_be_empty`) to `max_chars` code
// points; kInvalidArgument naming `field` otherwise.
Status CheckText(std::string_view s, std::size_t max_chars, const char* field, bool may_be_empty) {
  if ((s.empty() && !may_be_empty) || s.size() > 4 * max_chars || !IsValidUtf8(s) ||
      CountCodePoints(s) > max_chars)
    return Status::InvalidArgument("field '" + std::string(field) + "' must be " +
                                   (may_be_empty ? "0" : "1") + "-" + std::to_string(max_chars) +
                                   " characters of UTF-8");
  return Status::Ok();
}

// Whether a store error says the store cannot write now (not a refusal of
// the content), which readiness remembers.
bool IsWriteFailure(const Status& s) {
  return s.code() == StatusCode::kUnavailable || s.code() == StatusCode::kIOError;
}

// The next question of a session that asks no more.
api::NextQuestionBody DoneBody() {
  api::NextQuestionBody b;
  b.done = true;
  return b;
}

// Whether a cached token has passed its expiry time (the store's FindToken
// refuses it then; the cache must not outlive that).
bool TokenExpired(const TokenRecord& t) {
  if (t.expires_ms == 0) return false;
  const auto now = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::system_clock::now().time_since_epoch());
  return now.count() >= t.expires_ms;
}

// The token of an Authorization header value: the scheme "Bearer" in any
// case (RFC 7235), then one or more spaces or tabs; "" when none.
std::string_view BearerToken(std::string_view authorization) {
  constexpr std::string_view kBearer = "bearer";
  if (authorization.size() <= kBearer.size()) return {};
  for (std::size_t i = 0; i < kBearer.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != kBearer[i]) return {};
  std::size_t i = kBearer.size();
  if (authorization[i] != ' ' && authorization[i] != '\t') return {};
  while (i < authorization.size() && (authorization[i] == ' ' || authorization[i] == '\t')) ++i;
  return authorization.substr(i);
}

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string NewSessionId() {
  static thread_local std::mt19937_64 gen(std::random_device{}());
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(gen()),
                static_cast<unsigned long long>(gen()));
  return buf;
}

Status Conflict(std::string message, const char* why) {
  return Status::FailedPrecondition(std::move(message)).WithReason(why);
}

// One session in memory. `owner` is fixed at creation; the rest is guarded.
struct LiveSession {
  explicit LiveSession(SessionRecord r) : owner(r.token_id), record(std::move(r)) {}
  const std::int64_t owner;
  Mutex mu;
  SessionRecord record GUARDED_BY(mu);
  // Absent when stale, and released once the session has ended (its last
  // prediction is kept in final_prediction): an ended session keeps only its
  // record and transcript in memory, not the engine's state and vectors.
  std::optional<ScreeningSession> engine GUARDED_BY(mu);
  std::optional<api::PredictionBody> final_prediction GUARDED_BY(mu);
  std::vector<TurnRecord> turns GUARDED_BY(mu);
  std::string stale GUARDED_BY(mu);  // why new turns are refused, "" when fine
  // A turn of this session is being written (PostTurnAsync); whatever would
  // change the session waits on `written` until it is not (AwaitWrite).
  bool writing GUARDED_BY(mu) = false;
  CondVar written;
};

// Waits, with s.mu held (released while waiting), until no turn of `s` is
// being written.
void AwaitWrite(LiveSession& s) REQUIRES(s.mu) {
  while (s.writing) s.written.Wait(&s.mu);
}

// A turn ready to be written: its record (scores included) and the state
// the session takes once the write is durable.
struct PreparedTurn {
  TurnRecord turn;
  TurnPreview preview;
};

// What a turn request comes to before any write: an answer now (a replay of
// a stored turn) or a turn to write.
struct TurnDecision {
  std::optional<TurnResult> replay;
  std::optional<PreparedTurn> write;
};

struct Bucket {
  double tokens = 0;
  std::chrono::steady_clock::time_point last;
};

struct CachedToken {
  TokenRecord token;
  std::chrono::steady_clock::time_point expires;
};

api::PredictionBody PredictionBodyOf(const ScreeningPrediction& p) {
  api::PredictionBody b;
  b.turns = p.turns;
  b.label = p.label;
  b.p_mci = p.p_mci;
  b.p_nl = p.p_nl;
  b.answers = p.answers;
  b.tau = p.tau;
  b.confident_streak = p.confident_streak;
  b.early_stop = p.early_stop;
  b.p_mci_low = p.p_mci_low;
  b.p_mci_high = p.p_mci_high;
  b.outlook_answers = p.outlook_answers;
  return b;
}

}  // namespace

struct ScreeningService::Impl {
  const Bundle* bundle = nullptr;
  const QuestionCatalogue* catalogue = nullptr;
  Store* store = nullptr;
  ServiceOptions options;
  int resumed = 0;

  mutable SharedMutex sessions_mu;
  std::unordered_map<std::string, std::shared_ptr<LiveSession>> sessions GUARDED_BY(sessions_mu);
  Mutex rate_mu;
  std::unordered_map<std::int64_t, Bucket> buckets GUARDED_BY(rate_mu);
  // Failed authentications by remote address (AdmitAuthentication).
  std::unordered_map<std::string, Bucket> failed_auth GUARDED_BY(rate_mu);
  // When the latest store write failed (IsWriteFailure), if no write has
  // succeeded since.
  Mutex write_mu;
  std::optional<std::chrono::steady_clock::time_point> write_failed GUARDED_BY(write_mu);
  // Valid tokens by the SHA-256 of their value.
  Mutex token_mu;
  std::unordered_map<std::string, CachedToken> token_cache GUARDED_BY(token_mu);
  // Writes queued in the store by the asynchronous calls (turns, session
  // creations and ends); the destructor waits for their answers.
  Mutex async_mu;
  int async_writes GUARDED_BY(async_mu) = 0;
  CondVar async_idle;

  void BeginAsyncWrite() {
    MutexLock lock(&async_mu);
    ++async_writes;
  }
  void EndAsyncWrite() {
    MutexLock lock(&async_mu);
    if (--async_writes == 0) async_idle.SignalAll();
  }

  // --- Rate limits and readiness ---------------------------------------------

  // Refills `b` (at `per_second`, up to `burst`) and takes `cost` from it
  // when it holds at least one; a cost of 0 only asks.
  static Admission Take(Bucket& b, std::chrono::steady_clock::time_point now, double burst,
                        double per_second, double cost) {
    const double dt = std::chrono::duration<double>(now - b.last).count();
    b.tokens = std::min(burst, b.tokens + dt * per_second);
    b.last = now;
    if (b.tokens >= 1.0) {
      b.tokens -= cost;
      return {};
    }
    return {false, static_cast<int>(std::ceil((1.0 - b.tokens) / per_second))};
  }

  void NoteFailedAuthentication(std::string_view remote) {
    MutexLock lock(&rate_mu);
    const auto now = std::chrono::steady_clock::now();
    if (failed_auth.size() >= kMaxTrackedAddresses) ForgetRefilledAddresses(now);
    auto [it, fresh] = failed_auth.try_emplace(std::string(remote));
    if (fresh) it->second = {options.failed_auth_burst, now};
    Bucket& b = it->second;
    Take(b, now, options.failed_auth_burst, options.failed_auth_per_second, 0.0);
    b.tokens = std::max(0.0, b.tokens - 1.0);
  }

  void ForgetRefilledAddresses(std::chrono::steady_clock::time_point now) REQUIRES(rate_mu) {
    for (auto it = failed_auth.begin(); it != failed_auth.end();) {
      const double dt = std::chrono::duration<double>(now - it->second.last).count();
      const bool full =
          it->second.tokens + dt * options.failed_auth_per_second >= options.failed_auth_burst;
      it = full ? failed_auth.erase(it) : std::next(it);
    }
    if (failed_auth.size() >= kMaxTrackedAddresses) failed_auth.clear();
  }

  // Remembers the outcome of a store write for Ready(); returns `s`.
  Status NoteWrite(Status s) {
    if (!s.ok() && !IsWriteFailure(s)) return s;
    MutexLock lock(&write_mu);
    if (s.ok()) {
      write_failed.reset();
    } else {
      write_failed = std::chrono::steady_clock::now();
    }
    return s;
  }

  // How long ago ("1.2 s") the latest write failed, when that is within
  // options.write_failure_ready_ms and no write has succeeded since.
  std::optional<std::string> RecentWriteFailure() {
    MutexLock lock(&write_mu);
    if (!write_failed) return std::nullopt;
    const double ago =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - *write_failed).count();
    if (ago * 1000 >= options.write_failure_ready_ms) return std::nullopt;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f s", ago);
    return std::string(buf);
  }

  // --- Wire bodies -----------------------------------------------------------

  api::QuestionBody QuestionBodyOf(std::size_t q) const {
    const Question& qq = catalogue->question(q);
    return {qq.id, qq.text, std::string(CategoryName(qq.category))};
  }

  api::NextQuestionBody NextBodyOf(const ScreeningSession& s) const {
    const screener::NextQuestion n = s.Next();
    api::NextQuestionBody b;
    b.done = n.done;
    if (n.done) return b;
    b.turn = n.turn;
    b.question = QuestionBodyOf(n.question);
    b.policy = n.policy;
    b.value_kind = n.value_kind;
    for (const auto& [q, v] : n.top) b.candidates.push_back({catalogue->question(q).id, v});
    for (Category c : n.masked_categories) b.masked_categories.emplace_back(CategoryName(c));
    return b;
  }

  // What an ended session keeps: its final prediction instead of its engine,
  // and its transcript without the answers' vectors (nothing reads them once
  // the episode is stored).
  static void Retire(LiveSession& s, const std::optional<api::PredictionBody>& last)
      REQUIRES(s.mu) {
    s.final_prediction = last;
    s.engine.reset();
    for (TurnRecord& t : s.turns) std::vector<float>().swap(t.response_vector);
  }

  static api::SessionSummaryBody SummaryOf(const LiveSession& s) REQUIRES(s.mu) {
    const SessionRecord& r = s.record;
    return {r.id,     r.participant_ref, r.mode,       r.simulator,   r.max_turns,
            r.status, r.bundle_id,       r.created_ms, s.turns.size()};
  }

  api::TurnResultBody CurrentOf(const LiveSession& s, std::int64_t turn) const REQUIRES(s.mu) {
    return {turn, PredictionBodyOf(s.engine->prediction()), NextBodyOf(*s.engine)};
  }

  // --- Sessions --------------------------------------------------------------

  Result<ScreeningSession> StartEngine(const SessionRecord& r) const {
    ScreeningOptions o;
    o.max_turns = r.max_turns;
    if (r.mode == "simulated") {
      o.simulator = bundle->FindParticipant(r.simulator);
      if (o.simulator < 0)
        return Status::InvalidArgument("simulator '" + r.simulator +
                                       "' is not a participant of bundle " + bundle->bundle_id);
    }
    return ScreeningSession::Start(*bundle, *catalogue, o);
  }

  // Rebuilds `s` from its stored turns; on failure the session is stale.
  void Resume(LiveSession& s) REQUIRES(s.mu) {
    auto engine = StartEngine(s.record);
    if (!engine.ok()) {
      s.stale = engine.status().message();
      return;
    }
    s.engine.emplace(std::move(engine).value());
    for (const TurnRecord& t : s.turns) {
      const auto q = catalogue->IndexOf(t.question_id);
      Status st = q ? s.engine->Apply(*q, t.response_vector)
                    : Status::InvalidArgument("unknown question " + t.question_id);
      if (!st.ok()) {
        s.stale = "stored turn " + std::to_string(t.turn) + " does not replay through bundle " +
                  bundle->bundle_id + " (created with " + s.record.bundle_id + "): " + st.message();
        s.engine.reset();
        return;
      }
    }
  }

  Status LoadOpenSessions() {
    SCREENER_ASSIGN_OR_RETURN(std::vector<SessionRecord> open, store->OpenSessions());
    for (SessionRecord& r : open) {
      auto s = std::make_shared<LiveSession>(std::move(r));
      MutexLock lock(&s->mu);
      SCREENER_ASSIGN_OR_RETURN(s->turns, store->GetTurns(s->record.id));
      Resume(*s);
      ++resumed;
      WriterMutexLock sessions_lock(&sessions_mu);
      sessions[s->record.id] = s;
    }
    return Status::Ok();
  }

  // The session, or kNotFound when absent or not visible to `caller`.
  Result<std::shared_ptr<LiveSession>> Find(std::string_view id, const Caller& caller) const {
    {
      ReaderMutexLock lock(&sessions_mu);
      auto it = sessions.find(std::string(id));
      if (it != sessions.end()) {
        if (!caller.admin && it->second->owner != caller.token_id) return NotFoundStatus(id);
        return it->second;
      }
    }
    return LoadEnded(id, caller);
  }

  static Status NotFoundStatus(std::string_view id) {
    return Status::NotFound("no session " + PrintableExcerpt(id, 64));
  }

  // An ended session is not held in memory: it is read from the store
  // (record, transcript, the episode's prediction) when asked for. Ended
  // sessions do not change, so each caller may get its own copy.
  Result<std::shared_ptr<LiveSession>> LoadEnded(std::string_view id, const Caller& caller) const {
    SCREENER_ASSIGN_OR_RETURN(std::optional<SessionRecord> r, store->GetSession(id));
    if (!r || r->status != "ended" || (!caller.admin && r->token_id != caller.token_id))
      return NotFoundStatus(id);
    auto s = std::make_shared<LiveSession>(std::move(*r));
    MutexLock lock(&s->mu);
    SCREENER_ASSIGN_OR_RETURN(s->turns, store->GetTurns(id));
    SCREENER_ASSIGN_OR_RETURN(std::optional<EpisodeRecord> episode, store->GetEpisode(id));
    if (episode) {
      SCREENER_ASSIGN_OR_RETURN(s->final_prediction,
                                api::ParseEpisodePrediction(episode->episode_json));
    }
    if (!s->final_prediction) s->stale = "session " + s->record.id + " ended without a prediction";
    Retire(*s, s->final_prediction);
    return s;
  }

  static Status CheckTurnRequest(const api::TurnRequest& in) {
    return CheckText(in.response_text, kMaxResponseChars, "response_text", true);
  }

  // Who chose the question and the text asked (the values; the parser
  // checked the types).
  static Status CheckChoice(const api::TurnRequest& in) {
    if (!in.chosen_by.empty() && in.chosen_by != "agent" && in.chosen_by != "clinician")
      return Status::InvalidArgument("field 'chosen_by' must be \"agent\" or \"clinician\"");
    return CheckText(in.question_text, kMaxQuestionTextChars, "question_text", true);
  }

  // Whether `s` takes a new turn at all.
  static Status CheckAcceptsTurns(const LiveSession& s) REQUIRES(s.mu) {
    if (!s.stale.empty()) return Conflict(s.stale, reason::kSessionStale);
    if (s.record.status != "open")
      return Conflict("session " + s.record.id + " has ended", reason::kSessionEnded);
    if (s.engine->done())
      return Conflict("the screening is finished; end the session", reason::kScreeningFinished);
    return Status::Ok();
  }

  Result<TurnDecision> PostTurnLocked(LiveSession& s, TurnRecord turn) REQUIRES(s.mu);
  Result<PreparedTurn> PrepareTurn(LiveSession& s, TurnRecord turn) REQUIRES(s.mu);
  Result<TurnResult> FinishTurn(LiveSession& s, PreparedTurn prepared,
                                const Result<AppendOutcome>& appended) REQUIRES(s.mu);
  Result<TurnDecision> StartTurn(const Caller& caller, std::string_view session_id,
                                 const api::TurnRequest& request,
                                 std::shared_ptr<LiveSession>* session);
  Result<std::size_t> QuestionOf(const LiveSession& s, const TurnRecord& turn) const REQUIRES(s.mu);
  Result<SessionRecord> NewRecord(const Caller& caller, const api::CreateSessionRequest& in) const;
  Result<api::SessionCreatedBody> FinishCreate(const std::shared_ptr<LiveSession>& s,
                                               const Status& written);
  Result<api::SessionEndedBody> FinishEnd(const std::shared_ptr<LiveSession>& s,
                                          const std::string& why, const Status& written);
  api::EpisodeBody EpisodeOf(const LiveSession& s, const std::string& why) const REQUIRES(s.mu);
};

// --- Turns -------------------------------------------------------------------

// The numbering decision first (ClassifyAppend on the in-memory turns, the
// rule the store applies too), then whether the session takes turns at all.
Result<TurnDecision> ScreeningService::Impl::PostTurnLocked(LiveSession& s, TurnRecord turn) {
  if (turn.turn < 1) return Status::InvalidArgument("field 'turn' must be >= 1");
  const int stored = static_cast<int>(s.turns.size());
  const TurnRecord* at = turn.turn <= stored ? &s.turns[turn.turn - 1] : nullptr;
  const AppendOutcome::Kind kind = ClassifyAppend(stored, at, turn);
  if (kind == AppendOutcome::kDuplicate) {
    TurnDecision replay;
    if (!s.engine && s.final_prediction) {  // ended: answered with what it said last
      replay.replay = TurnResult{{turn.turn, *s.final_prediction, DoneBody()}, /*replay=*/true};
      return replay;
    }
    if (!s.engine) return Conflict(s.stale, reason::kSessionStale);
    replay.replay = TurnResult{CurrentOf(s, turn.turn), /*replay=*/true};
    return replay;
  }
  if (kind == AppendOutcome::kConflict)
    return Conflict(
        "turn " + std::to_string(turn.turn) + " was already recorded with other content",
        reason::kTurnConflict);
  SCREENER_RETURN_IF_ERROR(CheckAcceptsTurns(s));
  if (kind == AppendOutcome::kOutOfOrder)
    return Conflict("turn " + std::to_string(turn.turn) + " is out of order; the next is " +
                        std::to_string(stored + 1),
                    reason::kTurnOutOfOrder);
  TurnDecision write;
  SCREENER_ASSIGN_OR_RETURN(write.write, PrepareTurn(s, std::move(turn)));
  return write;
}

// The catalogue index of the turn's question: the pending one when the agent
// chose it; any question the session may ask now when the clinician did.
Result<std::size_t> ScreeningService::Impl::QuestionOf(const LiveSession& s,
                                                       const TurnRecord& turn) const {
  const std::size_t pending = s.engine->Next().question;
  if (turn.chosen_by == "agent") {
    if (catalogue->question(pending).id == turn.question_id) return pending;
    return Conflict("question_id '" + turn.question_id + "' is not the pending question '" +
                        catalogue->question(pending).id +
                        "' (a clinician's choice says \"chosen_by\": \"clinician\")",
                    reason::kNotPendingQuestion);
  }
  const std::optional<std::size_t> q = catalogue->IndexOf(turn.question_id);
  if (!q) return Status::InvalidArgument("unknown question_id '" + turn.question_id + "'");
  const Status askable = s.engine->CheckAskable(*q);
  if (!askable.ok()) return Conflict(askable.message(), reason::kQuestionNotAskable);
  return *q;
}

// Scores the answer and previews the state after it; nothing is written.
Result<PreparedTurn> ScreeningService::Impl::PrepareTurn(LiveSession& s, TurnRecord turn) {
  SCREENER_ASSIGN_OR_RETURN(const std::size_t question, QuestionOf(s, turn));
  if (!s.engine->simulated() && turn.response_text.empty())
    return Status::InvalidArgument("a live turn needs a non-empty 'response_text'");
  SCREENER_ASSIGN_OR_RETURN(turn.response_vector,
                            s.engine->ResponseVector(question, turn.response_text));
  SCREENER_ASSIGN_OR_RETURN(TurnPreview preview, s.engine->Preview(question, turn.response_vector));
  turn.p_mci = preview.prediction().p_mci;
  turn.p_nl = preview.prediction().p_nl;
  turn.tau = preview.prediction().tau;
  turn.bundle_id = bundle->bundle_id;
  turn.created_ms = NowMs();
  return PreparedTurn{std::move(turn), std::move(preview)};
}

// Commits the preview once the write is durable: a failed write, or one the
// store refused, changes nothing.
Result<TurnResult> ScreeningService::Impl::FinishTurn(LiveSession& s, PreparedTurn prepared,
                                                      const Result<AppendOutcome>& appended) {
  SCREENER_RETURN_IF_ERROR(NoteWrite(appended.status()));
  const AppendOutcome& outcome = *appended;
  const std::string n = std::to_string(prepared.turn.turn);
  switch (outcome.kind) {
    case AppendOutcome::kInserted:
      break;
    case AppendOutcome::kDuplicate:
      return Conflict("turn " + n + " is already in the store", reason::kTurnAlreadyStored);
    case AppendOutcome::kConflict:
      return Conflict("turn " + n + " is stored with other content", reason::kTurnConflict);
    case AppendOutcome::kOutOfOrder:
      return Conflict("turn " + n + " is out of order in the store; the next is " +
                          std::to_string(outcome.next_turn),
                      reason::kTurnOutOfOrder);
  }
  // The session was deleted while the turn was written (DeleteParticipant
  // waits for the write, so this is only a guard).
  if (!s.engine) return Conflict(s.stale, reason::kSessionStale);
  // Cannot fail: nothing changed the session since the preview (s.writing).
  SCREENER_RETURN_IF_ERROR(s.engine->Commit(std::move(prepared.preview)));
  s.turns.push_back(std::move(prepared.turn));
  return TurnResult{CurrentOf(s, s.turns.back().turn), /*replay=*/false};
}

// The request's checks and the turn's decision, under the session's mutex
// once no other turn of it is being written; a turn to write marks the
// session as writing.
Result<TurnDecision> ScreeningService::Impl::StartTurn(const Caller& caller,
                                                       std::string_view session_id,
                                                       const api::TurnRequest& request,
                                                       std::shared_ptr<LiveSession>* session) {
  SCREENER_ASSIGN_OR_RETURN(*session, Find(session_id, caller));
  SCREENER_RETURN_IF_ERROR(CheckTurnRequest(request));
  SCREENER_RETURN_IF_ERROR(CheckChoice(request));
  TurnRecord turn;
  turn.session_id = std::string(session_id);
  // Out of int's range is out of order (or < 1) either way.
  turn.turn = static_cast<int>(std::clamp<std::int64_t>(request.turn, -1, 1 << 30));
  turn.question_id = request.question_id;
  turn.response_text = request.response_text;
  turn.chosen_by = request.chosen_by.empty() ? "agent" : request.chosen_by;
  turn.question_text = request.question_text;
  LiveSession& s = **session;
  MutexLock lock(&s.mu);
  AwaitWrite(s);
  SCREENER_ASSIGN_OR_RETURN(TurnDecision decision, PostTurnLocked(s, std::move(turn)));
  if (decision.replay) decision.replay->body.turn = request.turn;
  if (decision.write) s.writing = true;
  return decision;
}

// --- Session creation and end --------------------------------------------------

Result<SessionRecord> ScreeningService::Impl::NewRecord(const Caller& caller,
                                                        const api::CreateSessionRequest& in) const {
  SessionRecord r;
  r.participant_ref = in.participant_ref;
  SCREENER_RETURN_IF_ERROR(
      CheckText(r.participant_ref, kMaxParticipantRefChars, "participant_ref", false));
  r.mode = in.mode.value_or("live");
  if (r.mode != "live" && r.mode != "simulated")
    return Status::InvalidArgument("field 'mode' must be \"live\" or \"simulated\"");
  if (r.mode == "simulated" && !in.simulator)
    return Status::InvalidArgument("a simulated session needs field 'simulator'");
  if (r.mode == "live" && in.simulator)
    return Status::InvalidArgument("field 'simulator' is only for simulated sessions");
  r.simulator = in.simulator.value_or("");
  const int most = bundle->environment.max_turns;
  const std::int64_t max_turns = in.max_turns.value_or(most);
  if (max_turns < 1 || max_turns > most)
    return Status::InvalidArgument("field 'max_turns' must be in 1.." + std::to_string(most));
  r.max_turns = static_cast<int>(max_turns);
  r.id = NewSessionId();
  r.token_id = caller.token_id;
  r.bundle_id = bundle->bundle_id;
  r.status = "open";
  r.created_ms = r.updated_ms = NowMs();
  return r;
}

api::EpisodeBody ScreeningService::Impl::EpisodeOf(const LiveSession& s,
                                                   const std::string& why) const {
  api::EpisodeBody e;
  e.session_id = s.record.id;
  e.bundle_id = s.record.bundle_id;
  e.mode = s.record.mode;
  for (const TurnRecord& t : s.turns)
    e.turns.push_back({t.turn, t.question_id, t.p_mci, t.tau, t.chosen_by});
  if (s.engine) e.prediction = PredictionBodyOf(s.engine->prediction());
  e.reason = why;
  return e;
}

// --- The service ---------------------------------------------------------------

ScreeningService::ScreeningService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ScreeningService::~ScreeningService() {
  MutexLock lock(&impl_->async_mu);
  while (impl_->async_writes > 0) impl_->async_idle.Wait(&impl_->async_mu);
}

Result<std::unique_ptr<ScreeningService>> ScreeningService::Create(
    const Bundle* bundle, const QuestionCatalogue* catalogue, Store* store,
    const ServiceOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->bundle = bundle;
  impl->catalogue = catalogue;
  impl->store = store;
  impl->options = options;
  SCREENER_RETURN_IF_ERROR(impl->LoadOpenSessions());
  return std::unique_ptr<ScreeningService>(new ScreeningService(std::move(impl)));
}

Result<Caller> ScreeningService::Authenticate(std::string_view authorization,
                                              std::string_view remote) {
  const std::string_view plaintext = BearerToken(authorization);
  if (plaintext.empty())
    return Status::Unauthenticated("missing bearer token (Authorization: Bearer ...)")
        .WithReason(reason::kTokenMissing);
  const std::string key = Sha256Hex(plaintext);
  const auto now = std::chrono::steady_clock::now();
  auto caller_of = [](const TokenRecord& t) { return Caller{t.id, t.role == "admin"}; };
  {
    MutexLock lock(&impl_->token_mu);
    auto it = impl_->token_cache.find(key);
    if (it != impl_->token_cache.end() && now < it->second.expires &&
        !TokenExpired(it->second.token))
      return caller_of(it->second.token);
  }
  SCREENER_ASSIGN_OR_RETURN(std::optional<TokenRecord> rec, impl_->store->FindToken(plaintext));
  if (!rec) {
    impl_->NoteFailedAuthentication(remote);
    return Status::Unauthenticated("unknown, revoked or expired token")
        .WithReason(reason::kTokenInvalid);
  }
  MutexLock lock(&impl_->token_mu);
  if (impl_->token_cache.size() > kMaxCachedTokens) impl_->token_cache.clear();
  impl_->token_cache[key] = {*rec, now + std::chrono::milliseconds(impl_->options.token_cache_ms)};
  return caller_of(*rec);
}

Admission ScreeningService::AdmitAuthentication(std::string_view remote) {
  const ServiceOptions& o = impl_->options;
  MutexLock lock(&impl_->rate_mu);
  auto it = impl_->failed_auth.find(std::string(remote));
  if (it == impl_->failed_auth.end()) return {};
  return Impl::Take(it->second, std::chrono::steady_clock::now(), o.failed_auth_burst,
                    o.failed_auth_per_second, /*cost=*/0.0);
}

Admission ScreeningService::Admit(const Caller& caller) {
  const ServiceOptions& o = impl_->options;
  MutexLock lock(&impl_->rate_mu);
  const auto now = std::chrono::steady_clock::now();
  auto [it, fresh] = impl_->buckets.try_emplace(caller.token_id);
  if (fresh) it->second = {o.rate_burst, now};
  return Impl::Take(it->second, now, o.rate_burst, o.rate_per_second, /*cost=*/1.0);
}

Status ScreeningService::Ready() {
  if (std::optional<std::string> failed = impl_->RecentWriteFailure())
    return Status::Unavailable("the session store failed a write " + *failed +
                               " ago and none has succeeded since");
  // The store's message names the database file: not for unauthenticated callers.
  if (!impl_->store->ProbeWritable().ok())
    return Status::Unavailable("the session store is not writable");
  return Status::Ok();
}

const Bundle& ScreeningService::bundle() const { return *impl_->bundle; }

api::QuestionListBody ScreeningService::Questions() const {
  api::QuestionListBody out;
  for (std::size_t q = 0; q < impl_->catalogue->size(); ++q)
    out.questions.push_back(impl_->QuestionBodyOf(q));
  return out;
}

Result<api::SessionCreatedBody> ScreeningService::CreateSession(
    const Caller& caller, const api::CreateSessionRequest& request) {
  std::promise<Result<api::SessionCreatedBody>> answered;
  CreateSessionAsync(caller, request, [&answered](Result<api::SessionCreatedBody> r) {
    answered.set_value(std::move(r));
  });
  return answered.get_future().get();
}

void ScreeningService::CreateSessionAsync(const Caller& caller,
                                          const api::CreateSessionRequest& request,
                                          CreatedDone done) {
  Result<SessionRecord> r = impl_->NewRecord(caller, request);
  if (!r.ok()) return done(r.status());
  Result<ScreeningSession> engine = impl_->StartEngine(*r);
  if (!engine.ok()) return done(engine.status());
  auto s = std::make_shared<LiveSession>(*r);
  {
    MutexLock lock(&s->mu);
    s->engine.emplace(std::move(engine).value());
  }
  SessionAudit audit{caller.token_id, "session.create", r->mode};
  impl_->BeginAsyncWrite();
  impl_->store->CreateSessionAsync(
      std::move(r).value(), std::move(audit),
      [impl = impl_.get(), s, done = std::move(done)](const Status& written) {
        done(impl->FinishCreate(s, written));
        impl->EndAsyncWrite();
      });
}

// Once the new session is durable: it joins the sessions in memory.
Result<api::SessionCreatedBody> ScreeningService::Impl::FinishCreate(
    const std::shared_ptr<LiveSession>& s, const Status& written) {
  SCREENER_RETURN_IF_ERROR(NoteWrite(written));
  std::string id;
  api::SessionCreatedBody out;
  {
    MutexLock lock(&s->mu);
    out = {SummaryOf(*s), NextBodyOf(*s->engine)};
    id = s->record.id;
  }
  WriterMutexLock sessions_lock(&sessions_mu);
  sessions[id] = s;
  return out;
}

Result<TurnResult> ScreeningService::PostTurn(const Caller& caller, std::string_view session_id,
                                              const api::TurnRequest& request) {
  std::promise<Result<TurnResult>> answered;
  PostTurnAsync(caller, session_id, request,
                [&answered](Result<TurnResult> r) { answered.set_value(std::move(r)); });
  return answered.get_future().get();
}

void ScreeningService::PostTurnAsync(const Caller& caller, std::string_view session_id,
                                     const api::TurnRequest& request, TurnDone done) {
  std::shared_ptr<LiveSession> s;
  Result<TurnDecision> decision = impl_->StartTurn(caller, session_id, request, &s);
  if (!decision.ok()) return done(decision.status());
  if (decision->replay) return done(std::move(*decision->replay));
  impl_->BeginAsyncWrite();
  TurnRecord record = decision->write->turn;
  auto prepared = std::make_shared<PreparedTurn>(std::move(*decision->write));
  impl_->store->AppendTurnAsync(
      std::move(record), [impl = impl_.get(), s, prepared, wire_turn = request.turn,
                          done = std::move(done)](const Result<AppendOutcome>& appended) {
        Result<TurnResult> out = Status::Internal("PostTurn: not finished");
        {
          MutexLock lock(&s->mu);
          out = impl->FinishTurn(*s, std::move(*prepared), appended);
          s->writing = false;
          s->written.SignalAll();
        }
        if (out.ok()) out->body.turn = wire_turn;
        done(std::move(out));
        impl->EndAsyncWrite();
      });
}

Result<api::SessionEndedBody> ScreeningService::EndSession(const Caller& caller,
                                                           std::string_view session_id,
                                                           const api::EndSessionRequest& request) {
  std::promise<Result<api::SessionEndedBody>> answered;
  EndSessionAsync(caller, session_id, request, [&answered](Result<api::SessionEndedBody> r) {
    answered.set_value(std::move(r));
  });
  return answered.get_future().get();
}

void ScreeningService::EndSessionAsync(const Caller& caller, std::string_view session_id,
                                       const api::EndSessionRequest& request, EndedDone done) {
  Result<std::shared_ptr<LiveSession>> found = impl_->Find(session_id, caller);
  if (!found.ok()) return done(found.status());
  std::shared_ptr<LiveSession> s = *found;
  std::string why = request.reason.value_or("ended");
  if (Status bad = CheckText(why, kMaxReasonChars, "reason", false); !bad.ok()) return done(bad);
  std::string episode;
  {
    MutexLock lock(&s->mu);
    AwaitWrite(*s);
    if (s->record.status != "open")
      return done(
          Conflict("session " + s->record.id + " has already ended", reason::kSessionEnded));
    episode = api::ToJson(impl_->EpisodeOf(*s, why));
    s->writing = true;  // nothing changes the session until the end is written
  }
  impl_->BeginAsyncWrite();
  impl_->store->EndSessionAsync(
      std::string(session_id), why, std::move(episode), impl_->bundle->bundle_id,
      SessionAudit{caller.token_id, "session.end", why},
      [impl = impl_.get(), s, why, done = std::move(done)](const Status& written) {
        done(impl->FinishEnd(s, why, written));
        impl->EndAsyncWrite();
      });
}

// Once the end is durable: the session is retired and leaves memory; a
// failed write leaves it open as it was.
Result<api::SessionEndedBody> ScreeningService::Impl::FinishEnd(
    const std::shared_ptr<LiveSession>& s, const std::string& why, const Status& written) {
  const Status noted = NoteWrite(written);
  api::SessionEndedBody out;
  std::string id;
  {
    MutexLock lock(&s->mu);
    s->writing = false;
    s->written.SignalAll();
    if (!noted.ok()) return noted;
    s->record.status = "ended";
    s->record.end_reason = why;
    out.summary = SummaryOf(*s);
    if (s->engine) out.prediction = PredictionBodyOf(s->engine->prediction());
    Retire(*s, out.prediction);
    id = s->record.id;
  }
  // From now on it is read from the store (LoadEnded); a request that still
  // holds this copy sees the same ended session. (Not under s->mu:
  // DeleteParticipant takes sessions_mu before a session's mutex.)
  WriterMutexLock sessions_lock(&sessions_mu);
  auto it = sessions.find(id);
  if (it != sessions.end() && it->second == s) sessions.erase(it);
  return out;
}

Result<api::SessionDetailBody> ScreeningService::GetSession(const Caller& caller,
                                                            std::string_view session_id) {
  SCREENER_ASSIGN_OR_RETURN(std::shared_ptr<LiveSession> s, impl_->Find(session_id, caller));
  MutexLock lock(&s->mu);
  api::SessionDetailBody out;
  out.summary = Impl::SummaryOf(*s);
  for (const TurnRecord& t : s->turns) {
    const auto q = impl_->catalogue->IndexOf(t.question_id);
    const std::string asked = !t.question_text.empty() ? t.question_text
                              : q                      ? impl_->catalogue->question(*q).text
                                                       : "";
    out.transcript.push_back(
        {t.turn, t.question_id, asked, t.response_text, t.p_mci, t.tau, t.chosen_by});
  }
  if (s->engine) {
    out.prediction = PredictionBodyOf(s->engine->prediction());
    out.next_question = impl_->NextBodyOf(*s->engine);
  } else if (s->record.status != "open" && s->final_prediction) {
    out.prediction = s->final_prediction;
    out.next_question = DoneBody();
  }
  out.stale = s->stale;
  return out;
}

Result<api::NextQuestionBody> ScreeningService::NextQuestion(const Caller& caller,
                                                             std::string_view session_id) {
  SCREENER_ASSIGN_OR_RETURN(std::shared_ptr<LiveSession> s, impl_->Find(session_id, caller));
  MutexLock lock(&s->mu);
  if (!s->stale.empty()) return Conflict(s->stale, reason::kSessionStale);
  if (s->record.status != "open") return DoneBody();
  return impl_->NextBodyOf(*s->engine);
}

Result<api::PredictionBody> ScreeningService::Prediction(const Caller& caller,
                                                         std::string_view session_id) {
  SCREENER_ASSIGN_OR_RETURN(std::shared_ptr<LiveSession> s, impl_->Find(session_id, caller));
  MutexLock lock(&s->mu);
  if (!s->engine && s->final_prediction) return *s->final_prediction;  // ended
  if (!s->engine) return Conflict(s->stale, reason::kSessionStale);
  return PredictionBodyOf(s->engine->prediction());
}

Result<api::SessionListBody> ScreeningService::ListSessions(const Caller& caller,
                                                            std::optional<int> limit,
                                                            std::string_view after) {
  const int page_max = impl_->options.page_max;
  const int n = limit.value_or(impl_->options.page_default);
  if (n < 1 || n > page_max)
    return Status::InvalidArgument("query 'limit' must be in 1.." + std::to_string(page_max));
  SCREENER_ASSIGN_OR_RETURN(
      SessionPage page,
      impl_->store->ListSessions(
          caller.admin ? std::nullopt : std::optional<std::int64_t>(caller.token_id), n, after));
  api::SessionListBody out;
  for (const SessionRecord& r : page.items)
    out.sessions.push_back(
        {r.id, r.participant_ref, r.mode, r.status, r.max_turns, r.bundle_id, r.created_ms});
  out.next = page.next_cursor;
  return out;
}

Result<api::ParticipantDeletedBody> ScreeningService::DeleteParticipant(
    const Caller& caller, const api::ParticipantDeletionRequest& request) {
  if (!caller.admin) return Status::PermissionDenied("deleting a participant needs an admin token");
  const std::string& ref = request.participant_ref;
  SCREENER_RETURN_IF_ERROR(CheckText(ref, kMaxParticipantRefChars, "participant_ref", false));
  // The sessions leave the map under sessions_mu; their in-memory state is
  // cleared after it is released, once any write of theirs in flight is
  // answered (its answer may take sessions_mu: Store::AppendTurnAsync).
  std::vector<std::shared_ptr<LiveSession>> gone;
  Result<ParticipantDeletion> deleted = Status::Internal("DeleteParticipant: not run");
  {
    WriterMutexLock sessions_lock(&impl_->sessions_mu);
    deleted = impl_->store->DeleteParticipant(
        ref, SessionAudit{caller.token_id, "participant.delete", ""});
    SCREENER_RETURN_IF_ERROR(impl_->NoteWrite(deleted.status()));
    for (const std::string& id : deleted->session_ids) {
      auto it = impl_->sessions.find(id);
      if (it == impl_->sessions.end()) continue;
      gone.push_back(it->second);
      impl_->sessions.erase(it);
    }
  }
  for (const std::shared_ptr<LiveSession>& s : gone) {
    MutexLock lock(&s->mu);
    AwaitWrite(*s);
    s->engine.reset();
    s->turns.clear();
    s->stale = "session " + s->record.id + " was deleted";
  }
  const ParticipantDeletion& d = *deleted;
  return api::ParticipantDeletedBody{static_cast<std::int64_t>(d.session_ids.size()), d.turns,
                                     d.episodes};
}

int ScreeningService::resumed_sessions() const { return impl_->resumed; }

int ScreeningService::open_sessions() const {
  std::vector<std::shared_ptr<LiveSession>> all;
  {
    ReaderMutexLock lock(&impl_->sessions_mu);
    for (const auto& [id, s] : impl_->sessions) all.push_back(s);
  }
  int n = 0;
  for (const auto& s : all) {
    MutexLock lock(&s->mu);
    n += s->record.status == "open" ? 1 : 0;
  }
  return n;
}

}  // namespace screener::service
