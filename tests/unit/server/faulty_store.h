// A test double for the server's tests: the real store, with writes that
// fail on command (as a full disk would), appends that report a chosen
// outcome without writing (as when another writer got there first), and
// asynchronous appends held back until the test releases them (as a slow
// fsync would hold them).
//
// Thread-safety: as the wrapped store; the flags are atomics or set before
// use.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "server/store/store.h"

namespace screener::testing {

class FaultyStore final : public Store {
 public:
  explicit FaultyStore(std::unique_ptr<Store> inner) : inner_(std::move(inner)) {}
  std::atomic<bool> fail_writes{false};             // every write and ProbeWritable: kUnavailable
  std::atomic<bool> fail_appends{false};            // AppendTurn only: kUnavailable
  std::optional<AppendOutcome::Kind> fake_outcome;  // AppendTurn answers this, writes nothing
  // While true, the asynchronous writes (AppendTurnAsync, CreateSessionAsync,
  // EndSessionAsync) are kept (nothing written, `done` not called) until
  // ReleaseHeldWrites().
  std::atomic<bool> hold_writes{false};

  void AppendTurnAsync(TurnRecord t, AppendDone done) override {
    Hold([this, t = std::move(t), done = std::move(done)] { done(AppendTurn(t)); });
  }
  void CreateSessionAsync(SessionRecord s, std::optional<SessionAudit> a, WriteDone done) override {
    Hold([this, s = std::move(s), a = std::move(a), done = std::move(done)] {
      done(CreateSession(s, a));
    });
  }
  void EndSessionAsync(std::string id, std::string r, std::string e, std::string b,
                       std::optional<SessionAudit> a, WriteDone done) override {
    Hold([this, id = std::move(id), r = std::move(r), e = std::move(e), b = std::move(b),
          a = std::move(a), done = std::move(done)] { done(EndSession(id, r, e, b, a)); });
  }
  // Writes the held writes (through the synchronous calls, with their
  // faults) and calls their `done` on this thread, in the order they came;
  // returns how many.
  int ReleaseHeldWrites() {
    std::vector<std::function<void()>> held;
    {
      std::lock_guard<std::mutex> lock(held_mu_);
      held.swap(held_);
    }
    for (auto& write : held) write();
    return static_cast<int>(held.size());
  }
  int held_writes() {
    std::lock_guard<std::mutex> lock(held_mu_);
    return static_cast<int>(held_.size());
  }

  Result<int> SchemaVersion() override { return inner_->SchemaVersion(); }
  using Store::CreateToken;
  Result<std::string> CreateToken(std::string_view r, std::string_view l,
                                  std::int64_t expires_ms) override {
    return inner_->CreateToken(r, l, expires_ms);
  }
  Result<std::optional<TokenRecord>> FindToken(std::string_view p) override {
    return inner_->FindToken(p);
  }
  Status RevokeToken(std::int64_t id) override { return inner_->RevokeToken(id); }
  Result<std::vector<TokenRecord>> ListTokens() override { return inner_->ListTokens(); }
  Status CreateSession(const SessionRecord& s, const std::optional<SessionAudit>& a) override {
    if (fail_writes) return Full();
    return inner_->CreateSession(s, a);
  }
  Result<std::optional<SessionRecord>> GetSession(std::string_view id) override {
    return inner_->GetSession(id);
  }
  Result<SessionPage> ListSessions(std::optional<std::int64_t> t, int l,
                                   std::string_view a) override {
    return inner_->ListSessions(t, l, a);
  }
  Result<std::vector<SessionRecord>> OpenSessions() override { return inner_->OpenSessions(); }
  Status EndSession(std::string_view id, std::string_view r, std::string_view e, std::string_view b,
                    const std::optional<SessionAudit>& a) override {
    if (fail_writes) return Full();
    return inner_->EndSession(id, r, e, b, a);
  }
  Result<std::optional<EpisodeRecord>> GetEpisode(std::string_view id) override {
    return inner_->GetEpisode(id);
  }
  Result<ParticipantDeletion> DeleteParticipant(std::string_view ref,
                                                const SessionAudit& a) override {
    if (fail_writes) return Full();
    return inner_->DeleteParticipant(ref, a);
  }
  Result<AppendOutcome> AppendTurn(const TurnRecord& t) override {
    if (fail_writes || fail_appends) return Full();
    if (fake_outcome) {
      AppendOutcome o;
      o.kind = *fake_outcome;
      o.next_turn = t.turn + 1;
      return o;
    }
    return inner_->AppendTurn(t);
  }
  Result<std::vector<TurnRecord>> GetTurns(std::string_view id) override {
    return inner_->GetTurns(id);
  }
  Status Audit(std::optional<std::int64_t> t, std::string_view a, std::string_view s,
               std::string_view d) override {
    return inner_->Audit(t, a, s, d);
  }
  Result<std::vector<AuditRecord>> AuditLog(int l) override { return inner_->AuditLog(l); }
  Status IntegrityCheck() override { return inner_->IntegrityCheck(); }
  Status ProbeWritable() override {
    if (fail_writes) return Full();
    return inner_->ProbeWritable();
  }

 private:
  static Status Full() { return Status::Unavailable("disk full (test)"); }
  std::unique_ptr<Store> inner_;
  void Hold(std::function<void()> write) {
    if (!hold_writes) return write();
    std::lock_guard<std::mutex> lock(held_mu_);
    held_.push_back(std::move(write));
  }
  std::mutex held_mu_;
  std::vector<std::function<void()>> held_;
};

}  // namespace screener::testing
