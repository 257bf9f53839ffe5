#include "server/service/screening_service.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "models/trainer/bundle_writer.h"
#include "tests/unit/server/faulty_store.h"
#include "tests/unit/tiny_bundle.h"

namespace screener::service {
namespace {

using ::testing::HasSubstr;

using ::screener::testing::FaultyStore;  // tests/unit/server/faulty_store.h

class ScreeningServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new testing::TempDir();
    auto corpus = testing::SmallCohort(*catalogue_, dir_->File("cohort"), 8, 0.5);
    ASSERT_TRUE(corpus.ok());
    const std::string out = dir_->File("bundle");
    ASSERT_TRUE(
        TrainBundle(*corpus, *catalogue_, "cohort", out, testing::TinyBundleOptions()).ok());
    auto b = LoadBundle(out, *catalogue_);
    ASSERT_TRUE(b.ok());
    bundle_ = b->release();
  }
  static void TearDownTestSuite() {
    delete bundle_;
    delete catalogue_;
    delete dir_;
  }

  void SetUp() override {
    auto s = Store::Open(scratch_.File("db.sqlite"));
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    store_ = std::make_unique<FaultyStore>(std::move(s).value());
    auto svc = ScreeningService::Create(bundle_, catalogue_, store_.get(), {});
    ASSERT_TRUE(svc.ok()) << svc.status().ToString();
    service_ = std::move(svc).value();
    token_ = *store_->CreateToken("clinician", "t");
    auto caller = service_->Authenticate("Bearer " + token_);
    ASSERT_TRUE(caller.ok()) << caller.status().ToString();
    caller_ = *caller;
  }

  api::SessionCreatedBody NewSession(const std::string& mode = "live") {
    api::CreateSessionRequest r;
    r.participant_ref = "p";
    r.mode = mode;
    if (mode == "simulated") r.simulator = bundle_->participants[0].id;
    auto created = service_->CreateSession(caller_, r);
    EXPECT_TRUE(created.ok()) << created.status().ToString();
    return *created;
  }

  static api::TurnRequest Answer(std::int64_t turn, const api::NextQuestionBody& next) {
    return {turn, next.question.id, "fine thanks, a little tired"};
  }

  static QuestionCatalogue* catalogue_;
  static Bundle* bundle_;
  static testing::TempDir* dir_;
  testing::TempDir scratch_;
  std::unique_ptr<FaultyStore> store_;
  std::unique_ptr<ScreeningService> service_;
  std::string token_;
  Caller caller_;
};
QuestionCatalogue* ScreeningServiceTest::catalogue_ = nullptr;
Bundle* ScreeningServiceTest::bundle_ = nullptr;
testing::TempDir* ScreeningServiceTest::dir_ = nullptr;

TEST_F(ScreeningServiceTest, AuthenticatesBearerTokensOnly) {
  auto missing = service_->Authenticate("Basic abc");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kUnauthenticated);
  EXPECT_EQ(missing.status().reason(), reason::kTokenMissing);
  auto unknown = service_->Authenticate("Bearer scr_nope");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().reason(), reason::kTokenInvalid);
  EXPECT_FALSE(caller_.admin);
}

// RFC 7235: the scheme is case-insensitive; 1*SP before the token (tabs and
// several spaces tolerated).
TEST_F(ScreeningServiceTest, TheBearerSchemeIsCaseInsensitiveAndMaySpaceOut) {
  for (const std::string& header :
       {"bearer " + token_, "BEARER " + token_, "Bearer  " + token_, "bEaReR \t " + token_}) {
    auto caller = service_->Authenticate(header);
    ASSERT_TRUE(caller.ok()) << header << ": " << caller.status().ToString();
    EXPECT_EQ(caller->token_id, caller_.token_id);
  }
  for (const std::string& header :
       {"Bearer" + token_, "Bearerx " + token_, std::string("Bearer   "), std::string("Bearer"),
        "Basic " + token_}) {
    auto caller = service_->Authenticate(header);
    ASSERT_FALSE(caller.ok()) << header;
    EXPECT_EQ(caller.status().reason(), reason::kTokenMissing) << header;
  }
}

TEST_F(ScreeningServiceTest, FailedAuthenticationsAreLimitedPerAddress) {
  ServiceOptions o;
  o.failed_auth_burst = 3;
  o.failed_auth_per_second = 0.5;
  auto svc = ScreeningService::Create(bundle_, catalogue_, store_.get(), o);
  ASSERT_TRUE(svc.ok());
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE((*svc)->AdmitAuthentication("10.0.0.1").admitted) << i;
    EXPECT_EQ((*svc)->Authenticate("Bearer scr_guess", "10.0.0.1").status().reason(),
              reason::kTokenInvalid);
  }
  const Admission refused = (*svc)->AdmitAuthentication("10.0.0.1");
  EXPECT_FALSE(refused.admitted);
  EXPECT_GE(refused.retry_after_s, 1);
  EXPECT_TRUE((*svc)->AdmitAuthentication("10.0.0.2").admitted);  // per address
  // A missing token is no guess, and a valid one does not count.
  EXPECT_FALSE((*svc)->Authenticate("", "10.0.0.2").ok());
  EXPECT_TRUE((*svc)->Authenticate("Bearer " + token_, "10.0.0.2").ok());
  EXPECT_TRUE((*svc)->AdmitAuthentication("10.0.0.2").admitted);
}

// schema/openapi.yaml's maxLength counts characters, not bytes.
TEST_F(ScreeningServiceTest, TextLimitsCountCharactersNotBytes) {
  std::string e200, e201;
  for (int i = 0; i < 200; ++i) e200 += "\xc3\xa9";  // U+00E9, 2 bytes
  e201 = e200 + "\xc3\xa9";
  api::CreateSessionRequest r;
  r.participant_ref = e200;
  auto created = service_->CreateSession(caller_, r);
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  r.participant_ref = e201;
  EXPECT_THAT(service_->CreateSession(caller_, r).status().message(),
              HasSubstr("'participant_ref' must be 1-200 characters"));
  api::TurnRequest turn = Answer(1, created->next_question);
  turn.response_text.clear();
  for (int i = 0; i < 10000; ++i) turn.response_text += "\xc3\xa9";  // 20,000 bytes
  auto posted = service_->PostTurn(caller_, created->summary.session_id, turn);
  EXPECT_TRUE(posted.ok()) << posted.status().ToString();
  turn.turn = 2;
  turn.question_id = posted->body.next_question.question.id;
  turn.response_text = std::string(16385, 'a');
  EXPECT_THAT(service_->PostTurn(caller_, created->summary.session_id, turn).status().message(),
              HasSubstr("'response_text' must be 0-16384 characters"));
  turn.response_text = std::string(16384, 'a');
  EXPECT_TRUE(service_->PostTurn(caller_, created->summary.session_id, turn).ok());
  api::EndSessionRequest end{e201};
  EXPECT_THAT(service_->EndSession(caller_, created->summary.session_id, end).status().message(),
              HasSubstr("'reason' must be 1-200 characters"));
  end.reason = e200;
  EXPECT_TRUE(service_->EndSession(caller_, created->summary.session_id, end).ok());
}

// Its own probe is one small row, which may fit where a turn does not.
TEST_F(ScreeningServiceTest, ReadinessRemembersARecentFailedWrite) {
  const api::SessionCreatedBody s = NewSession();
  EXPECT_TRUE(service_->Ready().ok());
  store_->fail_appends = true;  // the probe still succeeds
  EXPECT_EQ(
      service_->PostTurn(caller_, s.summary.session_id, Answer(1, s.next_question)).status().code(),
      StatusCode::kUnavailable);
  const Status ready = service_->Ready();
  EXPECT_EQ(ready.code(), StatusCode::kUnavailable);
  EXPECT_THAT(ready.message(), HasSubstr("failed a write"));
  store_->fail_appends = false;
  EXPECT_TRUE(service_->PostTurn(caller_, s.summary.session_id, Answer(1, s.next_question)).ok());
  EXPECT_TRUE(service_->Ready().ok());
  // A refusal of the content is no write failure.
  api::CreateSessionRequest bad;
  EXPECT_FALSE(service_->CreateSession(caller_, bad).ok());
  EXPECT_TRUE(service_->Ready().ok());
}

TEST_F(ScreeningServiceTest, AFailedWriteIsForgottenByReadinessAfterItsWindow) {
  ServiceOptions o;
  o.write_failure_ready_ms = 1;
  auto svc = ScreeningService::Create(bundle_, catalogue_, store_.get(), o);
  ASSERT_TRUE(svc.ok());
  store_->fail_writes = true;
  api::CreateSessionRequest r;
  r.participant_ref = "p";
  EXPECT_FALSE((*svc)->CreateSession(caller_, r).ok());
  store_->fail_writes = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE((*svc)->Ready().ok());
}

// The probe's error names the database file; /readyz needs no token.
TEST_F(ScreeningServiceTest, ReadinessNamesNoStoreDetail) {
  store_->fail_writes = true;
  const Status ready = service_->Ready();
  EXPECT_EQ(ready.code(), StatusCode::kUnavailable);
  EXPECT_THAT(ready.message(), ::testing::Not(HasSubstr("disk full (test)")));
  store_->fail_writes = false;
}

TEST_F(ScreeningServiceTest, RateLimitRefusesOverTheBurstWithARetryTime) {
  ServiceOptions o;
  o.rate_burst = 2;
  o.rate_per_second = 0.5;
  auto svc = ScreeningService::Create(bundle_, catalogue_, store_.get(), o);
  ASSERT_TRUE(svc.ok());
  EXPECT_TRUE((*svc)->Admit(caller_).admitted);
  EXPECT_TRUE((*svc)->Admit(caller_).admitted);
  const Admission third = (*svc)->Admit(caller_);
  EXPECT_FALSE(third.admitted);
  EXPECT_GE(third.retry_after_s, 1);
  EXPECT_TRUE((*svc)->Admit(Caller{caller_.token_id + 1, false}).admitted);  // per token
}

TEST_F(ScreeningServiceTest, ARetriedTurnIsAReplayAndADifferentOneAConflict) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  auto first = service_->PostTurn(caller_, id, Answer(1, s.next_question));
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_FALSE(first->replay);
  auto again = service_->PostTurn(caller_, id, Answer(1, s.next_question));
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->replay);
  EXPECT_EQ(again->body.prediction.p_mci, first->body.prediction.p_mci);
  api::TurnRequest other = Answer(1, s.next_question);
  other.response_text = "something else";
  auto conflict = service_->PostTurn(caller_, id, other);
  ASSERT_FALSE(conflict.ok());
  EXPECT_EQ(conflict.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(conflict.status().reason(), reason::kTurnConflict);
  auto skipped = service_->PostTurn(caller_, id, Answer(3, first->body.next_question));
  EXPECT_EQ(skipped.status().reason(), reason::kTurnOutOfOrder);
  api::TurnRequest wrong = Answer(2, first->body.next_question);
  wrong.question_id = s.next_question.question.id;  // the greeting again
  EXPECT_EQ(service_->PostTurn(caller_, id, wrong).status().reason(), reason::kNotPendingQuestion);
  EXPECT_EQ(store_->GetTurns(id)->size(), 1u);
}

TEST_F(ScreeningServiceTest, AClinicianMayAskAnotherQuestionAndTheAgentGoesOnFromThere) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  auto greeted = service_->PostTurn(caller_, id, Answer(1, s.next_question));
  ASSERT_TRUE(greeted.ok()) << greeted.status().ToString();
  // A catalogue question other than the suggestion, not masked, not asked.
  const std::string suggested = greeted->body.next_question.question.id;
  std::string other;
  for (const api::QuestionBody& q : service_->Questions().questions)
    if (q.id != suggested && q.category == "pets") other = q.id;
  ASSERT_FALSE(other.empty());
  api::TurnRequest pick{2, other, "we had a dog called rex", "clinician",
                        "how long did you have rex?"};
  api::TurnRequest as_agent = pick;
  as_agent.chosen_by = "";
  EXPECT_EQ(service_->PostTurn(caller_, id, as_agent).status().reason(),
            reason::kNotPendingQuestion);
  auto picked = service_->PostTurn(caller_, id, pick);
  ASSERT_TRUE(picked.ok()) << picked.status().ToString();
  EXPECT_NE(picked->body.next_question.question.id, other);  // no repeat
  EXPECT_EQ(picked->body.prediction.answers, 2);
  auto detail = service_->GetSession(caller_, id);
  ASSERT_TRUE(detail.ok());
  EXPECT_EQ(detail->transcript[0].chosen_by, "agent");
  EXPECT_EQ(detail->transcript[1].chosen_by, "clinician");
  EXPECT_EQ(detail->transcript[1].question_text, "how long did you have rex?");
  EXPECT_EQ((*store_->GetTurns(id))[1].chosen_by, "clinician");
  // Asked already, unknown, goodbye, a bad chooser: refused, nothing stored.
  api::TurnRequest again{3, other, "still rex", "clinician", ""};
  EXPECT_EQ(service_->PostTurn(caller_, id, again).status().reason(), reason::kQuestionNotAskable);
  again.question_id = "pets.no_such_question";
  EXPECT_EQ(service_->PostTurn(caller_, id, again).status().code(), StatusCode::kInvalidArgument);
  again.question_id = catalogue_->question(catalogue_->goodbye_index()).id;
  EXPECT_EQ(service_->PostTurn(caller_, id, again).status().reason(), reason::kQuestionNotAskable);
  again.chosen_by = "nurse";
  EXPECT_EQ(service_->PostTurn(caller_, id, again).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->GetTurns(id)->size(), 2u);
}

TEST_F(ScreeningServiceTest, AFailedWriteLeavesTheSessionAsItWas) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  store_->fail_appends = true;
  auto failed = service_->PostTurn(caller_, id, Answer(1, s.next_question));
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.status().code(), StatusCode::kUnavailable);
  EXPECT_EQ(service_->Prediction(caller_, id)->turns, 0);
  EXPECT_EQ(service_->NextQuestion(caller_, id)->turn, 1);
  store_->fail_appends = false;
  auto retried = service_->PostTurn(caller_, id, Answer(1, s.next_question));
  ASSERT_TRUE(retried.ok()) << retried.status().ToString();
  EXPECT_EQ(retried->body.prediction.turns, 1);
}

// PostTurnAsync's answer, once it comes.
struct AsyncAnswer {
  std::atomic<bool> arrived{false};
  std::optional<Result<TurnResult>> result;
  ScreeningService::TurnDone Done() {
    return [this](Result<TurnResult> r) {
      result.emplace(std::move(r));
      arrived = true;
    };
  }
};

TEST_F(ScreeningServiceTest, AnAsyncTurnIsAnsweredOnlyOnceItsWriteIsDone) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  store_->hold_writes = true;
  AsyncAnswer answer;
  service_->PostTurnAsync(caller_, id, Answer(1, s.next_question), answer.Done());
  // Queued, not written: no answer yet, and the session is as it was.
  EXPECT_FALSE(answer.arrived);
  EXPECT_EQ(store_->held_writes(), 1);
  EXPECT_EQ(service_->Prediction(caller_, id)->turns, 0);
  EXPECT_TRUE(service_->GetSession(caller_, id)->transcript.empty());
  EXPECT_TRUE(store_->GetTurns(id)->empty());
  EXPECT_EQ(store_->ReleaseHeldWrites(), 1);
  ASSERT_TRUE(answer.arrived);
  ASSERT_TRUE(answer.result->ok()) << answer.result->status().ToString();
  EXPECT_FALSE((*answer.result)->replay);
  EXPECT_EQ((*answer.result)->body.turn, 1);
  EXPECT_EQ(service_->Prediction(caller_, id)->turns, 1);
  EXPECT_EQ(store_->GetTurns(id)->size(), 1u);
}

TEST_F(ScreeningServiceTest, AFailedAsyncWriteLeavesTheSessionAsItWas) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  store_->hold_writes = true;
  store_->fail_appends = true;
  AsyncAnswer answer;
  service_->PostTurnAsync(caller_, id, Answer(1, s.next_question), answer.Done());
  store_->ReleaseHeldWrites();
  ASSERT_TRUE(answer.arrived);
  EXPECT_EQ(answer.result->status().code(), StatusCode::kUnavailable);
  EXPECT_EQ(service_->Prediction(caller_, id)->turns, 0);
  store_->fail_appends = false;
  store_->hold_writes = false;
  auto retried = service_->PostTurn(caller_, id, Answer(1, s.next_question));
  ASSERT_TRUE(retried.ok()) << retried.status().ToString();
  EXPECT_FALSE(retried->replay);
}

TEST_F(ScreeningServiceTest, ARetryWaitsForTheWriteInFlightAndIsThenAReplay) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  store_->hold_writes = true;
  AsyncAnswer first;
  service_->PostTurnAsync(caller_, id, Answer(1, s.next_question), first.Done());
  // The client retries before the answer came: the retry must not be
  // judged against the session as it was before the write.
  std::atomic<bool> retried{false};
  std::optional<Result<TurnResult>> retry;
  std::thread client([&] {
    retry.emplace(service_->PostTurn(caller_, id, Answer(1, s.next_question)));
    retried = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(retried);
  EXPECT_EQ(store_->held_writes(), 1);  // the retry wrote nothing
  store_->hold_writes = false;
  EXPECT_EQ(store_->ReleaseHeldWrites(), 1);
  client.join();
  ASSERT_TRUE(first.result->ok()) << first.result->status().ToString();
  ASSERT_TRUE(retry->ok()) << retry->status().ToString();
  EXPECT_TRUE((*retry)->replay);
  EXPECT_EQ((*retry)->body.prediction.p_mci, (*first.result)->body.prediction.p_mci);
  EXPECT_EQ(store_->GetTurns(id)->size(), 1u);
}

TEST_F(ScreeningServiceTest, TheServiceWaitsForAsyncTurnsInFlightWhenDestroyed) {
  const api::SessionCreatedBody s = NewSession();
  store_->hold_writes = true;
  AsyncAnswer answer;
  service_->PostTurnAsync(caller_, s.summary.session_id, Answer(1, s.next_question), answer.Done());
  std::thread disk([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    store_->ReleaseHeldWrites();
  });
  service_.reset();
  EXPECT_TRUE(answer.arrived);  // answered before the service went away
  disk.join();
  ASSERT_TRUE(answer.result->ok()) << answer.result->status().ToString();
}

TEST_F(ScreeningServiceTest, ASessionExistsOnlyOnceItsCreationIsWritten) {
  store_->hold_writes = true;
  api::CreateSessionRequest r;
  r.participant_ref = "p";
  std::atomic<bool> arrived{false};
  std::optional<Result<api::SessionCreatedBody>> created;
  service_->CreateSessionAsync(caller_, r, [&](Result<api::SessionCreatedBody> c) {
    created.emplace(std::move(c));
    arrived = true;
  });
  EXPECT_FALSE(arrived);
  EXPECT_EQ(service_->open_sessions(), 0);
  EXPECT_EQ(store_->ReleaseHeldWrites(), 1);
  ASSERT_TRUE(arrived);
  ASSERT_TRUE(created->ok()) << created->status().ToString();
  const std::string id = (*created)->summary.session_id;
  EXPECT_EQ(service_->open_sessions(), 1);
  EXPECT_TRUE(service_->GetSession(caller_, id).ok());
  EXPECT_TRUE((*store_->GetSession(id)).has_value());
}

TEST_F(ScreeningServiceTest, ATurnWaitsForTheEndInFlight) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  store_->hold_writes = true;
  std::optional<Result<api::SessionEndedBody>> ended;
  service_->EndSessionAsync(caller_, id, {},
                            [&](Result<api::SessionEndedBody> e) { ended.emplace(std::move(e)); });
  std::atomic<bool> answered{false};
  std::optional<Result<TurnResult>> turn;
  std::thread client([&] {
    turn.emplace(service_->PostTurn(caller_, id, Answer(1, s.next_question)));
    answered = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(answered);               // waits for the end in flight
  EXPECT_EQ(store_->held_writes(), 1);  // the end only
  store_->hold_writes = false;
  EXPECT_EQ(store_->ReleaseHeldWrites(), 1);
  client.join();
  ASSERT_TRUE(ended.has_value() && ended->ok()) << ended->status().ToString();
  EXPECT_EQ(turn->status().reason(), reason::kSessionEnded);
  EXPECT_TRUE(store_->GetTurns(id)->empty());
}

TEST_F(ScreeningServiceTest, AFailedEndLeavesTheSessionOpen) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  store_->hold_writes = true;
  store_->fail_writes = true;
  std::optional<Result<api::SessionEndedBody>> ended;
  service_->EndSessionAsync(caller_, id, {},
                            [&](Result<api::SessionEndedBody> e) { ended.emplace(std::move(e)); });
  EXPECT_FALSE(ended.has_value());
  EXPECT_EQ(store_->ReleaseHeldWrites(), 1);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->status().code(), StatusCode::kUnavailable);
  store_->fail_writes = false;
  store_->hold_writes = false;
  EXPECT_EQ(service_->GetSession(caller_, id)->summary.status, "open");
  EXPECT_TRUE(service_->PostTurn(caller_, id, Answer(1, s.next_question)).ok());
  EXPECT_TRUE(service_->EndSession(caller_, id, {}).ok());
}

TEST_F(ScreeningServiceTest, EachStoreRefusalHasItsOwnReasonAndChangesNothing) {
  const api::SessionCreatedBody s = NewSession();
  const std::string& id = s.summary.session_id;
  const std::pair<AppendOutcome::Kind, const char*> cases[] = {
      {AppendOutcome::kDuplicate, reason::kTurnAlreadyStored},
      {AppendOutcome::kConflict, reason::kTurnConflict},
      {AppendOutcome::kOutOfOrder, reason::kTurnOutOfOrder},
  };
  for (const auto& [kind, why] : cases) {
    store_->fake_outcome = kind;
    auto r = service_->PostTurn(caller_, id, Answer(1, s.next_question));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_EQ(r.status().reason(), why);
    EXPECT_EQ(service_->Prediction(caller_, id)->turns, 0);
  }
}

TEST_F(ScreeningServiceTest, AnEndedSessionRefusesTurnsAndASecondEnd) {
  const api::SessionCreatedBody s = NewSession("simulated");
  const std::string& id = s.summary.session_id;
  auto ended = service_->EndSession(caller_, id, {});
  ASSERT_TRUE(ended.ok()) << ended.status().ToString();
  EXPECT_EQ(ended->summary.status, "ended");
  EXPECT_TRUE(service_->NextQuestion(caller_, id)->done);
  // The ended session's engine is released; what it said last is kept.
  ASSERT_TRUE(ended->prediction.has_value());
  auto last = service_->Prediction(caller_, id);
  ASSERT_TRUE(last.ok()) << last.status().ToString();
  EXPECT_EQ(last->p_mci, ended->prediction->p_mci);
  auto detail = service_->GetSession(caller_, id);
  ASSERT_TRUE(detail.ok() && detail->prediction && detail->next_question);
  EXPECT_EQ(detail->prediction->turns, ended->prediction->turns);
  EXPECT_TRUE(detail->next_question->done);
  EXPECT_EQ(service_->PostTurn(caller_, id, Answer(1, s.next_question)).status().reason(),
            reason::kSessionEnded);
  EXPECT_EQ(service_->EndSession(caller_, id, {}).status().reason(), reason::kSessionEnded);
  auto episode = store_->GetEpisode(id);
  ASSERT_TRUE(episode.ok() && episode->has_value());
  EXPECT_THAT((*episode)->episode_json, HasSubstr("\"reason\":\"ended\""));
}

TEST_F(ScreeningServiceTest, AFinishedScreeningAsksToEndTheSession) {
  api::CreateSessionRequest r;
  r.participant_ref = "p";
  r.mode = "simulated";
  r.simulator = bundle_->participants[0].id;
  r.max_turns = 1;
  auto s = service_->CreateSession(caller_, r);
  ASSERT_TRUE(s.ok());
  api::NextQuestionBody next = s->next_question;
  std::int64_t turn = 1;
  for (; !next.done; ++turn) {
    auto t = service_->PostTurn(caller_, s->summary.session_id, Answer(turn, next));
    ASSERT_TRUE(t.ok()) << t.status().ToString();
    next = t->body.next_question;
  }
  api::TurnRequest more{turn, "goodbye", ""};
  EXPECT_EQ(service_->PostTurn(caller_, s->summary.session_id, more).status().reason(),
            reason::kScreeningFinished);
}

TEST_F(ScreeningServiceTest, SessionsAreInvisibleToOtherCallersButNotToAdmins) {
  const api::SessionCreatedBody s = NewSession();
  const Caller other{caller_.token_id + 100, false};
  EXPECT_EQ(service_->GetSession(other, s.summary.session_id).status().code(),
            StatusCode::kNotFound);
  EXPECT_TRUE(service_->GetSession(Caller{other.token_id, true}, s.summary.session_id).ok());
  auto page = service_->ListSessions(other, std::nullopt, "");
  ASSERT_TRUE(page.ok());
  EXPECT_TRUE(page->sessions.empty());
  EXPECT_EQ(service_->ListSessions(caller_, 0, "").status().code(), StatusCode::kInvalidArgument);
}

TEST_F(ScreeningServiceTest, CreateSessionChecksItsFields) {
  api::CreateSessionRequest r;
  EXPECT_EQ(service_->CreateSession(caller_, r).status().code(), StatusCode::kInvalidArgument);
  r.participant_ref = "p";
  r.mode = "simulated";
  EXPECT_THAT(service_->CreateSession(caller_, r).status().message(), HasSubstr("simulator"));
  r.simulator = "nobody";
  EXPECT_EQ(service_->CreateSession(caller_, r).status().code(), StatusCode::kInvalidArgument);
  r.mode = "live";
  r.simulator.reset();
  r.max_turns = 999;
  EXPECT_THAT(service_->CreateSession(caller_, r).status().message(), HasSubstr("max_turns"));
  EXPECT_EQ(service_->open_sessions(), 0);
}

TEST_F(ScreeningServiceTest, ARestartResumesOpenSessions) {
  const api::SessionCreatedBody s = NewSession("simulated");
  auto t = service_->PostTurn(caller_, s.summary.session_id, Answer(1, s.next_question));
  ASSERT_TRUE(t.ok());
  auto restarted = ScreeningService::Create(bundle_, catalogue_, store_.get(), {});
  ASSERT_TRUE(restarted.ok());
  EXPECT_EQ((*restarted)->resumed_sessions(), 1);
  EXPECT_EQ((*restarted)->open_sessions(), 1);
  auto next = (*restarted)->NextQuestion(caller_, s.summary.session_id);
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->question.id, t->body.next_question.question.id);
}

TEST_F(ScreeningServiceTest, AnAdminDeletesAParticipantFromTheStoreAndFromMemory) {
  const api::SessionCreatedBody mine = NewSession();
  ASSERT_TRUE(
      service_->PostTurn(caller_, mine.summary.session_id, Answer(1, mine.next_question)).ok());
  api::CreateSessionRequest other_ref;
  other_ref.participant_ref = "someone else";
  auto kept = service_->CreateSession(caller_, other_ref);
  ASSERT_TRUE(kept.ok());

  const api::ParticipantDeletionRequest request{"p"};
  auto refused = service_->DeleteParticipant(caller_, request);
  EXPECT_EQ(refused.status().code(), StatusCode::kPermissionDenied);
  EXPECT_TRUE(service_->GetSession(caller_, mine.summary.session_id).ok());

  const Caller admin{caller_.token_id, true};
  store_->fail_writes = true;  // a failed deletion deletes nothing
  EXPECT_EQ(service_->DeleteParticipant(admin, request).status().code(), StatusCode::kUnavailable);
  EXPECT_TRUE(service_->GetSession(caller_, mine.summary.session_id).ok());
  store_->fail_writes = false;

  auto deleted = service_->DeleteParticipant(admin, request);
  ASSERT_TRUE(deleted.ok()) << deleted.status().ToString();
  EXPECT_EQ(deleted->sessions, 1);
  EXPECT_EQ(deleted->turns, 1);
  EXPECT_EQ(service_->GetSession(caller_, mine.summary.session_id).status().code(),
            StatusCode::kNotFound);
  EXPECT_FALSE(store_->GetSession(mine.summary.session_id)->has_value());
  EXPECT_EQ(service_->open_sessions(), 1);
  EXPECT_TRUE(service_->GetSession(caller_, kept->summary.session_id).ok());
  EXPECT_EQ(service_->DeleteParticipant(admin, {""}).status().code(), StatusCode::kInvalidArgument);
}

TEST_F(ScreeningServiceTest, AnEndedSessionIsReadFromTheStoreAlsoAfterARestart) {
  const api::SessionCreatedBody s = NewSession("simulated");
  const std::string& id = s.summary.session_id;
  auto t = service_->PostTurn(caller_, id, Answer(1, s.next_question));
  ASSERT_TRUE(t.ok());
  auto ended = service_->EndSession(caller_, id, {});
  ASSERT_TRUE(ended.ok() && ended->prediction);
  auto restarted = ScreeningService::Create(bundle_, catalogue_, store_.get(), {});
  ASSERT_TRUE(restarted.ok());
  EXPECT_EQ((*restarted)->resumed_sessions(), 0);
  for (ScreeningService* svc : {service_.get(), restarted->get()}) {
    auto detail = svc->GetSession(caller_, id);
    ASSERT_TRUE(detail.ok()) << detail.status().ToString();
    EXPECT_EQ(detail->summary.status, "ended");
    ASSERT_EQ(detail->transcript.size(), 1u);
    ASSERT_TRUE(detail->prediction.has_value());
    EXPECT_EQ(detail->prediction->p_mci, ended->prediction->p_mci);
    EXPECT_TRUE(detail->next_question && detail->next_question->done);
    EXPECT_TRUE(svc->NextQuestion(caller_, id)->done);
    EXPECT_EQ(svc->Prediction(caller_, id)->turns, ended->prediction->turns);
    // A retry of its last turn is still a replay; a new turn is refused as ended.
    auto retry = svc->PostTurn(caller_, id, Answer(1, s.next_question));
    ASSERT_TRUE(retry.ok()) << retry.status().ToString();
    EXPECT_TRUE(retry->replay);
    EXPECT_EQ(svc->PostTurn(caller_, id, Answer(2, t->body.next_question)).status().reason(),
              reason::kSessionEnded);
    EXPECT_EQ(svc->GetSession(Caller{caller_.token_id + 100, false}, id).status().code(),
              StatusCode::kNotFound);
  }
}

TEST_F(ScreeningServiceTest, AnExpiredTokenIsRefusedEvenWhenCached) {
  const auto now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  auto short_lived = store_->CreateToken("clinician", "short", now_ms + 300);
  ASSERT_TRUE(short_lived.ok());
  ASSERT_TRUE(service_->Authenticate("Bearer " + *short_lived).ok());  // now cached for 5 s
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  auto expired = service_->Authenticate("Bearer " + *short_lived);
  EXPECT_EQ(expired.status().reason(), reason::kTokenInvalid);
}

}  // namespace
}  // namespace screener::service
