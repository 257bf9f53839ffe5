import assert from "node:assert/strict";
import { webcrypto } from "node:crypto";
import { test } from "node:test";
import { clinicianKey, DraftStore } from "../../src/drafts.js";

// Browsers and Node >= 19 have Web Crypto as the global `crypto`; Node 18
// (Debian 12's nodejs) has it only as node:crypto's webcrypto (found by
// scripts/fresh-machine-check).
if (!("crypto" in globalThis)) Object.defineProperty(globalThis, "crypto", { value: webcrypto });

class MemoryStorage {
  readonly map = new Map<string, string>();
  getItem(k: string) { return this.map.get(k) ?? null; }
  setItem(k: string, v: string) { this.map.set(k, v); }
  removeItem(k: string) { this.map.delete(k); }
}

const draft = { turn: 3, question_id: "pets.have_pets", chosen_by: "agent" as const, question_text: "do you have pets?", text: "a dog" };

test("a draft is kept per clinician and session until its turn is acknowledged", () => {
  const s = new MemoryStorage();
  const a = new DraftStore(s, "aaaa");
  const b = new DraftStore(s, "bbbb");
  a.put("S1", draft);
  assert.deepEqual(a.get("S1"), draft);
  assert.equal(b.get("S1"), null, "another clinician does not see it");
  a.acknowledged("S1", 2);
  assert.deepEqual(a.get("S1"), draft, "an earlier turn's acknowledgement keeps it");
  a.acknowledged("S1", 3);
  assert.equal(a.get("S1"), null);
});

test("an empty agent draft is removed; a clinician's pick is kept even when empty", () => {
  const s = new MemoryStorage();
  const a = new DraftStore(s, "k");
  a.put("S", { ...draft, text: "" });
  assert.equal(a.get("S"), null);
  a.put("S", { ...draft, text: "", chosen_by: "clinician" });
  assert.equal(a.get("S")?.chosen_by, "clinician");
});

test("unreadable stored text is no draft", () => {
  const s = new MemoryStorage();
  s.setItem("screener.draft.k.S", "{not json");
  assert.equal(new DraftStore(s, "k").get("S"), null);
});

test("the clinician key is a short hash, not the token", async () => {
  const k = await clinicianKey("secret-token");
  assert.match(k, /^[0-9a-f]{16}$/);
  assert.notEqual(k, await clinicianKey("other-token"));
  assert.ok(!k.includes("secret"));
});
