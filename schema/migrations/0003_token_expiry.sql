-- 0003_token_expiry: tokens that expire.
--
-- expires_at: NULL for a token that never expires (every token before this
-- migration); otherwise the time from which the token no longer
-- authenticates. Like revocation, expiry keeps the row: sessions and the
-- audit log still refer to it.
ALTER TABLE tokens ADD COLUMN expires_at INTEGER
  CHECK (expires_at IS NULL OR expires_at > created_at);
