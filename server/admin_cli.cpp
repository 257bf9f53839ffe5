#include "server/admin_cli.h"

#include <charconv>
#include <chrono>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <system_error>

#include "common/status.h"
#include "common/utc_time.h"
#include "server/store/backup.h"
#include "server/store/store.h"

namespace screener::server {

int FailWithError(const std::string& what) {
  std::cerr << "screener-server: error: " << what << "\n";
  return 1;
}

namespace {

int Fail(const std::string& what) { return FailWithError(what); }

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A token lifetime ("90d", "12h", "30m") in milliseconds.
Result<std::int64_t> ParseLifetime(const std::string& text) {
  static const std::map<char, std::int64_t> kUnitMs = {
      {'d', 86'400'000}, {'h', 3'600'000}, {'m', 60'000}};
  std::int64_t n = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, n);
  if (ec != std::errc() || ptr + 1 != end || n < 1 || n > 36'500 || !kUnitMs.contains(*ptr)) {
    return Status::InvalidArgument(
        "--expires: expected a number from 1 to 36500 followed by d, "
        "h or m (e.g. 90d), got '" +
        text + "'");
  }
  return n * kUnitMs.at(*ptr);
}

std::string_view TokenStatus(const TokenRecord& r) {
  if (r.revoked) return "revoked";
  if (r.expires_ms != 0 && NowMs() >= r.expires_ms) return "expired";
  return "active";
}

// "2026-12-17T23:40:27Z" for a time in ms since the epoch; "never" for 0.
std::string UtcTimeOrNever(std::int64_t ms) { return ms == 0 ? "never" : FormatUtcMs(ms); }

nlohmann::ordered_json TokenJson(const TokenRecord& r) {
  return {{"id", r.id},
          {"role", r.role},
          {"label", r.label},
          {"status", TokenStatus(r)},
          {"created_ms", r.created_ms},
          {"revoked_ms", r.revoked ? nlohmann::ordered_json(r.revoked_ms) : nullptr},
          {"expires_ms", r.expires_ms != 0 ? nlohmann::ordered_json(r.expires_ms) : nullptr}};
}

nlohmann::ordered_json BackupJson(const BackupReport& r, const std::string& file) {
  return {
      {"file", file}, {"schema_version", r.schema_version}, {"pages", r.pages}, {"bytes", r.bytes}};
}

}  // namespace

AdminCommands::AdminCommands(CLI::App& app) {
  token_ = app.add_subcommand("token", "manage bearer tokens");
  create_ = token_->add_subcommand(
      "create", "create a token (printed once: the last word, or the field token of --json)");
  create_->add_option("--db", db_, "SQLite session store")->required();
  create_->add_option("--role", role_, "clinician or admin")
      ->required()
      ->check(CLI::IsMember({"clinician", "admin"}));
  create_->add_option("--label", label_, "who the token is for");
  create_->add_option("--expires", expires_,
                      "lifetime: a number followed by d, h or m (e.g. 90d); default: never");
  create_->add_flag("--json", json_, "print {id, role, label, token, ...} as JSON");
  list_ = token_->add_subcommand("list", "list tokens (never their values)");
  list_->add_option("--db", db_, "SQLite session store")->required();
  list_->add_flag("--json", json_, "print {tokens: [...]} as JSON");
  revoke_ = token_->add_subcommand("revoke", "revoke a token by id");
  revoke_->add_option("--db", db_, "SQLite session store")->required();
  revoke_->add_option("--id", id_, "token id")->required();
  token_->require_subcommand(1);

  backup_ = app.add_subcommand(
      "backup", "copy the store to a file while it is in use (one consistent snapshot)");
  backup_->add_option("--db", db_, "SQLite session store")->required();
  backup_->add_option("--out", out_, "the backup file to write")->required();
  backup_->add_flag("--force", force_, "replace --out if it exists");
  backup_->add_flag("--json", json_, "print {file, schema_version, pages, bytes} as JSON");
  restore_ = app.add_subcommand("restore",
                                "replace the store by a backup (refused while a server serves it)");
  restore_->add_option("--from", from_, "the backup file")->required();
  restore_->add_option("--db", db_, "SQLite session store to replace")->required();
  restore_->add_flag("--force", force_, "replace --db if it exists (its content is lost)");
  restore_->add_flag("--json", json_, "print {file, schema_version, pages, bytes} as JSON");
}

std::optional<int> AdminCommands::Run() const {
  if (*token_) return RunToken();
  if (*backup_) return Backup();
  if (*restore_) return Restore();
  return std::nullopt;
}

std::optional<int> AdminCommands::RunToken() const {
  if (*create_) return CreateToken();
  if (*list_) return ListTokens();
  if (*revoke_) {
    auto store = Store::Open(db_);
    if (!store.ok()) return Fail(store.status().message());
    Status s = (*store)->RevokeToken(id_);
    if (!s.ok()) return Fail(s.message());
    (void)(*store)->Audit(std::nullopt, "token.revoke", "", std::to_string(id_));
    return 0;
  }
  return std::nullopt;
}

int AdminCommands::CreateToken() const {
  std::int64_t expires_ms = 0;
  if (!expires_.empty()) {
    Result<std::int64_t> lifetime = ParseLifetime(expires_);
    if (!lifetime.ok()) return Fail(lifetime.status().message());
    expires_ms = NowMs() + *lifetime;
  }
  auto store = Store::Open(db_);
  if (!store.ok()) return Fail(store.status().message());
  auto token = (*store)->CreateToken(role_, label_, expires_ms);
  if (!token.ok()) return Fail(token.status().message());
  (void)(*store)->Audit(std::nullopt, "token.create", "", role_);
  auto record = (*store)->FindToken(*token);
  if (!record.ok() || !record->has_value()) return Fail("the new token is not in the store");
  if (json_) {
    nlohmann::ordered_json j = TokenJson(**record);
    j["token"] = *token;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "created " << role_ << " token " << (*record)->id << " (expires "
              << UtcTimeOrNever(expires_ms) << "; store it now, it is not shown again): " << *token
              << "\n";
  }
  return 0;
}

int AdminCommands::ListTokens() const {
  auto store = Store::Open(db_);
  if (!store.ok()) return Fail(store.status().message());
  auto ts = (*store)->ListTokens();
  if (!ts.ok()) return Fail(ts.status().message());
  if (json_) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& r : *ts) list.push_back(TokenJson(r));
    std::cout << nlohmann::ordered_json{{"tokens", list}}.dump(2) << "\n";
    return 0;
  }
  std::cout << "ID\tROLE\tSTATUS\tEXPIRES\tLABEL\n";
  for (const auto& r : *ts)
    std::cout << r.id << "\t" << r.role << "\t" << TokenStatus(r) << "\t"
              << UtcTimeOrNever(r.expires_ms) << "\t" << r.label << "\n";
  return 0;
}

int AdminCommands::Backup() const {
  return Report("backup", BackupDatabase(db_, out_, force_), out_,
                "backed up " + db_ + " to " + out_);
}

int AdminCommands::Restore() const {
  return Report("restore", RestoreDatabase(from_, db_, force_), db_,
                "restored " + db_ + " from " + from_);
}

int AdminCommands::Report(const std::string& command, const Result<BackupReport>& r,
                          const std::string& file, const std::string& done) const {
  if (!r.ok()) return Fail(command + ": " + r.status().message());
  if (json_) {
    std::cout << BackupJson(*r, file).dump(2) << "\n";
  } else {
    std::cout << done << " (" << r->pages << " pages, " << r->bytes << " bytes, schema version "
              << r->schema_version << ")\n";
  }
  return 0;
}

}  // namespace screener::server
