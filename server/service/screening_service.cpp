#include "server/service/screening_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common/corpus.h"
#include "common/hash.h"
#include "common/mutex.h"
#include "models/runtime/screening.h"

namespace screener::service {
namespace {

constexpr std::size_t kMaxResponseBytes = std::size_t{16} * 1024;
constexpr std::size_t kMaxReasonBytes = 200;
constexpr std::size_t kMaxQuestionTextBytes = 1000;
constexpr std::size_t kMaxParticipantRefBytes = 200;
constexpr std::size_t kMaxCachedTokens = 10000;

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
  std::optional<ScreeningSession> engine GUARDED_BY(mu);  // absent when stale
  std::vector<TurnRecord> turns GUARDED_BY(mu);
  std::string stale GUARDED_BY(mu);  // why new turns are refused, "" when fine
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
  // Valid tokens by the SHA-256 of their value.
  Mutex token_mu;
  std::unordered_map<std::string, CachedToken> token_cache GUARDED_BY(token_mu);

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
    ReaderMutexLock lock(&sessions_mu);
    auto it = sessions.find(std::string(id));
    if (it == sessions.end() || (!caller.admin && it->second->owner != caller.token_id))
      return Status::NotFound("no session " + std::string(id));
    return it->second;
  }

  static Status CheckTurnRequest(const api::TurnRequest& in) {
    if (in.response_text.size() > kMaxResponseBytes)
      return Status::InvalidArgument("response_text is over 16 KiB");
    if (!IsValidUtf8(in.response_text))
      return Status::InvalidArgument("response_text is not valid UTF-8");
    return Status::Ok();
  }

  // Who chose the question and the text asked (the values; the parser
  // checked the types).
  static Status CheckChoice(const api::TurnRequest& in) {
    if (!in.chosen_by.empty() && in.chosen_by != "agent" && in.chosen_by != "clinician")
      return Status::InvalidArgument("field 'chosen_by' must be \"agent\" or \"clinician\"");
    if (in.question_text.size() > kMaxQuestionTextBytes || !IsValidUtf8(in.question_text))
      return Status::InvalidArgument("field 'question_text' must be at most 1000 bytes of UTF-8");
    return Status::Ok();
  }

  // Whether `s` takes a new turn at all.
  static Status CheckAcceptsTurns(const LiveSession& s) REQUIRES(s.mu) {
    if (!s.engine) return Conflict(s.stale, reason::kSessionStale);
    if (s.record.status != "open")
      return Conflict("session " + s.record.id + " has ended", reason::kSessionEnded);
    if (s.engine->done())
      return Conflict("the screening is finished; end the session", reason::kScreeningFinished);
    return Status::Ok();
  }

  Result<TurnResult> PostTurnLocked(LiveSession& s, TurnRecord turn) REQUIRES(s.mu);
  Result<TurnResult> ScoreAndStore(LiveSession& s, TurnRecord turn) REQUIRES(s.mu);
  Result<std::size_t> QuestionOf(const LiveSession& s, const TurnRecord& turn) const REQUIRES(s.mu);
  Result<SessionRecord> NewRecord(const Caller& caller, const api::CreateSessionRequest& in) const;
  api::EpisodeBody EpisodeOf(const LiveSession& s, const std::string& why) const REQUIRES(s.mu);
};

// --- Turns -------------------------------------------------------------------

// The numbering decision first (ClassifyAppend on the in-memory turns, the
// rule the store applies too), then whether the session takes turns at all.
Result<TurnResult> ScreeningService::Impl::PostTurnLocked(LiveSession& s, TurnRecord turn) {
  if (turn.turn < 1) return Status::InvalidArgument("field 'turn' must be >= 1");
  const int stored = static_cast<int>(s.turns.size());
  const TurnRecord* at = turn.turn <= stored ? &s.turns[turn.turn - 1] : nullptr;
  const AppendOutcome::Kind kind = ClassifyAppend(stored, at, turn);
  if (kind == AppendOutcome::kDuplicate) {
    if (!s.engine) return Conflict(s.stale, reason::kSessionStale);
    return TurnResult{CurrentOf(s, turn.turn), /*replay=*/true};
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
  return ScoreAndStore(s, std::move(turn));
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

// Previews the state after the answer, writes the turn, and commits the
// preview only once the write is durable: a failed write changes nothing.
Result<TurnResult> ScreeningService::Impl::ScoreAndStore(LiveSession& s, TurnRecord turn) {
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
  SCREENER_ASSIGN_OR_RETURN(AppendOutcome outcome, store->AppendTurn(turn));
  const std::string n = std::to_string(turn.turn);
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
  // Cannot fail: the session's mutex has been held since the preview.
  SCREENER_RETURN_IF_ERROR(s.engine->Commit(std::move(preview)));
  s.turns.push_back(std::move(turn));
  return TurnResult{CurrentOf(s, s.turns.back().turn), /*replay=*/false};
}

// --- Session creation and end --------------------------------------------------

Result<SessionRecord> ScreeningService::Impl::NewRecord(const Caller& caller,
                                                        const api::CreateSessionRequest& in) const {
  SessionRecord r;
  r.participant_ref = in.participant_ref;
  if (r.participant_ref.empty() || r.participant_ref.size() > kMaxParticipantRefBytes ||
      !IsValidUtf8(r.participant_ref))
    return Status::InvalidArgument("field 'participant_ref' must be 1-200 bytes of UTF-8");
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
ScreeningService::~ScreeningService() = default;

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

Result<Caller> ScreeningService::Authenticate(std::string_view authorization) {
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.substr(0, kBearer.size()) != kBearer || authorization.size() <= kBearer.size())
    return Status::Unauthenticated("missing bearer token (Authorization: Bearer ...)")
        .WithReason(reason::kTokenMissing);
  const std::string_view plaintext = authorization.substr(kBearer.size());
  const std::string key = Sha256Hex(plaintext);
  const auto now = std::chrono::steady_clock::now();
  auto caller_of = [](const TokenRecord& t) { return Caller{t.id, t.role == "admin"}; };
  {
    MutexLock lock(&impl_->token_mu);
    auto it = impl_->token_cache.find(key);
    if (it != impl_->token_cache.end() && now < it->second.expires)
      return caller_of(it->second.token);
  }
  SCREENER_ASSIGN_OR_RETURN(std::optional<TokenRecord> rec, impl_->store->FindToken(plaintext));
  if (!rec)
    return Status::Unauthenticated("unknown or revoked token").WithReason(reason::kTokenInvalid);
  MutexLock lock(&impl_->token_mu);
  if (impl_->token_cache.size() > kMaxCachedTokens) impl_->token_cache.clear();
  impl_->token_cache[key] = {*rec, now + std::chrono::milliseconds(impl_->options.token_cache_ms)};
  return caller_of(*rec);
}

Admission ScreeningService::Admit(const Caller& caller) {
  const ServiceOptions& o = impl_->options;
  MutexLock lock(&impl_->rate_mu);
  const auto now = std::chrono::steady_clock::now();
  auto [it, fresh] = impl_->buckets.try_emplace(caller.token_id);
  Bucket& b = it->second;
  if (fresh) {
    b.tokens = o.rate_burst;
    b.last = now;
  }
  const double dt = std::chrono::duration<double>(now - b.last).count();
  b.tokens = std::min(o.rate_burst, b.tokens + dt * o.rate_per_second);
  b.last = now;
  if (b.tokens >= 1.0) {
    b.tokens -= 1.0;
    return {};
  }
  return {false, static_cast<int>(std::ceil((1.0 - b.tokens) / o.rate_per_second))};
}

Status ScreeningService::Ready() {
  Status w = impl_->store->ProbeWritable();
  if (w.ok()) return w;
  return Status::Unavailable("the session store is not writable: " + w.message());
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
  SCREENER_ASSIGN_OR_RETURN(SessionRecord r, impl_->NewRecord(caller, request));
  SCREENER_ASSIGN_OR_RETURN(ScreeningSession engine, impl_->StartEngine(r));
  SCREENER_RETURN_IF_ERROR(
      impl_->store->CreateSession(r, SessionAudit{caller.token_id, "session.create", r.mode}));
  auto s = std::make_shared<LiveSession>(r);
  MutexLock lock(&s->mu);
  s->engine.emplace(std::move(engine));
  api::SessionCreatedBody out{Impl::SummaryOf(*s), impl_->NextBodyOf(*s->engine)};
  WriterMutexLock sessions_lock(&impl_->sessions_mu);
  impl_->sessions[r.id] = s;
  return out;
}

Result<TurnResult> ScreeningService::PostTurn(const Caller& caller, std::string_view session_id,
                                              const api::TurnRequest& request) {
  SCREENER_ASSIGN_OR_RETURN(std::shared_ptr<LiveSession> s, impl_->Find(session_id, caller));
  SCREENER_RETURN_IF_ERROR(Impl::CheckTurnRequest(request));
  SCREENER_RETURN_IF_ERROR(Impl::CheckChoice(request));
  TurnRecord turn;
  turn.session_id = std::string(session_id);
  // Out of int's range is out of order (or < 1) either way.
  turn.turn = static_cast<int>(std::clamp<std::int64_t>(request.turn, -1, 1 << 30));
  turn.question_id = request.question_id;
  turn.response_text = request.response_text;
  turn.chosen_by = request.chosen_by.empty() ? "agent" : request.chosen_by;
  turn.question_text = request.question_text;
  MutexLock lock(&s->mu);
  SCREENER_ASSIGN_OR_RETURN(TurnResult out, impl_->PostTurnLocked(*s, std::move(turn)));
  out.body.turn = request.turn;
  return out;
}

Result<api::SessionEndedBody> ScreeningService::EndSession(const Caller& caller,
                                                           std::string_view session_id,
                                                           const api::EndSessionRequest& request) {
  SCREENER_ASSIGN_OR_RETURN(std::shared_ptr<LiveSession> s, impl_->Find(session_id, caller));
  const std::string why = request.reason.value_or("ended");
  if (why.size() > kMaxReasonBytes || !IsValidUtf8(why))
    return Status::InvalidArgument("field 'reason' must be at most 200 bytes of UTF-8");
  MutexLock lock(&s->mu);
  if (s->record.status != "open")
    return Conflict("session " + s->record.id + " has already ended", reason::kSessionEnded);
  SCREENER_RETURN_IF_ERROR(impl_->store->EndSession(
      s->record.id, why, api::ToJson(impl_->EpisodeOf(*s, why)), impl_->bundle->bundle_id,
      SessionAudit{caller.token_id, "session.end", why}));
  s->record.status = "ended";
  s->record.end_reason = why;
  api::SessionEndedBody out{Impl::SummaryOf(*s), std::nullopt};
  if (s->engine) out.prediction = PredictionBodyOf(s->engine->prediction());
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
  }
  out.stale = s->stale;
  return out;
}

Result<api::NextQuestionBody> ScreeningService::NextQuestion(const Caller& caller,
                                                             std::string_view session_id) {
  SCREENER_ASSIGN_OR_RETURN(std::shared_ptr<LiveSession> s, impl_->Find(session_id, caller));
  MutexLock lock(&s->mu);
  if (!s->engine) return Conflict(s->stale, reason::kSessionStale);
  if (s->record.status != "open") return api::NextQuestionBody{.done = true};
  return impl_->NextBodyOf(*s->engine);
}

Result<api::PredictionBody> ScreeningService::Prediction(const Caller& caller,
                                                         std::string_view session_id) {
  SCREENER_ASSIGN_OR_RETURN(std::shared_ptr<LiveSession> s, impl_->Find(session_id, caller));
  MutexLock lock(&s->mu);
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
