import assert from "node:assert/strict";
import { test } from "node:test";
import { ApiError, type SessionDetail } from "../../src/api.js";
import { askable, grouped } from "../../src/catalogue.js";
import { outlookPolygon, project } from "../../src/chart.js";
import { IdleTimer, type Clock } from "../../src/idle.js";
import { explain, sourceText } from "../../src/messages.js";
import { exportLines } from "../../src/transcript.js";

const qs = [
  { id: "greetings.how_are_you", text: "how are you?", category: "greetings" },
  { id: "pets.have_pets", text: "do you have pets?", category: "pets" },
  { id: "pets.pet_name", text: "what is your pet's name?", category: "pets" },
  { id: "travel.last_trip", text: "where did you go last?", category: "travel" },
  { id: "goodbye.bye", text: "goodbye", category: "goodbye" },
];

test("askable questions: not asked, not masked, no greeting or goodbye; grouped and searchable", () => {
  const a = askable(qs, new Set(["pets.have_pets"]), ["travel"]);
  assert.deepEqual(a.map((q) => q.id), ["pets.pet_name"]);
  const g = grouped(askable(qs, new Set(), []), "");
  assert.deepEqual(g.map((x) => x.category), ["pets", "travel"]);
  assert.deepEqual(grouped(qs, "PET name").map((x) => x.questions.map((q) => q.id)), [["pets.pet_name"]]);
});

test("every API error is a sentence that says what to do, and a turn's answer is kept", () => {
  for (const s of [0, 401, 413, 429, 503, 500]) assert.match(explain(new ApiError(s, "about:blank", "x")), /kept/);
  assert.match(explain(new ApiError(429, "about:blank", "x", 3)), /3 seconds/);
  assert.match(explain(new ApiError(409, "https://screener.invalid/problems/turn-out-of-order", "x")), /Reload/);
  assert.equal(new ApiError(409, "https://screener.invalid/problems/session-ended", "").reason, "session-ended");
});

test("the outlook fan runs from the latest point to the range at the end of the budget", () => {
  const g = { width: 100, height: 50, pad: 10 };
  // Turn 2 of 5 at P 0.5; three more answers could end between 0.2 and 0.9.
  const fan = outlookPolygon({ turn: 2, p_mci: 0.5 }, { low: 0.2, high: 0.9, ahead: 3 }, 5, g);
  assert.equal(fan, "30,25 90,13 90,34");
  assert.equal(outlookPolygon({ turn: 5, p_mci: 0.5 }, { low: 0.5, high: 0.5, ahead: 0 }, 5, g), "");
});

test("the chart maps turn 1 to the left edge and P(MCI) 1 to the top", () => {
  const g = { width: 100, height: 50, pad: 10 };
  assert.deepEqual(project({ turn: 1, p_mci: 1 }, 5, g), { x: 10, y: 10 });
  assert.deepEqual(project({ turn: 5, p_mci: 0 }, 5, g), { x: 90, y: 40 });
});

test("the export is the CLI's JSONL: two lines a turn, the text asked, who chose", () => {
  const s = {
    session_id: "S1", participant_ref: "P7", mode: "live", max_turns: 3, status: "ended", bundle_id: "b", created_ms: 0,
    transcript: [{ turn: 2, question_id: "pets.have_pets", question_text: "do you have a dog?", response_text: "yes", p_mci: 0.4, tau: 0, chosen_by: "clinician" }],
  } as SessionDetail;
  const lines = exportLines(s);
  assert.equal(lines[0], '{"participant":"P7","conversation":"S1","turn":3,"speaker":"interviewer","text":"do you have a dog?","question_id":"pets.have_pets","chosen_by":"clinician"}');
  assert.equal(lines[1], '{"participant":"P7","conversation":"S1","turn":4,"speaker":"participant","text":"yes"}');
  assert.deepEqual(exportLines({ ...s, mode: "simulated" }), []);
});

test("the idle timer fires once after the limit without activity", () => {
  let now = 0;
  let tick: (() => void) | null = null;
  const clock: Clock = { now: () => now, every: (_ms, f) => { tick = f; return () => { tick = null; }; } };
  let fired = 0;
  const t = new IdleTimer(2, () => { fired += 1; }, clock);
  t.start();
  now = 90_000; t.touch();
  now = 200_000; tick!();
  assert.equal(fired, 0, "touched at 90 s: not idle for 2 min at 200 s");
  now = 211_000; tick!();
  assert.equal(fired, 1);
  assert.equal(tick, null, "stopped after firing");
});

test("the training data is named as the manifest records it, never guessed", () => {
  assert.match(sourceText("synthetic"), /^synthetic/);
  assert.equal(sourceText("real"), "real transcripts");
  assert.match(sourceText(undefined), /not recorded/);
  assert.match(sourceText("unrecorded"), /not recorded/);
});
